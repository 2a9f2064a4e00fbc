// Torch() (isim/policy/torch_module.hpp): the isim_torch module, loaded on first use.
#include "isim/base/module_loader.hpp"
#include "isim/policy/torch_module.hpp"

namespace isim::policy {

const TorchModule& Torch() {
  static const TorchModule* module = static_cast<const TorchModule*>(
      LoadModule("isim_torch", "TorchScript policies and network training (LibTorch)"));
  return *module;
}

}  // namespace isim::policy
