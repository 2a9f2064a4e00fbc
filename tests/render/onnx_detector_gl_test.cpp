// A shipped ONNX balloon detector on rendered frames (OSMesa): the detected centre against the
// exact ellipse centre of the balloon's image. Instantiated for each model file that exists:
// render/models/balloon_detector.onnx and balloon_detector_world.onnx (trained on the new world
// mixed with the old; yolov5 layout, one class, input 512 x 288); add a row to kModels for another.
#include <filesystem>

#include <gtest/gtest.h>

#include "isim/base/errors.hpp"
#include "isim/render/detect_regions.hpp"
#include "isim/render/renderer.hpp"
#include "isim/render/sensor.hpp"
#include "isim/render/target_detector.hpp"

namespace isim::render {
namespace {

struct ShippedModel {
  std::string path;    // the ONNX file
  int input_w_px, input_h_px;
  std::string layout;
};

std::vector<ShippedModel> ExistingModels() {
  const ShippedModel kModels[] = {
      {std::string(ISIM_SOURCE_DIR) + "/render/models/balloon_detector.onnx", 512, 288, "yolov5"},
      {std::string(ISIM_SOURCE_DIR) + "/render/models/balloon_detector_world.onnx", 512, 288, "yolov5"},
  };
  std::vector<ShippedModel> found;
  for (const ShippedModel& m : kModels)
    if (std::filesystem::exists(m.path)) found.push_back(m);
  return found;
}

// An OSMesa renderer of the default scene and the parameter's detector (skipped without OSMesa).
class ShippedOnnxDetector : public ::testing::TestWithParam<ShippedModel> {
 protected:
  void SetUp() override {
    try {
      renderer = CreateRenderer(RenderConfig{"osmesa"}, cam, SceneConfig{});
    } catch (const std::exception& e) {
      GTEST_SKIP() << "osmesa: " << e.what();
    }
    config.type = "onnx";
    config.model = GetParam().path;
    config.input_size = {GetParam().input_w_px, GetParam().input_h_px};
    config.layout = GetParam().layout;
    detector = CreateDetector(config, "");
  }

  // The scene both tests render: a balloon of 0.3 m at `p_WT_W`, seen level from (0, 0, -10).
  SceneState StateAt(const Eigen::Vector3d& p_WT_W) const {
    SceneState state;
    state.p_WT_W = p_WT_W;
    state.target_radius_m = 0.3;
    return state;
  }
  CameraPose Pose() const { return StrapdownPose(cam, Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, 0, -10)); }

  // Balloons from near to far, left to right of the optical axis.
  const std::vector<Eigen::Vector3d> balloons = {Eigen::Vector3d(12, -2, -10.5), Eigen::Vector3d(20, 1, -11),
                                                 Eigen::Vector3d(30, 3, -11.5)};
  const CameraConfig cam;
  std::unique_ptr<Renderer> renderer;
  DetectorConfig config;
  std::unique_ptr<TargetDetector> detector;
};
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(ShippedOnnxDetector);

TEST_P(ShippedOnnxDetector, FindsTheRenderedBalloonNearTheEllipseCentre) {
  int found = 0;
  for (const Eigen::Vector3d& p_WT_W : balloons) {
    const SceneState state = StateAt(p_WT_W);
    const CameraPose pose = Pose();
    const Detection d = detector->Detect(renderer->Render(state, pose));
    const SphereImage truth = ProjectSphere(IntrinsicsOf(cam), pose, p_WT_W, state.target_radius_m);
    ASSERT_TRUE(truth.in_image);
    if (!d.detected) continue;
    ++found;
    EXPECT_LT((d.centre_px - truth.centre_px).norm(), 3.0) << "balloon at " << p_WT_W.transpose();
  }
  EXPECT_EQ(found, 3);
}

// Re-detection at native resolution: where the full-frame (letterboxed) path sees the balloon,
// the window of the input size centred near it (as the tracker places it, here 25 px off) and
// the tiled search find the same balloon: centres within 3 px of the full-frame one (the
// full-frame path resolves the frame at 0.4 of its pixels, so 3 px there is ~1 input pixel),
// box edges within 6 px, and both within 3 px of the exact ellipse centre.
TEST_P(ShippedOnnxDetector, WindowAndTilesAgreeWithTheFullFrame) {
  const DetectorConfig& c = config;
  const Intrinsics K = IntrinsicsOf(cam);
  const std::vector<cv::Rect> tiles = TileGrid(K.width_px, K.height_px, c.input_size[0], c.input_size[1], 0.25);
  int compared = 0;
  for (const Eigen::Vector3d& p_WT_W : balloons) {
    const SceneState state = StateAt(p_WT_W);
    const CameraPose pose = Pose();
    const cv::Mat frame = renderer->Render(state, pose);
    const SphereImage truth = ProjectSphere(K, pose, p_WT_W, state.target_radius_m);
    const Detection full = detector->Detect(frame);
    if (!full.detected) continue;
    ++compared;
    const cv::Rect window = WindowAround(truth.centre_px + Eigen::Vector2d(25, -15), c.input_size[0],
                                         c.input_size[1], K.width_px, K.height_px);
    const Detection win = DetectInWindow(detector.get(), frame, window);
    const Detection tiled = DetectTiled(detector.get(), frame, tiles, c.nms_iou);
    for (const auto& [name, d] : {std::pair<const char*, const Detection&>{"window", win}, {"tiles", tiled}}) {
      ASSERT_TRUE(d.detected) << name << " at " << p_WT_W.transpose();
      EXPECT_LT((d.centre_px - full.centre_px).norm(), 3.0) << name << " at " << p_WT_W.transpose();
      EXPECT_LT((d.bbox_px - full.bbox_px).cwiseAbs().maxCoeff(), 6.0) << name << " at " << p_WT_W.transpose();
      EXPECT_LT((d.centre_px - truth.centre_px).norm(), 3.0) << name << " at " << p_WT_W.transpose();
    }
  }
  EXPECT_EQ(compared, 3);
}

INSTANTIATE_TEST_SUITE_P(Models, ShippedOnnxDetector, ::testing::ValuesIn(ExistingModels()));

}  // namespace
}  // namespace isim::render
