// LibTorch behind an interface: TorchScript policies and the method's network training live in
// the isim_torch module (libisim_torch.so, isim/base/module_loader.hpp), which a process loads
// the first time it needs one of them. Nothing else links LibTorch, so a command that flies an
// oracle scenario, prints --help or imports the Python package never loads it (~200 MB, ~0.9 s).
//
// The functions of torchscript_policy.hpp and method/training.hpp call Torch(); use those.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "isim/policy/method/training.hpp"
#include "isim/policy/policy.hpp"
#include "isim/policy/torchscript_policy.hpp"

namespace isim::policy {

// What the module provides; each function behaves (and throws) as the public function of the
// same name documents.
class TorchModule {
 public:
  virtual std::unique_ptr<Policy> MakeTorchScriptPolicy(const TorchScriptParams& params,
                                                        const std::string& base_dir) const = 0;
  virtual method::TrainResult TrainNetwork(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets,
                                           const Eigen::VectorXd& in_lo, const Eigen::VectorXd& in_hi,
                                           const method::TrainingConfig& cfg, std::uint64_t seed,
                                           const method::EpochFn& progress) const = 0;
  virtual Eigen::MatrixXd TorchForward(const method::MlpSpec& spec, const Eigen::MatrixXd& inputs) const = 0;

 protected:
  ~TorchModule() = default;
};

// The module, loaded on first use (thread-safe; it stays loaded). Throws std::runtime_error
// naming every file tried when it cannot be loaded.
const TorchModule& Torch();

}  // namespace isim::policy
