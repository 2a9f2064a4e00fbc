#include "isim/render/target_detector.hpp"

#include <filesystem>

#include "isim/base/data_dir.hpp"
#include "isim/render/hsv_detector.hpp"
#include "isim/render/onnx_detector.hpp"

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
  if (config.type == "onnx")
    return std::make_unique<OnnxDetector>(DetectorModelPath(config, scenario_dir), config);
  return std::make_unique<HsvDetector>(config);
}

}  // namespace isim::render
