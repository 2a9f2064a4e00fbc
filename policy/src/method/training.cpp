// Regression of a policy network (training.hpp): LibTorch code in the isim_torch module
// (torch/training_libtorch.cpp), loaded the first time a network is trained.
#include "isim/policy/method/training.hpp"

#include "isim/policy/torch_module.hpp"

namespace isim::policy::method {

TrainResult TrainNetwork(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets,
                         const Eigen::VectorXd& in_lo, const Eigen::VectorXd& in_hi,
                         const TrainingConfig& cfg, std::uint64_t seed, const EpochFn& progress) {
  return Torch().TrainNetwork(inputs, targets, in_lo, in_hi, cfg, seed, progress);
}

Eigen::MatrixXd TorchForward(const MlpSpec& spec, const Eigen::MatrixXd& inputs) {
  return Torch().TorchForward(spec, inputs);
}

}  // namespace isim::policy::method
