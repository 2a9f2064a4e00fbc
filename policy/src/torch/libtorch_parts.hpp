// The isim_torch module's LibTorch implementations (private to the module).
#pragma once

#include <memory>
#include <string>

#include "isim/policy/method/training.hpp"
#include "isim/policy/torchscript_policy.hpp"

namespace isim::policy {
std::unique_ptr<Policy> LibTorchScriptPolicy(const TorchScriptParams& params, const std::string& base_dir);
}  // namespace isim::policy

namespace isim::policy::method {
TrainResult LibTorchTrainNetwork(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets,
                                 const Eigen::VectorXd& in_lo, const Eigen::VectorXd& in_hi,
                                 const TrainingConfig& cfg, std::uint64_t seed, const EpochFn& progress);
Eigen::MatrixXd LibTorchForward(const MlpSpec& spec, const Eigen::MatrixXd& inputs);
}  // namespace isim::policy::method
