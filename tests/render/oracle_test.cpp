// Oracle sensor: analytic detections with noise and dropouts.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "isim/render/oracle.hpp"

namespace isim::render {
namespace {

struct OracleScene {
  CameraConfig camera;
  Intrinsics K = IntrinsicsOf(camera);
  CameraPose pose = StrapdownPose(camera, Eigen::Quaterniond::Identity(), {0, 0, -10});
  SceneState state;
  OracleScene() {
    state.p_WT_W = {30.0, 2.0, -11.0};
    state.target_radius_m = 0.15;
  }
};

TEST(Oracle, NoiseFreeDetectionIsTheSphereImage) {
  OracleScene s;
  std::mt19937_64 rng(1);
  const Detection d = OracleDetect(OracleConfig{}, s.K, s.pose, s.state, &rng);
  const SphereImage img = ProjectSphere(s.K, s.pose, s.state.p_WT_W, 0.15);
  ASSERT_TRUE(d.detected);
  EXPECT_EQ((d.centre_px - img.centre_px).norm(), 0.0);
  EXPECT_EQ((d.bbox_px - img.bbox_px).norm(), 0.0);
  EXPECT_DOUBLE_EQ(d.area_px2, img.area_px2);
  // Box width from radius and distance: about 2 f r / depth (depth = camera-frame z).
  const double depth = (s.pose.R_WC.transpose() * (s.state.p_WT_W - s.pose.p_WC_W)).z();
  EXPECT_NEAR(d.bbox_px(2) - d.bbox_px(0), 2 * 640 * 0.15 / depth, 0.05);
}

TEST(Oracle, InvisibleTargetsAreNotReported) {
  OracleScene s;
  std::mt19937_64 rng(1);
  OracleConfig c;
  SceneState behind = s.state;
  behind.p_WT_W = {-30, 0, -10};
  EXPECT_FALSE(OracleDetect(c, s.K, s.pose, behind, &rng).detected);
  SceneState outside = s.state;
  outside.p_WT_W = {10, 30, -10};
  EXPECT_FALSE(OracleDetect(c, s.K, s.pose, outside, &rng).detected);
  SceneState absent = s.state;
  absent.target_present = false;
  EXPECT_FALSE(OracleDetect(c, s.K, s.pose, absent, &rng).detected);
  c.min_diameter_px = 10.0;  // the 30 m balloon is ~6 px across
  EXPECT_FALSE(OracleDetect(c, s.K, s.pose, s.state, &rng).detected);
}

TEST(Oracle, DropoutRateAndNoiseSpreadFollowConfig) {
  OracleScene s;
  OracleConfig c;
  c.dropout_probability = 0.3;
  c.pixel_noise_px = 0.8;
  std::mt19937_64 rng(42);
  const Eigen::Vector2d truth = ProjectSphere(s.K, s.pose, s.state.p_WT_W, 0.15).centre_px;
  int reported = 0;
  double sum2 = 0.0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const Detection d = OracleDetect(c, s.K, s.pose, s.state, &rng);
    if (!d.detected) continue;
    ++reported;
    sum2 += (d.centre_px - truth).squaredNorm();
  }
  EXPECT_NEAR(reported / double(n), 0.7, 0.015);
  EXPECT_NEAR(std::sqrt(sum2 / (2.0 * reported)), 0.8, 0.02);
}

TEST(Oracle, SameSeedSameSequence) {
  OracleScene s;
  OracleConfig c;
  c.dropout_probability = 0.2;
  c.pixel_noise_px = 1.0;
  std::mt19937_64 a(9), b(9);
  for (int i = 0; i < 100; ++i) {
    const Detection da = OracleDetect(c, s.K, s.pose, s.state, &a);
    const Detection db = OracleDetect(c, s.K, s.pose, s.state, &b);
    ASSERT_EQ(da.detected, db.detected);
    ASSERT_EQ(da.centre_px, db.centre_px);
  }
}

}  // namespace
}  // namespace isim::render
