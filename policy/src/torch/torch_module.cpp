// The isim_torch module's entry point (isim/base/module_loader.hpp, isim/policy/torch_module.hpp).
#include <cstring>

#include "isim/base/module_loader.hpp"
#include "isim/policy/torch_module.hpp"
#include "libtorch_parts.hpp"

namespace isim::policy {
namespace {

class LibTorchModule final : public TorchModule {
 public:
  std::unique_ptr<Policy> MakeTorchScriptPolicy(const TorchScriptParams& params,
                                                const std::string& base_dir) const override {
    return LibTorchScriptPolicy(params, base_dir);
  }
  method::TrainResult TrainNetwork(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets,
                                   const Eigen::VectorXd& in_lo, const Eigen::VectorXd& in_hi,
                                   const method::TrainingConfig& cfg, std::uint64_t seed,
                                   const method::EpochFn& progress) const override {
    return method::LibTorchTrainNetwork(inputs, targets, in_lo, in_hi, cfg, seed, progress);
  }
  Eigen::MatrixXd TorchForward(const method::MlpSpec& spec, const Eigen::MatrixXd& inputs) const override {
    return method::LibTorchForward(spec, inputs);
  }
};

}  // namespace
}  // namespace isim::policy

extern "C" __attribute__((visibility("default"))) const void* isim_module_isim_torch(const char* abi) {
  static const isim::policy::LibTorchModule module;
  return std::strcmp(abi, isim::kModuleAbi) == 0 ? &module : nullptr;
}
