// Rendered frames against the analytic camera model, for every back-end: OSMesa and EGL where
// they initialise on this machine (skipped otherwise, with the reason), and the no-GL null one.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "isim/render/hsv_detector.hpp"
#include "isim/render/renderer.hpp"
#include "isim/render/sensor.hpp"
#include "isim/base/errors.hpp"

namespace isim::render {
namespace {

constexpr double kDeg = M_PI / 180.0;

bool Usable(const std::string& backend, std::string* why) {
  if (backend == "null") return true;
  if (!BackendCompiledIn(backend)) {
    *why = backend + " not compiled in";
    return false;
  }
  const auto av = AvailableGlBackends();
  if (std::find(av.begin(), av.end(), backend) == av.end()) {
    try {
      CameraConfig tiny;
      tiny.width_px = 64;
      tiny.height_px = 48;
      CreateRenderer(RenderConfig{backend}, tiny, SceneConfig{});
    } catch (const std::exception& e) {
      *why = e.what();
    }
    return false;
  }
  return true;
}

#define SKIP_IF_UNAVAILABLE(backend)                                  \
  do {                                                                \
    std::string why;                                                  \
    if (!Usable(backend, &why)) GTEST_SKIP() << backend << ": " << why; \
  } while (0)

// True if the segment from the camera to the balloon passes near a distractor.
bool Occluded(const SceneConfig& scene, const Eigen::Vector3d& from, const Eigen::Vector3d& to,
              double balloon_radius) {
  for (const DistractorConfig& d : scene.distractors) {
    const double R = std::max(d.radius_m, d.kind == "tree" ? d.canopy_radius_m : 0.0) + 0.3 +
                     balloon_radius;
    for (int i = 0; i <= 400; ++i) {
      const Eigen::Vector3d p = from + (to - from) * (i / 400.0);
      const double horiz = (p.head<2>() - d.base_W_m.head<2>()).norm();
      if (horiz < R && p.z() > d.base_W_m.z() - d.height_m - 0.5) return true;
    }
  }
  return false;
}

CameraPose LookAt(const Eigen::Vector3d& from, const Eigen::Vector3d& at) {
  CameraPose pose;
  const Eigen::Vector3d z = (at - from).normalized();
  const Eigen::Vector3d x = Eigen::Vector3d::UnitZ().cross(z).normalized();
  pose.R_WC.col(0) = x;
  pose.R_WC.col(1) = z.cross(x);
  pose.R_WC.col(2) = z;
  pose.p_WC_W = from;
  return pose;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

class RenderBackend : public ::testing::TestWithParam<std::string> {};

TEST_P(RenderBackend, RenderedCentreMatchesProjection) {
  SKIP_IF_UNAVAILABLE(GetParam());
  const CameraConfig cam;
  const Intrinsics K = IntrinsicsOf(cam);
  const SceneConfig scene;
  auto renderer = CreateRenderer(RenderConfig{GetParam()}, cam, scene);
  RedBalloonDetector detector;
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<double> errors, area_errors;
  double worst = 0.0;
  int frames = 0;
  cv::Mat frame;
  while (frames < 64) {
    // Random vehicle pose, random balloon pixel and distance 2-60 m.
    const Eigen::Vector3d p_WB(-40 + 80 * U(rng), -40 + 80 * U(rng), -(3 + 22 * U(rng)));
    const Eigen::Quaterniond q(RotationFromRpy((-30 + 60 * U(rng)) * kDeg,
                                               (-30 + 60 * U(rng)) * kDeg,
                                               (-180 + 360 * U(rng)) * kDeg));
    const CameraPose pose = StrapdownPose(cam, q, p_WB);
    const double dist = 2.0 + 58.0 * U(rng);
    const Eigen::Vector2d px(60 + (K.width_px - 120) * U(rng), 60 + (K.height_px - 120) * U(rng));
    const Eigen::Vector2d pb = PixelToNormalised(K, px);
    SceneState state;
    state.target_radius_m = 0.15;
    state.p_WT_W = pose.p_WC_W + pose.R_WC * Eigen::Vector3d(pb.x(), pb.y(), 1.0).normalized() * dist;
    if (state.p_WT_W.z() > -0.3) continue;  // under or touching the ground
    if (Occluded(scene, pose.p_WC_W, state.p_WT_W, state.target_radius_m)) continue;
    const SphereImage img = ProjectSphere(K, pose, state.p_WT_W, state.target_radius_m);
    ASSERT_TRUE(img.valid);
    if (img.bbox_px(0) < 2 || img.bbox_px(1) < 2 || img.bbox_px(2) > K.width_px - 3 ||
        img.bbox_px(3) > K.height_px - 3)
      continue;
    ++frames;
    renderer->Render(state, pose, &frame);
    const Detection d = detector.Detect(frame);
    ASSERT_TRUE(d.detected) << "frame " << frames << " dist " << dist;
    const double err = (d.centre_px - img.centre_px).norm();
    worst = std::max(worst, err);
    errors.push_back(err);
    EXPECT_LE(err, 1.5) << "frame " << frames << " dist " << dist;
    if (2.0 * img.semi_axes_px.y() >= 6.0) {
      const double ae = std::abs(d.area_px2 / img.area_px2 - 1.0);
      area_errors.push_back(ae);
      EXPECT_LE(ae, 0.10) << "frame " << frames << " dist " << dist << " area "
                          << d.area_px2 << " vs " << img.area_px2;
    }
  }
  const double median = Median(errors);
  std::printf("%s: %d frames, centre error median %.3f px, max %.3f px; area error median %.3f, "
              "max %.3f over %zu frames >= 6 px\n",
              GetParam().c_str(), frames, median, worst, Median(area_errors),
              area_errors.empty() ? 0.0 : *std::max_element(area_errors.begin(), area_errors.end()),
              area_errors.size());
  RecordProperty("centre_error_median_px", std::to_string(median));
  RecordProperty("centre_error_max_px", std::to_string(worst));
  EXPECT_LE(median, 0.5);
  EXPECT_GE(area_errors.size(), 10u);
}

TEST_P(RenderBackend, NoFalseDetectionOnDistractorsWithoutBalloon) {
  SKIP_IF_UNAVAILABLE(GetParam());
  const CameraConfig cam;
  const SceneConfig scene;
  auto renderer = CreateRenderer(RenderConfig{GetParam()}, cam, scene);
  RedBalloonDetector detector;
  SceneState none;
  none.target_present = false;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  cv::Mat frame;
  int frames = 0;
  for (const DistractorConfig& d : scene.distractors) {
    for (int k = 0; k < 4; ++k) {
      // Look at the object's middle from 4-40 m, from various sides and heights.
      const double range = 4.0 + 36.0 * U(rng), bearing = 2 * M_PI * U(rng);
      const Eigen::Vector3d at = d.base_W_m - Eigen::Vector3d(0, 0, 0.5 * d.height_m);
      const Eigen::Vector3d from =
          at + Eigen::Vector3d(range * std::cos(bearing), range * std::sin(bearing),
                               -(1.0 + 10.0 * U(rng)) + 0.5 * d.height_m);
      renderer->Render(none, LookAt(from, at), &frame);
      ++frames;
      EXPECT_FALSE(detector.Detect(frame).detected) << d.kind << " rgb " << d.rgb.transpose();
    }
  }
  // And the default view, balloon removed.
  renderer->Render(none, StrapdownPose(cam, Eigen::Quaterniond::Identity(), {0, 0, -10}), &frame);
  EXPECT_FALSE(detector.Detect(frame).detected);
  EXPECT_GE(frames, 20);
}

TEST_P(RenderBackend, SkyAboveGroundBelow) {
  SKIP_IF_UNAVAILABLE(GetParam());
  const CameraConfig cam;
  auto renderer = CreateRenderer(RenderConfig{GetParam()}, cam, SceneConfig{});
  SceneState none;
  none.target_present = false;
  const cv::Mat img =
      renderer->Render(none, StrapdownPose(cam, Eigen::Quaterniond::Identity(), {0, 0, -10}));
  ASSERT_EQ(img.rows, 720);
  ASSERT_EQ(img.cols, 1280);
  ASSERT_EQ(img.type(), CV_8UC3);
  const cv::Vec3b top = img.at<cv::Vec3b>(5, 640), bottom = img.at<cv::Vec3b>(715, 100);
  EXPECT_GT(top[0], top[2]);        // sky: blue over red
  EXPECT_GT(bottom[1], bottom[2]);  // grass: green over red
  EXPECT_GT(bottom[1], bottom[0]);  // ... and over blue
  // The horizon is at v = cy + f tan(15°) = 531: sky just above, ground just below.
  const cv::Vec3b above = img.at<cv::Vec3b>(525, 1200), below = img.at<cv::Vec3b>(545, 1200);
  EXPECT_GT(above[0], above[1] - 40);
  EXPECT_GT(below[1], below[0]);
}

// Views that put each of the background's bands (zenith, sky gradient, horizon, fog band, near
// ground) and their cut lines in different places, objects close enough to reach the camera
// plane, and a camera below the ground plane.
std::vector<std::pair<SceneState, CameraPose>> AssortedViews() {
  const CameraConfig cam;
  std::vector<std::pair<SceneState, CameraPose>> out;
  SceneState s;
  s.p_WT_W = {20, 1, -10.5};
  auto add = [&](double roll, double pitch, double yaw, const Eigen::Vector3d& p) {
    out.emplace_back(s, StrapdownPose(cam, Eigen::Quaterniond(RotationFromRpy(roll, pitch, yaw)), p));
  };
  add(0.1, -0.1, 0.05, {0, 0, -10});
  add(0.0, 1.2, 0.0, {0, 0, -10});     // looking up: zenith colour
  add(0.3, -1.3, 0.4, {5, 3, -2});     // looking down at the grass
  add(-0.6, -0.2, 2.5, {100, -40, -60});
  add(1.2, 0.1, -1.0, {-30, 20, -0.5});  // rolled, just above the ground: cut lines steep
  add(0.0, 0.0, 0.0, {0, 0, 3});       // below the ground plane: all sky
  const SceneConfig scene;
  for (const DistractorConfig& d : scene.distractors) {  // a distractor filling the view
    const Eigen::Vector3d base = d.base_W_m;
    out.emplace_back(s, LookAt(base + Eigen::Vector3d(1.2 * d.radius_m + 0.3, 0.1, -2.0),
                               base + Eigen::Vector3d(0, 0, -2.0)));
  }
  s.target_present = true;  // the balloon close in, and next to the camera
  s.p_WT_W = {1.0, 0.05, -10.1};
  add(0.0, 0.0, 0.0, {0, 0, -10});
  s.p_WT_W = {0.1, 0.05, -10.0};
  add(0.0, 0.0, 0.0, {0, 0, -10});
  return out;
}

// The colour buffer is never cleared and depth is cleared only where objects can land, so a
// frame must not depend on what the renderer drew before: render each view after a different
// view, and compare with a fresh renderer's first frame.
TEST_P(RenderBackend, FrameDoesNotDependOnThePreviousFrame) {
  SKIP_IF_UNAVAILABLE(GetParam());
  const CameraConfig cam;
  const auto views = AssortedViews();
  auto reused = CreateRenderer(RenderConfig{GetParam()}, cam, SceneConfig{});
  for (std::size_t i = 0; i < views.size(); ++i) {
    const auto& [prev_state, prev_pose] = views[(i + 3) % views.size()];
    reused->Render(prev_state, prev_pose);
    const cv::Mat again = reused->Render(views[i].first, views[i].second);
    auto fresh = CreateRenderer(RenderConfig{GetParam()}, cam, SceneConfig{});
    const cv::Mat first = fresh->Render(views[i].first, views[i].second);
    cv::Mat diff;
    cv::absdiff(again, first, diff);
    EXPECT_EQ(cv::countNonZero(diff.reshape(1)), 0) << "view " << i;
  }
}

TEST_P(RenderBackend, RenderBgraIsRenderWithOpaqueAlpha) {
  SKIP_IF_UNAVAILABLE(GetParam());
  const CameraConfig cam;
  auto renderer = CreateRenderer(RenderConfig{GetParam()}, cam, SceneConfig{});
  int k = 0;
  for (const auto& [state, pose] : AssortedViews()) {
    const cv::Mat bgr = renderer->Render(state, pose);
    cv::Mat bgra;
    renderer->RenderBgra(state, pose, &bgra);
    ASSERT_EQ(bgra.type(), CV_8UC4);
    ASSERT_EQ(bgra.size(), bgr.size());
    std::vector<cv::Mat> ch;
    cv::split(bgra, ch);
    EXPECT_EQ(cv::countNonZero(ch[3] != 255), 0) << "view " << k;
    cv::Mat b3, diff;
    cv::merge(std::vector<cv::Mat>{ch[0], ch[1], ch[2]}, b3);
    cv::absdiff(b3, bgr, diff);
    EXPECT_EQ(cv::countNonZero(diff.reshape(1)), 0) << "view " << k;
    ++k;
  }
}

// A stripe period that is not the grid period takes the ground shader's general stripe path.
TEST(RenderBackends, StripesOffTheGridPeriodStillDrawAField) {
  const std::vector<std::string> backends = AvailableGlBackends();
  if (backends.empty()) GTEST_SKIP() << "no GL back-end initialises here";
  const CameraConfig cam;
  SceneConfig on_grid, off_grid;
  off_grid.ground.stripe_width_m = 3.0;  // grid 10 m, stripe period 6 m
  SceneState none;
  none.target_present = false;
  const CameraPose pose = StrapdownPose(cam, Eigen::Quaterniond(RotationFromRpy(0, -0.6, 0.3)),
                                        {3, 2, -8});
  for (const std::string& backend : backends) {
    auto a = CreateRenderer(RenderConfig{backend}, cam, on_grid);
    auto b = CreateRenderer(RenderConfig{backend}, cam, off_grid);
    const cv::Mat ia = a->Render(none, pose), ib = b->Render(none, pose);
    // The lower part is ground either way; the stripes differ, the mean colour does not.
    const cv::Rect low(0, 420, 1280, 300);
    cv::Mat diff;
    cv::absdiff(ia(low), ib(low), diff);
    const int differing = cv::countNonZero(diff.reshape(1) > 8);
    EXPECT_GT(differing, 3 * 1280 * 300 / 20) << backend;  // stripes moved over much of it
    const cv::Scalar mean_a = cv::mean(ia(low)), mean_b = cv::mean(ib(low));
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(mean_a[c], mean_b[c], 6.0) << backend << " channel " << c;
    for (const cv::Mat& img : {ia, ib}) {
      const cv::Vec3b g = img.at<cv::Vec3b>(700, 640);
      EXPECT_GT(g[1], g[2]) << backend;
      EXPECT_GT(g[1], g[0]) << backend;
    }
  }
}

TEST_P(RenderBackend, SensorTrackMatchesOracleOnScriptedFlight) {
  // A scripted pass at 15 m/s by a balloon, swaying: the rendered detection track, converted to
  // gimbal coordinates, matches the oracle's within the detector tolerance.
  SKIP_IF_UNAVAILABLE(GetParam());
  const CameraConfig cam;
  const Intrinsics K = IntrinsicsOf(cam);
  SensorConfig oracle_cfg, render_cfg;
  oracle_cfg.conversion = render_cfg.conversion = "exact";
  render_cfg.source = "render";
  render_cfg.render.backend = GetParam();
  const SceneConfig scene;
  CameraSensor oracle(cam, oracle_cfg, scene), rendered(cam, render_cfg, scene);
  std::mt19937_64 rng(3);
  const Eigen::Vector3d balloon(40.0, 2.5, -11.0);
  int both = 0, disagree = 0;
  double worst_s = 0.0, worst_g = 0.0;
  for (int k = 0; k < 28; ++k) {
    WorldSample s;
    s.t_s = 0.1 * k;
    s.p_WB_W = {-2.0 + 15.0 * s.t_s, 0.3 * std::sin(3.0 * s.t_s), -10.0};
    s.q_WB = Eigen::Quaterniond(RotationFromRpy(8 * kDeg * std::sin(4.0 * s.t_s),
                                                (-12 + 4 * std::sin(2.5 * s.t_s)) * kDeg,
                                                3 * kDeg * std::sin(1.5 * s.t_s)));
    s.p_WT_W = balloon;
    oracle.Capture(s, &rng);
    rendered.Capture(s, &rng);
    const SensorOutput o = oracle.Latest(s.t_s), r = rendered.Latest(s.t_s);
    const SphereImage img = ProjectSphere(K, StrapdownPose(cam, s.q_WB, s.p_WB_W), balloon, 0.15);
    const bool inside = img.valid && img.bbox_px(0) > 1 && img.bbox_px(1) > 1 &&
                        img.bbox_px(2) < K.width_px - 2 && img.bbox_px(3) < K.height_px - 2;
    if (!inside) continue;
    if (o.detected != r.detected) {
      ++disagree;
      continue;
    }
    if (!o.detected) continue;
    ++both;
    const double es = (o.strapdown.centre_px - r.strapdown.centre_px).norm();
    const double eg = (o.p_g_px - r.p_g_px).norm();
    worst_s = std::max(worst_s, es);
    worst_g = std::max(worst_g, eg);
    EXPECT_LE(es, 1.5) << "t " << s.t_s;
    EXPECT_LE(eg, 2.0) << "t " << s.t_s;
  }
  std::printf("%s: %d frames detected by both, worst strapdown %.2f px, worst gimbal %.2f px\n",
              GetParam().c_str(), both, worst_s, worst_g);
  EXPECT_EQ(disagree, 0);
  EXPECT_GE(both, 20);
}

TEST_P(RenderBackend, DefaultSnapshotDetectsBalloon) {
  SKIP_IF_UNAVAILABLE(GetParam());
  const CameraConfig cam;
  SensorConfig cfg;
  cfg.render.backend = GetParam();
  WorldSample s;
  s.p_WB_W = {0, 0, -10};
  s.p_WT_W = {30, 2, -11};
  Detection d;
  const cv::Mat img = RenderSnapshot(cam, cfg, SceneConfig{}, s, &d);
  ASSERT_TRUE(d.detected);
  const SphereImage truth = ProjectSphere(IntrinsicsOf(cam), StrapdownPose(cam, s.q_WB, s.p_WB_W),
                                          s.p_WT_W, s.target_radius_m);
  EXPECT_LT((d.centre_px - truth.centre_px).norm(), 1.0);
  EXPECT_TRUE(cv::imwrite(::testing::TempDir() + "/snapshot_" + GetParam() + ".png", img));
}

INSTANTIATE_TEST_SUITE_P(Backends, RenderBackend, ::testing::Values("osmesa", "egl", "null"),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });

TEST(RenderBackends, OsmesaAndEglDrawTheSameImage) {
  SKIP_IF_UNAVAILABLE("osmesa");
  SKIP_IF_UNAVAILABLE("egl");
  const CameraConfig cam;
  const SceneConfig scene;
  auto a = CreateRenderer(RenderConfig{"osmesa"}, cam, scene);
  auto b = CreateRenderer(RenderConfig{"egl"}, cam, scene);
  SceneState state;
  state.p_WT_W = {20, 1, -10.5};
  const CameraPose pose =
      StrapdownPose(cam, Eigen::Quaterniond(RotationFromRpy(0.1, -0.1, 0.05)), {0, 0, -10});
  // Interleaved use also checks that switching contexts works in one thread.
  const cv::Mat ia = a->Render(state, pose), ib = b->Render(state, pose);
  const cv::Mat ia2 = a->Render(state, pose);
  cv::Mat diff;
  cv::absdiff(ia, ib, diff);
  double max_diff = 0.0;
  cv::minMaxLoc(diff.reshape(1), nullptr, &max_diff);
  EXPECT_LE(max_diff, 2.0);
  cv::absdiff(ia, ia2, diff);
  EXPECT_EQ(cv::countNonZero(diff.reshape(1)), 0);
}

TEST(RenderBackends, UnknownBackendIsInputError) {
  EXPECT_THROW(CreateRenderer(RenderConfig{"vulkan"}, CameraConfig{}, SceneConfig{}), InputError);
}

}  // namespace
}  // namespace isim::render
