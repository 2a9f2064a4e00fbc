#include "ppo_learner.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>

namespace isim::rl {

namespace {

constexpr double kPi = 3.14159265358979323846;

// One axis network's pass: its clamped, normalised inputs and activations.
struct AxisPass {
  MlpActivations acts;
};

Eigen::MatrixXd AxisInputs(const PaperActor& a, const Eigen::MatrixXd& obs, int pbar_row) {
  if (obs.rows() < 4) throw std::invalid_argument("observations need at least 4 entries (pbar_x, pbar_y, v_z, c_z)");
  Eigen::MatrixXd in(3, obs.cols());
  in.row(0) = obs.row(pbar_row);
  in.row(1) = obs.row(2).cwiseMax(a.v_z_lo).cwiseMin(a.v_z_hi);
  in.row(2) = obs.row(3).cwiseMax(a.c_z_lo).cwiseMin(a.c_z_hi);
  return in;
}

// The axis network's output (rows) and, when `pass` is given, what its backward pass needs.
Eigen::RowVectorXd AxisForward(const AxisNet& net, const Eigen::MatrixXd& in, AxisPass* pass) {
  const Eigen::MatrixXd z = ((in.colwise() - net.input_offset).array().colwise() / net.input_scale.array()).matrix();
  AxisPass local;
  AxisPass* p = pass ? pass : &local;
  const Eigen::MatrixXd& out = Forward(net.mlp, z, &p->acts);
  return (net.output_offset + net.output_scale * out.row(0).array()).matrix();
}

Eigen::MatrixXd CriticInputs(const Critic& c, const Eigen::MatrixXd& obs) {
  if (obs.rows() != c.obs_offset.size())
    throw std::invalid_argument("the critic takes " + std::to_string(c.obs_offset.size()) + " observation entries, got " +
                                std::to_string(obs.rows()));
  return ((obs.colwise() - c.obs_offset).array().colwise() / c.obs_scale.array()).cwiseMax(-10.0).cwiseMin(10.0).matrix();
}

}  // namespace

Eigen::MatrixXd ActorMean(const PaperActor& actor, const Eigen::MatrixXd& obs) {
  Eigen::MatrixXd mean(2, obs.cols());
  mean.row(0) = AxisForward(actor.x, AxisInputs(actor, obs, 0), nullptr);
  mean.row(1) = AxisForward(actor.y, AxisInputs(actor, obs, 1), nullptr);
  return mean;
}

Eigen::VectorXd CriticValues(const Critic& critic, const Eigen::MatrixXd& obs) {
  MlpActivations acts;
  return Forward(critic.mlp, CriticInputs(critic, obs), &acts).row(0).transpose();
}

Eigen::VectorXd GaussianLogProb(const Eigen::MatrixXd& mean, const Eigen::Vector2d& log_std, const Eigen::MatrixXd& act) {
  // torch.distributions.Normal(mean, exp(log_std)).log_prob(act).sum(-1), term by term.
  const double c = std::log(std::sqrt(2 * kPi));
  Eigen::VectorXd out(mean.cols());
  for (Eigen::Index j = 0; j < mean.cols(); ++j) {
    double sum = 0.0;
    for (int i = 0; i < 2; ++i) {
      const double scale = std::exp(log_std(i));
      const double var = scale * scale;
      const double d = act(i, j) - mean(i, j);
      const double term = -(d * d) / (2 * var) - std::log(scale) - c;
      sum = i == 0 ? term : sum + term;
    }
    out(j) = sum;
  }
  return out;
}

Eigen::VectorXd GaussianKl(const Eigen::MatrixXd& mean, const Eigen::Vector2d& log_std, const Eigen::MatrixXd& mean0,
                           const Eigen::Vector2d& log_std0) {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(mean.cols());
  for (int i = 0; i < 2; ++i) {
    const double var = std::exp(2 * log_std(i)), var0 = std::exp(2 * log_std0(i));
    for (Eigen::Index j = 0; j < mean.cols(); ++j) {
      const double d = mean(i, j) - mean0(i, j);
      out(j) += log_std0(i) - log_std(i) + (var + d * d) / (2 * var0) - 0.5;
    }
  }
  return out;
}

PpoLearner::PpoLearner(PaperActor actor, Critic critic, PpoSettings settings)
    : actor_(std::move(actor)), critic_(std::move(critic)), s_(settings), threads_(std::clamp(settings.threads, 1, 2)) {
  BuildSlots();
}

void PpoLearner::BuildSlots() {
  slots_.clear();
  auto add = [this](double* p, Eigen::Index n, bool is_actor) {
    slots_.push_back(AdamSlot{p, n, is_actor, std::vector<double>(n, 0.0), std::vector<double>(n, 0.0), 0});
  };
  // PyTorch's parameter order: net_x's layers, net_y's, log_std, then the critic's.
  for (AxisNet* net : {&actor_.x, &actor_.y})
    for (auto& L : net->mlp.layers) {
      add(L.weight.data(), L.weight.size(), true);
      add(L.bias.data(), L.bias.size(), true);
    }
  add(actor_.log_std.data(), 2, true);
  for (auto& L : critic_.mlp.layers) {
    add(L.weight.data(), L.weight.size(), false);
    add(L.bias.data(), L.bias.size(), false);
  }
}

void PpoLearner::RestoreActor(const PaperActor& actor, bool reset_moments) {
  auto copy_net = [](const AxisNet& from, AxisNet* to) {
    if (from.mlp.layers.size() != to->mlp.layers.size())
      throw std::invalid_argument("PpoLearner::RestoreActor: a different architecture");
    for (std::size_t l = 0; l < from.mlp.layers.size(); ++l) {
      const auto& F = from.mlp.layers[l];
      auto& T = to->mlp.layers[l];
      if (F.weight.rows() != T.weight.rows() || F.weight.cols() != T.weight.cols() || F.bias.size() != T.bias.size())
        throw std::invalid_argument("PpoLearner::RestoreActor: a different architecture");
      T.weight = F.weight;  // same shapes: copied in place, the Adam slots' pointers stay valid
      T.bias = F.bias;
    }
  };
  copy_net(actor.x, &actor_.x);
  copy_net(actor.y, &actor_.y);
  actor_.log_std = actor.log_std;
  if (!reset_moments) return;
  for (AdamSlot& sl : slots_)
    if (sl.actor) {
      std::fill(sl.m.begin(), sl.m.end(), 0.0);
      std::fill(sl.v.begin(), sl.v.end(), 0.0);
      sl.step = 0;
    }
}

namespace {

// The gradients of one part of a minibatch (the loss's means are over the whole minibatch, n
// columns), and that part's sums of the losses and statistics.
struct PartGrads {
  Mlp x, y, critic;
  Eigen::Vector2d log_std = Eigen::Vector2d::Zero();
  double policy_loss = 0, value_loss = 0, kl = 0, clipped = 0, kl_init = 0;
};

void PartGradients(const PaperActor& actor, const Critic& critic, const PpoSettings& s, const Eigen::MatrixXd& o,
                   const Eigen::MatrixXd& a, const Eigen::VectorXd& lp, const Eigen::VectorXd& A,
                   const Eigen::VectorXd& R, double n, bool train_actor, const Eigen::MatrixXd* mean0,
                   const Eigen::Vector2d& log_std0, double kl_coef, PartGrads* g) {
  const Eigen::Index m = o.cols();
  const double eps = s.clip_coef;
  AxisPass px, py;
  Eigen::MatrixXd mean(2, m);
  mean.row(0) = AxisForward(actor.x, AxisInputs(actor, o, 0), &px);
  mean.row(1) = AxisForward(actor.y, AxisInputs(actor, o, 1), &py);
  const Eigen::VectorXd logp = GaussianLogProb(mean, actor.log_std, a);
  MlpActivations cacts;
  const Eigen::RowVectorXd V = Forward(critic.mlp, CriticInputs(critic, o), &cacts).row(0);
  Eigen::VectorXd d_logp(m);
  Eigen::RowVectorXd d_V(m);
  for (Eigen::Index j = 0; j < m; ++j) {
    const double log_ratio = logp(j) - lp(j);
    const double r = std::exp(log_ratio);
    const double rc = std::min(std::max(r, 1 - eps), 1 + eps);
    const double u = -A(j) * r, c = -A(j) * rc;
    g->policy_loss += std::max(u, c);
    // torch.maximum splits the gradient on a tie; torch.clamp passes it inside [lo, hi].
    const double wu = u > c ? 1.0 : (u == c ? 0.5 : 0.0), wc = c > u ? 1.0 : (u == c ? 0.5 : 0.0);
    const double inside = (r >= 1 - eps && r <= 1 + eps) ? 1.0 : 0.0;
    d_logp(j) = (wu * -A(j) + wc * -A(j) * inside) / n * r;
    const double e = V(j) - R(j);
    g->value_loss += e * e;
    d_V(j) = s.value_coef * e / n;
    g->kl += (r - 1) - log_ratio;
    g->clipped += std::abs(r - 1) > eps ? 1.0 : 0.0;
  }
  g->critic = ZerosLike(critic.mlp);
  Backward(critic.mlp, cacts, d_V, &g->critic);
  g->x = ZerosLike(actor.x.mlp);
  g->y = ZerosLike(actor.y.mlp);
  g->log_std.setZero();
  if (!train_actor) return;
  Eigen::MatrixXd d_mean(2, m);
  for (int i = 0; i < 2; ++i) {
    const double scale = std::exp(actor.log_std(i));
    const double var = scale * scale;
    for (Eigen::Index j = 0; j < m; ++j) {
      const double d = a(i, j) - mean(i, j);
      d_mean(i, j) = d_logp(j) * d / var;
      g->log_std(i) += d_logp(j) * (d * d / var - 1.0);
    }
  }
  if (mean0 && kl_coef > 0) {
    // coef · mean_j KL_j: d/dμ = coef (μ − μ₀)/σ₀² / n; d/dlog σ = coef (σ²/σ₀² − 1) / n per sample.
    g->kl_init += GaussianKl(mean, actor.log_std, *mean0, log_std0).sum();
    for (int i = 0; i < 2; ++i) {
      const double var0 = std::exp(2 * log_std0(i)), var = std::exp(2 * actor.log_std(i));
      for (Eigen::Index j = 0; j < m; ++j) d_mean(i, j) += kl_coef * (mean(i, j) - (*mean0)(i, j)) / var0 / n;
      g->log_std(i) += kl_coef * (var / var0 - 1.0) * static_cast<double>(m) / n;
    }
  }
  Backward(actor.x.mlp, px.acts, (d_mean.row(0) * actor.x.output_scale).eval(), &g->x);
  Backward(actor.y.mlp, py.acts, (d_mean.row(1) * actor.y.output_scale).eval(), &g->y);
}

// Adds the LyapunovPenalty's gradient to the axis networks' gradients; returns its value.
double PenaltyGradients(const PaperActor& actor, const LyapunovPenalty& pen, Mlp* gx, Mlp* gy) {
  double value = 0.0;
  const AxisNet* nets[2] = {&actor.x, &actor.y};
  Mlp* grads[2] = {gx, gy};
  for (int i = 0; i < 2; ++i) {
    const Eigen::Index K = pen.inputs[i].cols();
    if (K == 0) continue;
    Eigen::MatrixXd in = pen.inputs[i];
    in.row(1) = in.row(1).cwiseMax(actor.v_z_lo).cwiseMin(actor.v_z_hi);
    in.row(2) = in.row(2).cwiseMax(actor.c_z_lo).cwiseMin(actor.c_z_hi);
    AxisPass pass;
    const Eigen::RowVectorXd u = AxisForward(*nets[i], in, &pass);
    Eigen::RowVectorXd d_u(K);
    for (Eigen::Index j = 0; j < K; ++j) {
      const double s = pen.offset[i](j) + pen.slope[i](j) * u(j);
      value += s > 0 ? pen.weight[i](j) * s : 0.0;
      d_u(j) = s > 0 ? pen.weight[i](j) * pen.slope[i](j) : 0.0;  // torch.relu's gradient: 0 at 0
    }
    Backward(nets[i]->mlp, pass.acts, (d_u * nets[i]->output_scale).eval(), grads[i]);
  }
  return value;
}

void AddInto(Mlp* to, const Mlp& from) {
  for (std::size_t l = 0; l < to->layers.size(); ++l) {
    to->layers[l].weight += from.layers[l].weight;
    to->layers[l].bias += from.layers[l].bias;
  }
}

}  // namespace

PpoStats PpoLearner::Update(const Eigen::MatrixXd& obs, const Eigen::MatrixXd& act, const Eigen::VectorXd& logp_old,
                            const Eigen::VectorXd& adv, const Eigen::VectorXd& ret,
                            const std::vector<std::vector<std::int64_t>>& permutations, int minibatches,
                            bool train_actor, const InitAnchor* anchor, const LyapunovPenalty* penalty) {
  if (anchor && (anchor->mean.rows() != 2 || anchor->mean.cols() != obs.cols()))
    throw std::invalid_argument("PpoLearner::Update: the anchor's mean is not 2 x batch");
  const Eigen::Index B = obs.cols();
  if (act.cols() != B || act.rows() != 2 || logp_old.size() != B || adv.size() != B || ret.size() != B)
    throw std::invalid_argument("PpoLearner::Update: batch arrays of different lengths");
  if (minibatches < 1 || minibatches > B) throw std::invalid_argument("PpoLearner::Update: bad minibatch count");
  const Eigen::Index mb = B / minibatches;
  // Each minibatch's gradient is the sum of those of its two halves, always (one or two threads
  // give the same numbers).
  const Eigen::Index half = mb / 2;
  PpoStats st;
  for (const auto& perm : permutations) {
    if (static_cast<Eigen::Index>(perm.size()) != B) throw std::invalid_argument("PpoLearner::Update: permutation length");
    for (int k = 0; k < minibatches; ++k) {
      // The minibatch's columns.
      Eigen::MatrixXd o(obs.rows(), mb), a(2, mb);
      Eigen::VectorXd lp(mb), A(mb), R(mb);
      Eigen::MatrixXd m0(2, anchor ? mb : 0);
      for (Eigen::Index j = 0; j < mb; ++j) {
        const std::int64_t c = perm[static_cast<std::size_t>(k * mb + j)];
        if (c < 0 || c >= B) throw std::invalid_argument("PpoLearner::Update: permutation index out of range");
        o.col(j) = obs.col(c);
        a.col(j) = act.col(c);
        if (anchor) m0.col(j) = anchor->mean.col(c);
        lp(j) = logp_old(c);
        A(j) = adv(c);
        R(j) = ret(c);
      }
      const double n = static_cast<double>(mb);
      if (s_.normalize_advantages && mb > 1) {
        const double mu = A.mean();
        const double sd = std::sqrt((A.array() - mu).square().sum() / (n - 1));
        A = ((A.array() - mu) / (sd + 1e-8)).matrix();
      }
      PartGrads g0, g1;
      const double kl_coef = anchor ? anchor->coef : 0.0;
      const Eigen::Vector2d log_std0 = anchor ? anchor->log_std : Eigen::Vector2d::Zero();
      auto part = [&](Eigen::Index from, Eigen::Index to, PartGrads* g) {
        const Eigen::MatrixXd part_m0 = anchor ? Eigen::MatrixXd(m0.middleCols(from, to - from)) : Eigen::MatrixXd();
        PartGradients(actor_, critic_, s_, o.middleCols(from, to - from), a.middleCols(from, to - from),
                      lp.segment(from, to - from), A.segment(from, to - from), R.segment(from, to - from), n,
                      train_actor, anchor ? &part_m0 : nullptr, log_std0, kl_coef, g);
      };
      if (threads_ > 1 && half > 0) {
        std::thread worker(part, half, mb, &g1);
        part(0, half, &g0);
        worker.join();
      } else {
        part(0, half, &g0);
        part(half, mb, &g1);
      }
      AddInto(&g0.x, g1.x);
      AddInto(&g0.y, g1.y);
      AddInto(&g0.critic, g1.critic);
      g0.log_std += g1.log_std;
      double penalty_value = 0.0;
      if (penalty && train_actor) penalty_value = PenaltyGradients(actor_, *penalty, &g0.x, &g0.y);
      double entropy = 0.0;
      for (int i = 0; i < 2; ++i) entropy += 0.5 + 0.5 * std::log(2 * kPi) + std::log(std::exp(actor_.log_std(i)));
      if (train_actor)
        for (int i = 0; i < 2; ++i) g0.log_std(i) -= s_.entropy_coef;
      // The gradients in the slots' order; the global-norm clip over those that have one.
      std::vector<double*> grads;
      for (Mlp* g : {&g0.x, &g0.y})
        for (auto& L : g->layers) {
          grads.push_back(L.weight.data());
          grads.push_back(L.bias.data());
        }
      grads.push_back(g0.log_std.data());
      for (auto& L : g0.critic.layers) {
        grads.push_back(L.weight.data());
        grads.push_back(L.bias.data());
      }
      double sq = 0.0;
      for (std::size_t t = 0; t < slots_.size(); ++t) {
        if (slots_[t].actor && !train_actor) continue;
        double s2 = 0.0;
        for (Eigen::Index i = 0; i < slots_[t].size; ++i) s2 += grads[t][i] * grads[t][i];
        const double norm = std::sqrt(s2);
        sq += norm * norm;
      }
      const double total = std::sqrt(sq);
      const double coef = std::min(s_.max_grad_norm / (total + 1e-6), 1.0);
      // Adam (torch.optim.Adam: per-parameter step counts, bias corrections, eps outside the root).
      for (std::size_t t = 0; t < slots_.size(); ++t) {
        AdamSlot& sl = slots_[t];
        if (sl.actor && !train_actor) continue;
        const double lr = sl.actor ? s_.actor_lr : s_.critic_lr;
        ++sl.step;
        const double b1 = s_.adam_beta1, b2 = s_.adam_beta2;
        const double bc1 = 1 - std::pow(b1, static_cast<double>(sl.step));
        const double bc2 = 1 - std::pow(b2, static_cast<double>(sl.step));
        const double step_size = lr / bc1, bc2_sqrt = std::sqrt(bc2);
        for (Eigen::Index i = 0; i < sl.size; ++i) {
          const double g = grads[t][i] * coef;
          sl.m[i] = sl.m[i] * b1 + g * (1 - b1);
          sl.v[i] = sl.v[i] * b2 + (1 - b2) * g * g;
          const double denom = std::sqrt(sl.v[i]) / bc2_sqrt + s_.adam_eps;
          sl.param[i] += -step_size * (sl.m[i] / denom);
        }
      }
      st.policy_loss += (g0.policy_loss + g1.policy_loss) / n;
      st.value_loss += 0.5 * (g0.value_loss + g1.value_loss) / n;
      st.entropy += entropy;
      st.approx_kl += (g0.kl + g1.kl) / n;
      st.clip_fraction += (g0.clipped + g1.clipped) / n;
      st.kl_init += (g0.kl_init + g1.kl_init) / n;
      st.constraint_penalty += penalty_value;
      ++st.count;
    }
  }
  return st;
}

}  // namespace isim::rl
