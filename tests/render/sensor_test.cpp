// The camera sensor in the loop (oracle source; the rendered source is in render_gl_test).
#include <cmath>
#include <random>
#include <vector>

#include <opencv2/core.hpp>

#include <gtest/gtest.h>

#include "isim/render/sensor.hpp"
#include "isim/render/detect_regions.hpp"
#include "isim/base/errors.hpp"

namespace isim::render {
namespace {

constexpr double kDeg = M_PI / 180.0;

Eigen::Quaterniond Rolling(double t) {
  return Eigen::Quaterniond(RotationFromRpy(20.0 * kDeg * std::sin(2.0 * t), -5.0 * kDeg, 0.3));
}

WorldSample Sample(double t) {
  WorldSample s;
  s.t_s = t;
  s.p_WB_W = {0, 0, -10};
  s.q_WB = Rolling(t);
  s.p_WT_W = s.p_WB_W + 30.0 * Eigen::Vector3d(std::cos(0.3), std::sin(0.3), 0.0);
  return s;
}

// The rendered source through the no-GL back-end.
SensorConfig NullRenderedSensor() {
  SensorConfig cfg;
  cfg.source = "render";
  cfg.render.backend = "null";
  return cfg;
}

TEST(CameraSensor, OutputArrivesAfterLatencyAtCameraRate) {
  CameraConfig cam;
  cam.latency_s = 0.15;
  SensorConfig cfg;
  CameraSensor sensor(cam, cfg, SceneConfig{});
  std::mt19937_64 rng(1);
  std::vector<double> captures;
  long last_frame = -1;
  for (int k = 0; k <= 100; ++k) {  // 100 Hz loop for 1 s
    const double t = 0.01 * k;
    while (sensor.NextCaptureTime() <= t + 1e-9) {
      captures.push_back(sensor.NextCaptureTime());
      sensor.Capture(Sample(sensor.NextCaptureTime()), &rng);
    }
    const SensorOutput out = sensor.Latest(t);
    if (t < 0.15 - 1e-9) {
      EXPECT_FALSE(out.has_frame) << t;
      continue;
    }
    ASSERT_TRUE(out.has_frame) << t;
    // Newest frame whose capture + latency <= t.
    const long expected = static_cast<long>(std::floor((t - 0.15) * 10.0 + 1e-6));
    EXPECT_EQ(out.frame_index, expected) << t;
    EXPECT_NEAR(out.capture_time_s, 0.1 * expected, 1e-9);
    EXPECT_NEAR(out.available_time_s, out.capture_time_s + 0.15, 1e-12);
    EXPECT_LE(out.available_time_s, t + 1e-9);
    EXPECT_GE(out.frame_index, last_frame);
    last_frame = out.frame_index;
  }
  ASSERT_EQ(captures.size(), 11u);
  EXPECT_NEAR(captures[10], 1.0, 1e-9);
}

TEST(CameraSensor, ReportsGimbalCoordinatesOfTargetOnGimbalAxis) {
  CameraConfig cam;
  SensorConfig cfg;
  cfg.conversion = "exact";
  CameraSensor sensor(cam, cfg, SceneConfig{});
  std::mt19937_64 rng(1);
  for (int k = 0; k < 10; ++k) {
    const WorldSample s = Sample(0.1 * k + 0.05);
    sensor.Capture(s, &rng);
    const SensorOutput out = sensor.Latest(s.t_s);
    ASSERT_TRUE(out.detected);
    // Ellipse centre vs sphere-centre direction: at 30 m the difference is far below a pixel.
    EXPECT_LT(640.0 * out.p_bar_g.norm(), 0.05) << k;
    EXPECT_NEAR(out.c_z_true_m, 30.0, 1e-9);
    EXPECT_LT(out.p_bar_g_true.norm(), 1e-12);
    EXPECT_EQ(out.q_WB_used.coeffs(), s.q_WB.normalized().coeffs());
    EXPECT_NEAR((out.p_g_px - 640.0 * out.p_bar_g).norm(), 0.0, 1e-12);
    // The strapdown coordinates themselves move with the roll.
    if (std::abs(std::sin(2.0 * s.t_s)) > 0.3) {
      EXPECT_GT(out.p_bar_s.norm(), 0.05);
    }
  }
}

TEST(CameraSensor, AttitudeTimeOffsetUsesLaterAttitude) {
  CameraConfig cam;
  cam.latency_s = 0.1;
  SensorConfig cfg;
  cfg.attitude_time_offset_s = 0.04;
  cfg.conversion = "exact";
  CameraSensor sensor(cam, cfg, SceneConfig{});
  std::mt19937_64 rng(1);
  int checked = 0;
  for (int k = 0; k <= 200; ++k) {  // 200 Hz attitude
    const double t = 0.005 * k;
    sensor.RecordAttitude(t, Rolling(t));
    while (sensor.NextCaptureTime() <= t + 1e-9) sensor.Capture(Sample(sensor.NextCaptureTime()), &rng);
    const SensorOutput out = sensor.Latest(t);
    if (!out.has_frame) continue;
    EXPECT_NEAR(out.attitude_time_s, out.capture_time_s + 0.04, 1e-12);
    // Slerp between 5 ms samples of a smooth roll: within 1e-4 rad of the true attitude.
    EXPECT_LT(out.q_WB_used.angularDistance(Rolling(out.attitude_time_s)), 1e-4);
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

TEST(CameraSensor, DesynchronisedAttitudeShiftsGimbalCoordinates) {
  // The frame is converted when it becomes available, so a later attitude needs latency.
  CameraConfig cam;
  cam.latency_s = 0.05;
  SensorConfig sync, late;
  sync.conversion = late.conversion = "exact";
  late.attitude_time_offset_s = 0.05;
  CameraSensor a(cam, sync, SceneConfig{}), b(cam, late, SceneConfig{});
  std::mt19937_64 rng(1);
  double worst_sync = 0, worst_late = 0;
  for (int k = 0; k <= 100; ++k) {
    const double t = 0.01 * k;
    a.RecordAttitude(t, Rolling(t));
    b.RecordAttitude(t, Rolling(t));
    while (a.NextCaptureTime() <= t + 1e-9) a.Capture(Sample(a.NextCaptureTime()), &rng);
    while (b.NextCaptureTime() <= t + 1e-9) b.Capture(Sample(b.NextCaptureTime()), &rng);
    worst_sync = std::max(worst_sync, a.Latest(t).p_g_px.norm());
    worst_late = std::max(worst_late, b.Latest(t).p_g_px.norm());
  }
  EXPECT_LT(worst_sync, 0.05);
  // 40 deg/s roll rate x 50 ms = 2 deg of roll error, on a target ~15 deg off the camera axis.
  EXPECT_GT(worst_late, 1.0);
}

TEST(CameraSensor, BadConfigIsInputError) {
  SensorConfig cfg;
  cfg.conversion = "approximate";
  EXPECT_THROW(CameraSensor(CameraConfig{}, cfg, SceneConfig{}), InputError);
  cfg = SensorConfig{};
  cfg.source = "lidar";
  EXPECT_THROW(CameraSensor(CameraConfig{}, cfg, SceneConfig{}), InputError);
}

TEST(CameraSensor, NullRendererPathDetectsLikeTheOracle) {
  // The "render" source through the no-GL back-end: same answer as the oracle within a pixel.
  CameraConfig cam;
  SensorConfig oracle_cfg, render_cfg = NullRenderedSensor();
  CameraSensor oracle(cam, oracle_cfg, SceneConfig{}), rendered(cam, render_cfg, SceneConfig{});
  std::mt19937_64 rng(1);
  for (int k = 0; k < 5; ++k) {
    WorldSample s = Sample(0.1 * k);
    s.p_WT_W = s.p_WB_W + Eigen::Vector3d(12.0, 1.0 + 0.3 * k, -2.0);
    oracle.Capture(s, &rng);
    rendered.Capture(s, &rng);
    const SensorOutput o = oracle.Latest(s.t_s), r = rendered.Latest(s.t_s);
    ASSERT_TRUE(o.detected && r.detected);
    EXPECT_LT((o.strapdown.centre_px - r.strapdown.centre_px).norm(), 0.5);
    EXPECT_LT((o.p_g_px - r.p_g_px).norm(), 0.6);
  }
}

TEST(CameraSensor, OnnxDetectorFeedsTheSameDetectionOutput) {
  // tiny_boxes.onnx always answers (10, 20, 50, 60) at 0.7 in input pixels; a 1280 x 720 frame
  // into 320 x 192 is r = 0.25 with a 6 px top pad: x = x_in / 0.25 - 0.5, y = (y_in - 6) / 0.25 - 0.5.
  CameraConfig cam;
  SensorConfig cfg = NullRenderedSensor();
  cfg.detector.type = "onnx";
  cfg.detector.model = "tiny_boxes.onnx";
  cfg.detector.input_size = {320, 192};
  cfg.detector.layout = "boxes";
  cfg.base_dir = ISIM_RENDER_TEST_DATA;
  CameraSensor sensor(cam, cfg, SceneConfig{});
  std::mt19937_64 rng(1);
  sensor.Capture(Sample(0.0), &rng);
  const SensorOutput out = sensor.Latest(0.0);
  ASSERT_TRUE(out.strapdown.detected);
  EXPECT_NEAR(out.strapdown.centre_px.x(), 119.5, 1e-4);
  EXPECT_NEAR(out.strapdown.centre_px.y(), 135.5, 1e-4);
  EXPECT_NEAR(out.strapdown.confidence, 0.7, 1e-6);
  EXPECT_TRUE(out.p_bar_s.isApprox(PixelToNormalised(sensor.intrinsics(), out.strapdown.centre_px)));
}

}  // namespace
}  // namespace isim::render

namespace isim::render {
namespace {

TEST(CameraSensor, DefaultEffectsKeepTheCleanFrameBitForBit) {
  CameraConfig cam;
  SensorConfig cfg = NullRenderedSensor();
  cfg.keep_frames = true;
  ASSERT_FALSE(cfg.effects.any());
  CameraSensor sensor(cam, cfg, SceneConfig{});
  RenderConfig rc;
  rc.backend = "null";
  auto reference = CreateRenderer(rc, cam, SceneConfig{});
  std::mt19937_64 rng(1), untouched(1);
  for (int k = 0; k < 3; ++k) {
    WorldSample s = Sample(0.1 * k);
    s.p_WT_W = s.p_WB_W + Eigen::Vector3d(12.0, 1.0 + 0.3 * k, -2.0);
    s.v_WB_W = Eigen::Vector3d(5.0, 3.0, 0.0);  // ignored without effects
    s.w_WB_B = Eigen::Vector3d(0.5, 0.1, 0.2);
    sensor.Capture(s, &rng);
    SceneState state;
    state.p_WT_W = s.p_WT_W;
    state.target_radius_m = s.target_radius_m;
    const cv::Mat clean = reference->Render(state, StrapdownPose(cam, s.q_WB, s.p_WB_W));
    ASSERT_EQ(sensor.last_frame().size(), clean.size());
    EXPECT_EQ(cv::norm(sensor.last_frame(), clean, cv::NORM_INF), 0.0) << k;
  }
  EXPECT_EQ(rng(), untouched());  // the clean path draws nothing
}

TEST(CameraSensor, EffectsNeedTheRenderSourceAndValidConfigs) {
  SensorConfig cfg;
  cfg.effects.noise.enabled = true;
  try {
    CameraSensor(CameraConfig{}, cfg, SceneConfig{});
    FAIL() << "effects accepted on the oracle";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.key(), "sensor.effects");
  }
  cfg = NullRenderedSensor();
  cfg.effects.rolling_shutter.bands = 1;
  try {
    CameraSensor(CameraConfig{}, cfg, SceneConfig{});
    FAIL() << "bands = 1 accepted";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.key(), "sensor.effects.rolling_shutter.bands");
  }
}

TEST(CameraSensor, NoisyCapturesAreReproducibleFromTheRunGenerator) {
  CameraConfig cam;
  SensorConfig cfg = NullRenderedSensor();
  cfg.keep_frames = true;
  cfg.effects.noise.enabled = true;
  CameraSensor a(cam, cfg, SceneConfig{}), b(cam, cfg, SceneConfig{}), c(cam, cfg, SceneConfig{});
  std::mt19937_64 ra(9), rb(9), rc(10);
  WorldSample s = Sample(0.0);
  s.p_WT_W = s.p_WB_W + Eigen::Vector3d(12.0, 1.0, -2.0);
  a.Capture(s, &ra);
  b.Capture(s, &rb);
  c.Capture(s, &rc);
  EXPECT_EQ(cv::norm(a.last_frame(), b.last_frame(), cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a.last_frame(), c.last_frame(), cv::NORM_INF), 0.0);
  // The noisy frame still yields the balloon.
  EXPECT_TRUE(a.Latest(0.0).detected);
}

}  // namespace
}  // namespace isim::render

namespace isim::render {
namespace {

// The tracker in the sensor (oracle source with dropouts; a target crossing the view at constant
// velocity, the attitude fixed): a frame with a detection reports it unchanged, not coasted; a
// dropped frame while the track lives reports the prediction, coasted, and once the track has
// had 3 detections (a velocity) within 1 px of the target's true image position (it moves
// ~3 px a frame); without the tracker the same frames report no detection.
TEST(CameraSensor, TrackerCoastsThroughOracleDropouts) {
  const CameraConfig cam;
  const Intrinsics K = IntrinsicsOf(cam);
  SensorConfig raw_cfg;
  raw_cfg.oracle.dropout_probability = 0.3;
  SensorConfig tracked_cfg = raw_cfg;
  tracked_cfg.tracker.enabled = true;
  tracked_cfg.tracker.confirm_hits = 1;
  tracked_cfg.tracker.confirm_window = 1;
  tracked_cfg.tracker.max_coast_frames = 50;
  CameraSensor raw(cam, raw_cfg, SceneConfig{}), tracked(cam, tracked_cfg, SceneConfig{});
  std::mt19937_64 rng_raw(3), rng_tracked(3);  // the tracker draws nothing: the same dropouts
  const Eigen::Quaterniond q(RotationFromRpy(0.0, -0.1, 0.0));
  int coasted = 0, coasted_with_velocity = 0, seen = 0;
  for (int k = 0; k < 60; ++k) {
    WorldSample s;
    s.t_s = 0.1 * k;
    s.p_WB_W = {0, 0, -10};
    s.q_WB = q;
    s.p_WT_W = {40.0, -6.0 + 0.2 * k, -10.0};
    raw.Capture(s, &rng_raw);
    tracked.Capture(s, &rng_tracked);
    const SensorOutput r = raw.Latest(s.t_s), t = tracked.Latest(s.t_s);
    if (r.strapdown.detected) {
      ++seen;
      EXPECT_FALSE(t.coasted) << k;
      EXPECT_EQ(t.strapdown.centre_px, r.strapdown.centre_px) << k;
    } else if (seen > 0) {
      ++coasted;
      ASSERT_TRUE(t.coasted) << k;
      ASSERT_TRUE(t.detected) << k;
      EXPECT_FALSE(r.detected) << k;
      if (seen < 3) continue;
      ++coasted_with_velocity;
      const Eigen::Vector2d truth = ProjectPoint(K, StrapdownPose(cam, q, s.p_WB_W), s.p_WT_W).pixel_px;
      EXPECT_LT((t.strapdown.centre_px - truth).norm(), 1.0) << k;
    }
  }
  EXPECT_GT(coasted_with_velocity, 5);
  EXPECT_GE(coasted, coasted_with_velocity);
}

// tracker.stabilise: a far target (1 km, so its direction is fixed) seen while the vehicle
// pitches and yaws back and forth (0.15 rad, 1.2 s period). Through dropouts the stabilised
// track's coasted prediction stays on the target's true image position: the filter sees a
// target that does not move. On raw strapdown pixels the image sweeps at up to ~500 px/s
// and the prediction goes tens of pixels off.
TEST(CameraSensor, StabilisedTrackerCoastsThroughTheVehiclesRotation) {
  const CameraConfig cam;
  const Intrinsics K = IntrinsicsOf(cam);
  auto worst_coast_error = [&](bool stabilise) {
    SensorConfig cfg;
    cfg.oracle.dropout_probability = 0.3;
    cfg.oracle.min_diameter_px = 0.0;  // reported however small
    cfg.tracker.enabled = true;
    cfg.tracker.confirm_hits = 1;
    cfg.tracker.confirm_window = 1;
    cfg.tracker.max_coast_frames = 50;
    cfg.tracker.stabilise = stabilise;
    CameraSensor sensor(cam, cfg, SceneConfig{});
    std::mt19937_64 rng(4);
    double worst = 0.0;
    int coasted = 0;
    for (int k = 0; k < 60; ++k) {
      WorldSample s;
      s.t_s = 0.1 * k;
      const double w = 0.15 * std::sin(2.0 * M_PI * s.t_s / 1.2);
      s.p_WB_W = {0, 0, -10};
      s.q_WB = Eigen::Quaterniond(RotationFromRpy(0.0, -0.1 + w, 0.5 * w));
      s.p_WT_W = {1000.0, 30.0, -10.0};
      sensor.Capture(s, &rng);
      const SensorOutput out = sensor.Latest(s.t_s);
      if (!out.coasted) continue;
      ++coasted;
      const Eigen::Vector2d truth =
          ProjectPoint(K, StrapdownPose(cam, s.q_WB, s.p_WB_W), s.p_WT_W).pixel_px;
      worst = std::max(worst, (out.strapdown.centre_px - truth).norm());
    }
    EXPECT_GT(coasted, 5);
    return worst;
  };
  const double stabilised = worst_coast_error(true), raw = worst_coast_error(false);
  EXPECT_LT(stabilised, 0.05);  // measured: 0.000 px (the vehicle does not move: pure rotation)
  EXPECT_GT(raw, 20.0);  // measured: 243 px
}

// The windows searched without a track: none for "full", the tile grid for "tiles", the grid and
// then the whole frame for "tiles_and_full"; the grid covers the frame (every pixel in a tile).
TEST(CameraSensor, AcquisitionWindowsAreTheTilesAndTheWholeFrameAsConfigured) {
  TrackerConfig tracker;
  DetectorConfig detector;
  detector.input_size = {512, 288};
  tracker.search.acquire = "full";
  EXPECT_TRUE(AcquisitionWindows(tracker, detector, 1280, 720).empty());
  tracker.search.acquire = "tiles";
  const std::vector<cv::Rect> tiles = AcquisitionWindows(tracker, detector, 1280, 720);
  EXPECT_EQ(tiles, TileGrid(1280, 720, 512, 288, tracker.search.tile_overlap));
  cv::Mat covered(720, 1280, CV_8U, cv::Scalar(0));
  for (const cv::Rect& t : tiles) {
    EXPECT_EQ(t.size(), cv::Size(512, 288));
    covered(t).setTo(1);
  }
  EXPECT_EQ(cv::countNonZero(covered), 1280 * 720);
  tracker.search.acquire = "tiles_and_full";
  std::vector<cv::Rect> both = AcquisitionWindows(tracker, detector, 1280, 720);
  ASSERT_EQ(both.size(), tiles.size() + 1);
  EXPECT_EQ(both.back(), cv::Rect(0, 0, 1280, 720));
  both.pop_back();
  EXPECT_EQ(both, tiles);
}

TEST(CameraSensor, BadTrackerConfigNamesTheKey) {
  SensorConfig cfg;
  cfg.tracker.enabled = true;
  cfg.tracker.confirm_hits = 3;
  cfg.tracker.confirm_window = 2;
  try {
    CameraSensor sensor(CameraConfig{}, cfg, SceneConfig{});
    FAIL() << "no error";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.key(), "sensor.tracker.confirm_window");
  }
}

}  // namespace
}  // namespace isim::render
