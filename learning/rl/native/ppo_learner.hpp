// The PPO update of isim_rl.ppo in C++ (float64, Eigen): the paper actor (two tanh axis networks
// with their input and output normalisation and the v_z, c_z clamps, a Gaussian with a learned
// log-std), the critic (normalised, clipped observations into a tanh MLP), the clipped
// surrogate, value and entropy loss, global gradient-norm clipping and Adam, each as PyTorch
// 1.13 computes them (torch.distributions.Normal, torch.maximum's and torch.clamp's gradients,
// nn.utils.clip_grad_norm_, torch.optim.Adam with per-parameter step counts). The Python trainer
// keeps the rollout, the random numbers (sampling, minibatch permutations) and the GAE; this is
// the arithmetic of its inner loops, which PyTorch spends most of its time dispatching.
// Observations and batches are columns (entries x rows).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "mlp.hpp"

namespace isim::rl {

// One of the paper's networks: 3 physical inputs -> 1 physical output.
struct AxisNet {
  Mlp mlp;
  Eigen::Vector3d input_offset = Eigen::Vector3d::Zero(), input_scale = Eigen::Vector3d::Ones();
  double output_offset = 0.0, output_scale = 1.0;
};

struct PaperActor {
  AxisNet x, y;                                  // v_x from (p̄_x, v_z, c_z), v_y from (p̄_y, v_z, c_z)
  Eigen::Vector2d log_std = Eigen::Vector2d::Zero();
  double v_z_lo = 0.1, v_z_hi = 15.0, c_z_lo = 0.5, c_z_hi = 50.0;  // input clamps
};

struct Critic {
  Mlp mlp;
  Eigen::VectorXd obs_offset, obs_scale;  // z = clamp((obs - offset) / scale, -10, 10)
};

// The actor's mean action (2 x rows), m/s.
Eigen::MatrixXd ActorMean(const PaperActor& actor, const Eigen::MatrixXd& obs);
// The critic's values (rows).
Eigen::VectorXd CriticValues(const Critic& critic, const Eigen::MatrixXd& obs);
// Sum over the two components of the Gaussian log-density of `act` (2 x rows) about `mean`.
Eigen::VectorXd GaussianLogProb(const Eigen::MatrixXd& mean, const Eigen::Vector2d& log_std,
                                const Eigen::MatrixXd& act);

struct PpoSettings {
  double clip_coef = 0.2, value_coef = 0.5, entropy_coef = 0.0, max_grad_norm = 0.5;
  bool normalize_advantages = true;
  double actor_lr = 1e-4, critic_lr = 1e-3;
  double adam_beta1 = 0.9, adam_beta2 = 0.999, adam_eps = 1e-5;
  int threads = 1;  // 1 or 2: each minibatch's two halves on two threads (the same numbers)
};

struct PpoStats {  // sums over the minibatch steps of one update
  double policy_loss = 0, value_loss = 0, entropy = 0, approx_kl = 0, clip_fraction = 0, kl_init = 0;
  double constraint_penalty = 0;  // the LyapunovPenalty term's value
  int count = 0;
};

// The penalty that keeps the actor near the initial policy π₀ = N(mean, exp(log_std)):
// coef · mean over the minibatch of KL(π(·|s) ‖ π₀(·|s)), per sample and component
// log(σ₀/σ) + (σ² + (μ − μ₀)²) / (2σ₀²) − 1/2: zero at π₀, positive away from it.
struct InitAnchor {
  Eigen::MatrixXd mean;     // π₀'s mean at every observation of the batch (2 x batch)
  Eigen::Vector2d log_std;  // π₀'s log-std
  double coef = 0.0;
};

// The Lyapunov constraint's term of the Lagrangian (isim_rl.lyapunov_constraint), added to the
// actor's loss of every minibatch step: per axis network i (0: x, 1: y) and constraint state j,
// weight_j · max(0, offset_j + slope_j · u_j), u_j the network's output at the state's inputs
// (p̄, v_z, c_z, physical, clamped as the actor clamps them). With offset = a/W + η and
// slope = b/W (D = a + b u) that is the weighted shortfall max(0, D/W + η).
struct LyapunovPenalty {
  Eigen::MatrixXd inputs[2];                 // 3 x K_i
  Eigen::VectorXd slope[2], offset[2], weight[2];  // K_i each
};

// KL(N(mean, σ) ‖ N(mean0, σ₀)) summed over the two components, per column.
Eigen::VectorXd GaussianKl(const Eigen::MatrixXd& mean, const Eigen::Vector2d& log_std, const Eigen::MatrixXd& mean0,
                           const Eigen::Vector2d& log_std0);

class PpoLearner {
 public:
  PpoLearner(PaperActor actor, Critic critic, PpoSettings settings);
  PpoLearner(const PpoLearner&) = delete;  // its Adam slots point into its own networks
  PpoLearner& operator=(const PpoLearner&) = delete;

  // One PPO update: for each epoch's permutation of the batch's columns, `minibatches` minibatch
  // steps of (batch / minibatches) columns (the rest left out, as the Python trainer does).
  // train_actor false: only the value loss (the actor, its Adam state and step counts untouched).
  // anchor (optional): the KL penalty to the initial policy, added to the actor's loss.
  // penalty (optional): the Lyapunov constraint's term, added to the actor's loss.
  PpoStats Update(const Eigen::MatrixXd& obs, const Eigen::MatrixXd& act, const Eigen::VectorXd& logp_old,
                  const Eigen::VectorXd& adv, const Eigen::VectorXd& ret,
                  const std::vector<std::vector<std::int64_t>>& permutations, int minibatches, bool train_actor,
                  const InitAnchor* anchor = nullptr, const LyapunovPenalty* penalty = nullptr);
  // The actor's Adam learning rate from the next step on (a schedule's warm-up).
  void set_actor_lr(double lr) { s_.actor_lr = lr; }
  // Puts `actor`'s weights and log-std back (the same architecture): a rolled-back update, which
  // starts the actor's Adam moments and step counts afresh (reset_moments), or weights changed
  // outside the PPO step, which keep them. The critic is untouched.
  void RestoreActor(const PaperActor& actor, bool reset_moments = true);

  const PaperActor& actor() const { return actor_; }
  const Critic& critic() const { return critic_; }

 private:
  struct AdamSlot {  // one parameter tensor (a weight, a bias, log_std)
    double* param;
    Eigen::Index size;
    bool actor;
    std::vector<double> m, v;
    long step = 0;
  };
  void BuildSlots();

  PaperActor actor_;
  Critic critic_;
  PpoSettings s_;
  int threads_ = 1;
  std::vector<AdamSlot> slots_;
};

}  // namespace isim::rl
