// The learned detector behind an interface (private to render/): OpenCV's DNN module is linked
// only by the isim_onnx module (libisim_onnx.so, isim/base/module_loader.hpp), which a process
// loads the first time a scenario with `sensor.detector.type: onnx` is checked or flown.
#pragma once

#include <memory>
#include <string>

#include "isim/render/target_detector.hpp"

namespace isim::render {

// What the module provides; each behaves (and throws) as onnx_detector.hpp documents.
class OnnxModule {
 public:
  virtual void CheckModel(const std::string& model_path, int input_w_px, int input_h_px,
                          const std::string& layout) const = 0;
  virtual std::unique_ptr<TargetDetector> MakeDetector(const std::string& model_path,
                                                       const DetectorConfig& config) const = 0;

 protected:
  ~OnnxModule() = default;
};

// The module, loaded on first use; std::runtime_error naming the files tried if it cannot be.
const OnnxModule& Onnx();

}  // namespace isim::render
