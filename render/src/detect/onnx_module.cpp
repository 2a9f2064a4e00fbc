// The isim_onnx module's entry point (onnx_module.hpp): the learned detector of
// onnx_detector.hpp, the module's only code that links OpenCV's DNN module.
#include "onnx_module.hpp"

#include <cstring>

#include "isim/base/module_loader.hpp"
#include "isim/render/onnx_detector.hpp"

namespace isim::render {
namespace {

class DnnModule final : public OnnxModule {
 public:
  void CheckModel(const std::string& model_path, int input_w_px, int input_h_px,
                  const std::string& layout) const override {
    CheckOnnxModel(model_path, input_w_px, input_h_px, layout);
  }
  std::unique_ptr<TargetDetector> MakeDetector(const std::string& model_path,
                                               const DetectorConfig& config) const override {
    return std::make_unique<OnnxDetector>(model_path, config);
  }
};

}  // namespace
}  // namespace isim::render

extern "C" __attribute__((visibility("default"))) const void* isim_module_isim_onnx(const char* abi) {
  static const isim::render::DnnModule module;
  return std::strcmp(abi, isim::kModuleAbi) == 0 ? &module : nullptr;
}
