#include "isim/render/target_detector.hpp"

#include <filesystem>

#include "isim/base/data_dir.hpp"
#include "isim/base/module_loader.hpp"
#include "isim/render/colour_check.hpp"
#include "isim/render/hsv_detector.hpp"
#include "onnx_module.hpp"

namespace isim::render {

namespace {

// The HSV colour detector behind the interface.
class HsvDetector : public TargetDetector {
 public:
  explicit HsvDetector(const DetectorConfig& config) : detector_(config) {}
  Detection Detect(const cv::Mat& bgr_or_bgra) override { return detector_.Detect(bgr_or_bgra); }

 private:
  RedBalloonDetector detector_;
};

}  // namespace

const OnnxModule& Onnx() {
  static const OnnxModule* module = static_cast<const OnnxModule*>(
      LoadModule("isim_onnx", "the learned target detector (OpenCV DNN)"));
  return *module;
}

void CheckDetectorModel(const std::string& model_path, const DetectorConfig& config) {
  Onnx().CheckModel(model_path, config.input_size.at(0), config.input_size.at(1), config.layout);
}

std::string DetectorModelPath(const DetectorConfig& config, const std::string& scenario_dir) {
  namespace fs = std::filesystem;
  const fs::path given(config.model);
  std::error_code ec;  // a name the file system cannot hold counts as not there
  if (given.empty() || !given.is_relative() || fs::exists(given, ec)) return config.model;
  const fs::path beside = fs::path(scenario_dir) / given;
  return (fs::exists(beside, ec) ? beside : fs::path(DataDir()) / given).string();
}

std::unique_ptr<TargetDetector> CreateDetector(const DetectorConfig& config,
                                               const std::string& scenario_dir) {
  ValidateDetectorConfig(config);
  std::unique_ptr<TargetDetector> detector;
  if (config.type == "onnx") {
    detector = Onnx().MakeDetector(DetectorModelPath(config, scenario_dir), config);
  } else {
    detector = std::make_unique<HsvDetector>(config);
  }
  if (config.colour_check.enabled) return WithColourCheck(std::move(detector), config.colour_check);
  return detector;
}

}  // namespace isim::render
