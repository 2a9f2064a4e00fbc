// The detector the camera sensor runs on each rendered frame, behind one small interface: the
// HSV colour detector (hsv_detector.hpp) or a learned detector loaded from an ONNX file
// (onnx_detector.hpp), chosen by DetectorConfig::type. The learned one runs in the isim_onnx
// module (isim/base/module_loader.hpp), loaded the first time it is needed, so only the
// processes that use it load OpenCV's DNN module.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "isim/render/detection.hpp"

namespace isim::render {

// One detector per thread (each holds scratch buffers, the ONNX one its own cv::dnn::Net).
class TargetDetector {
 public:
  virtual ~TargetDetector() = default;
  // bgr_or_bgra: CV_8UC3 (BGR) or CV_8UC4 (BGRA, alpha ignored), InvariantError otherwise.
  // Returns the best target in STRAPDOWN pixels (camera.hpp's convention), detected = false if
  // none.
  virtual Detection Detect(const cv::Mat& bgr_or_bgra) = 0;
  // Up to max_count (>= 1) distinct targets, best first, each detected; the first is Detect's.
  // Empty when Detect finds nothing. This default is Detect's one target (the colour detector);
  // the learned one lists its NMS survivors.
  virtual std::vector<Detection> DetectAll(const cv::Mat& bgr_or_bgra, int max_count) {
    (void)max_count;
    Detection d = Detect(bgr_or_bgra);
    if (!d.detected) return {};
    return {d};
  }
};

// The ONNX file of a type "onnx" config: `model` as given if it exists (absolute, or relative to
// the working folder), else beside the scenario (scenario_dir / model) if it exists there, else
// in isim::DataDir() / model (reported as missing by the caller when absent). Never throws.
std::string DetectorModelPath(const DetectorConfig& config, const std::string& scenario_dir);

// CheckOnnxModel (onnx_detector.hpp) of a type "onnx" config's model file at its input size and
// layout, through the isim_onnx module: InputError "<model_path>: <reason>" as that documents.
void CheckDetectorModel(const std::string& model_path, const DetectorConfig& config);

// The detector of config.type. Throws FieldError for a bad config (ValidateDetectorConfig) and
// InputError "<model file>: <reason>" when the ONNX model cannot be read.
std::unique_ptr<TargetDetector> CreateDetector(const DetectorConfig& config,
                                               const std::string& scenario_dir);

}  // namespace isim::render
