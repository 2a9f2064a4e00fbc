// Regression of a policy network on a dataset (Eqs. abstractcastfcn,
// castfcn_controller_in_practice) with LibTorch. Seeded and reproducible: one intra-op thread,
// weights initialised and batches shuffled from our own seeded generators, double precision.
// LibTorch stays inside training.cpp; this header is plain Eigen.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "isim/policy/method/mlp.hpp"
#include "isim/base/serialize.hpp"

namespace isim::policy::method {

struct TrainingConfig {
  std::vector<int> hidden_layers = {16, 16, 16};
  std::string activation = "tanh";
  // "mean_norm": (1/N) sum_j ||c(x_j) - u_j||_2, the paper's loss; "mse": mean squared error.
  // Both on normalised outputs.
  std::string loss = "mean_norm";
  double learning_rate = 1e-2;        // Adam, first epoch
  double learning_rate_final = 1e-4;  // exponential decay to this by the last epoch
  int epochs = 40;
  int batch_size = 128;
  double validation_fraction = 0.05;  // held out (seeded) for the validation curve

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("hidden_layers", &hidden_layers, Bounds::Closed(1, 4096));
    a->VisitChoice("activation", &activation, {"tanh"});
    a->VisitChoice("loss", &loss, {"mean_norm", "mse"});
    a->Visit("learning_rate", &learning_rate, Bounds::Positive());
    a->Visit("learning_rate_final", &learning_rate_final, Bounds::Positive());
    a->Visit("epochs", &epochs, Bounds::Closed(1, 100000));
    a->Visit("batch_size", &batch_size, Bounds::Closed(1, 1 << 24));
    a->Visit("validation_fraction", &validation_fraction, Bounds{0.0, 1.0, false, true});
  }
};

struct TrainResult {
  MlpSpec net;  // input/output names "in0".., "out0..": the caller names them
  std::vector<double> train_loss;       // per epoch, mean over batches (normalised units)
  std::vector<double> validation_loss;  // per epoch, on the held-out points
  long long train_points = 0, validation_points = 0;
};

// Progress: (epoch 1-based, epochs, train loss, validation loss).
using EpochFn = std::function<void(int, int, double, double)>;

// Trains a network mapping inputs (k x N) to targets (m x N). Input normalisation maps the box
// [in_lo, in_hi] to [-1, 1]; output normalisation uses the targets' mean and standard deviation.
// Throws isim::InputError for empty data or inconsistent sizes.
TrainResult TrainNetwork(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets,
                         const Eigen::VectorXd& in_lo, const Eigen::VectorXd& in_hi,
                         const TrainingConfig& cfg, std::uint64_t seed,
                         const EpochFn& progress = nullptr);

// LibTorch's forward pass of a spec (same module code as training), for cross-checks of the
// Eigen evaluator. inputs: k x N, physical units; returns m x N.
Eigen::MatrixXd TorchForward(const MlpSpec& spec, const Eigen::MatrixXd& inputs);

}  // namespace isim::policy::method
