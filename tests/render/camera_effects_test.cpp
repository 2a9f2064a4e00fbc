// Camera effects against analytic expectations, on the no-GL "null" back-end (flat sky, the
// balloon's exact ellipse): streak length and centre of motion blur, shear of the rolling
// shutter, OpenCV's distortion, the noise statistics, and the all-off default.
#include "isim/render/camera_effects.hpp"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include "isim/base/errors.hpp"
#include "isim/render/sensor.hpp"

namespace isim::render {
namespace {

// Optical axis along body forward (north for q = identity): camera x = east, y = down, z = north.
CameraConfig LevelCamera() {
  CameraConfig cam;
  cam.mount_rpy_deg = Eigen::Vector3d::Zero();
  return cam;
}

// The ground plane above the camera: the null back-end then draws only the flat sky.
SceneConfig SkyOnly() {
  SceneConfig scene;
  scene.ground.ground_down_m = -100.0;
  return scene;
}

std::unique_ptr<Renderer> NullRenderer(const CameraConfig& cam) {
  RenderConfig rc;
  rc.backend = "null";
  return CreateRenderer(rc, cam, SkyOnly());
}

// Balloon coverage of each pixel in [0, 1] from the blue channel (sky ~235, balloon ~9).
cv::Mat Coverage(const cv::Mat& bgra, double sky_blue, double balloon_blue) {
  cv::Mat blue, f;
  cv::extractChannel(bgra, blue, 0);
  blue.convertTo(f, CV_64F, -1.0 / (sky_blue - balloon_blue), sky_blue / (sky_blue - balloon_blue));
  return f;
}

// Coverage-weighted centroid (u, v) of an image region.
Eigen::Vector2d Centroid(const cv::Mat& f) {
  double s = 0, su = 0, sv = 0;
  for (int v = 0; v < f.rows; ++v)
    for (int u = 0; u < f.cols; ++u) {
      const double w = std::max(0.0, f.at<double>(v, u));
      s += w;
      su += w * u;
      sv += w * v;
    }
  return {su / s, sv / s};
}

// The back-end's clean frame of `s` (no camera effects).
cv::Mat CleanFrame(Renderer* r, const CameraConfig& cam, const WorldSample& s) {
  cv::Mat clean;
  r->RenderBgra(SceneStateOf(s), StrapdownPose(cam, s.q_WB, s.p_WB_W), &clean);
  return clean;
}

// The frame of `s` through a camera with effects `fx` (no noise generator).
cv::Mat EffectsFrame(Renderer* r, const CameraConfig& cam, const CameraEffectsConfig& fx, const WorldSample& s) {
  EffectsCamera camera(cam, fx);
  cv::Mat frame;
  camera.Render(r, s, nullptr, &frame);
  return frame;
}

// Blue of the sky and of the balloon in the null back-end's clean frame of `s`.
std::pair<double, double> SkyAndBalloonBlue(Renderer* r, const CameraConfig& cam, const WorldSample& s) {
  const cv::Mat clean = CleanFrame(r, cam, s);
  const SphereImage img = ProjectSphere(IntrinsicsOf(cam), StrapdownPose(cam, s.q_WB, s.p_WB_W),
                                        s.p_WT_W, s.target_radius_m);
  const cv::Vec4b sky = clean.at<cv::Vec4b>(0, 0);
  const cv::Vec4b ball = clean.at<cv::Vec4b>(static_cast<int>(std::lround(img.centre_px.y())),
                                             static_cast<int>(std::lround(img.centre_px.x())));
  return {sky[0], ball[0]};
}

// Camera flying east at `speed` with the balloon straight ahead at `depth`: u̇ = -f v / Z.
WorldSample SidewaysPass(double speed_mps, double depth_m, double radius_m) {
  WorldSample s;
  s.t_s = 1.0;
  s.v_WB_W = Eigen::Vector3d(0.0, speed_mps, 0.0);
  s.p_WT_W = Eigen::Vector3d(depth_m, 0.0, 0.0);
  s.target_radius_m = radius_m;
  return s;
}

bool Identical(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0.0;
}

TEST(MotionBlur, StreakLengthIsImageSpeedTimesExposurePlusBlobWidth) {
  const CameraConfig cam = LevelCamera();
  const Intrinsics K = IntrinsicsOf(cam);
  auto renderer = NullRenderer(cam);
  const WorldSample s = SidewaysPass(5.0, 20.0, 0.5);
  CameraEffectsConfig fx;
  fx.motion_blur.exposure_s = 0.05;
  fx.motion_blur.subframes = 64;
  const cv::Mat frame = EffectsFrame(renderer.get(), cam, fx, s);
  const auto [sky, ball] = SkyAndBalloonBlue(renderer.get(), cam, s);
  const cv::Mat f = Coverage(frame, sky, ball);

  const double u_dot = -K.focal_px * 5.0 / 20.0;  // px/s
  const double streak_px = std::abs(u_dot) * fx.motion_blur.exposure_s;
  // The exact ellipse at mid-exposure (on axis: a circle); its chord along row 360.
  const SphereImage img = ProjectSphere(K, StrapdownPose(cam, s.q_WB, s.p_WB_W), s.p_WT_W, s.target_radius_m);
  const int row = 360;
  const double dv = row - img.centre_px.y();
  const double chord_px = 2.0 * img.semi_axes_px.x() * std::sqrt(1.0 - dv * dv / std::pow(img.semi_axes_px.y(), 2));
  int covered = 0;
  for (int u = 0; u < K.width_px; ++u) covered += f.at<double>(row, u) > 0.5 / 64 ? 1 : 0;
  // Pixel centres inside an interval of length L number L ± 1; the midpoint subframes span
  // (n - 1)/n of the streak.
  EXPECT_NEAR(covered, chord_px + streak_px, 1.0 + streak_px / 64) << chord_px << " " << streak_px;
  // The blob's own width is unchanged in the clean render, and the streak is there.
  EXPECT_GT(covered, chord_px + 0.5 * streak_px);

  // Centre of the streak: the target's position at mid-exposure.
  const Eigen::Vector2d centroid = Centroid(f);
  EXPECT_NEAR(centroid.x(), img.centre_px.x(), 0.1);
  EXPECT_NEAR(centroid.y(), img.centre_px.y(), 0.1);
}

TEST(MotionBlur, ZeroExposureIsTheCleanRenderByteForByte) {
  const CameraConfig cam = LevelCamera();
  auto renderer = NullRenderer(cam);
  WorldSample s = SidewaysPass(5.0, 20.0, 0.5);
  s.w_WB_B = Eigen::Vector3d(0.3, -0.2, 1.0);
  s.v_WT_W = Eigen::Vector3d(1.0, 2.0, 3.0);
  CameraEffectsConfig fx;
  fx.motion_blur.exposure_s = 0.0;
  fx.motion_blur.subframes = 16;
  const cv::Mat frame = EffectsFrame(renderer.get(), cam, fx, s);
  EXPECT_TRUE(Identical(frame, CleanFrame(renderer.get(), cam, s)));
}

// Chord midpoint (u) of the balloon pixels in one row: the ellipse centre's u at that row's time.
double ChordMidpoint(const cv::Mat& f, int row) {
  int first = -1, last = -1;
  for (int u = 0; u < f.cols; ++u) {
    if (f.at<double>(row, u) > 0.5) {
      if (first < 0) first = u;
      last = u;
    }
  }
  EXPECT_GE(first, 0) << "row " << row << " has no balloon";
  return 0.5 * (first + last);
}

TEST(RollingShutter, MovingBalloonIsShearedByImageSpeedTimesRowDelay) {
  const CameraConfig cam = LevelCamera();
  const Intrinsics K = IntrinsicsOf(cam);
  auto renderer = NullRenderer(cam);
  const WorldSample s = SidewaysPass(20.0, 10.0, 2.0);  // u̇ = -1280 px/s, radius ≈ 128 px
  CameraEffectsConfig fx;
  fx.rolling_shutter.readout_s = 0.05;
  fx.rolling_shutter.bands = 48;  // 15 rows a band
  const cv::Mat frame = EffectsFrame(renderer.get(), cam, fx, s);
  const auto [sky, ball] = SkyAndBalloonBlue(renderer.get(), cam, s);
  const cv::Mat f = Coverage(frame, sky, ball);

  const double u_dot = -K.focal_px * 20.0 / 10.0;
  const double H = K.height_px, readout = fx.rolling_shutter.readout_s;
  const double band_quantum_px = std::abs(u_dot) * readout / fx.rolling_shutter.bands;
  for (const auto& [r1, r2] : std::vector<std::pair<int, int>>{{250, 470}, {300, 420}, {240, 359}, {361, 480}}) {
    const double measured = ChordMidpoint(f, r2) - ChordMidpoint(f, r1);
    const double expected = u_dot * (r2 - r1) / H * readout;
    // Each row is at most half a band from its exact time; each midpoint is ±0.5 px.
    EXPECT_NEAR(measured, expected, band_quantum_px + 1.0) << r1 << " " << r2;
  }
  EXPECT_LT(ChordMidpoint(f, 480) - ChordMidpoint(f, 250), -15.0);  // the shear is there
  // At each band's own time the row's midpoint is the exact ellipse centre then.
  const int rows_per_band = K.height_px / fx.rolling_shutter.bands;
  for (int b = 17; b <= 30; ++b) {
    const int r0 = b * rows_per_band, r1 = r0 + rows_per_band;
    const double tau = (0.5 * (r0 + r1) - 0.5 * H) / H * readout;
    const WorldSample w = ExtrapolateWorldSample(s, tau);
    const SphereImage img = ProjectSphere(K, StrapdownPose(cam, w.q_WB, w.p_WB_W), w.p_WT_W, w.target_radius_m);
    EXPECT_NEAR(ChordMidpoint(f, r0 + rows_per_band / 2), img.centre_px.x(), 0.5) << b;
  }
}

TEST(RollingShutter, StillWorldIsNotSheared) {
  const CameraConfig cam = LevelCamera();
  auto renderer = NullRenderer(cam);
  const WorldSample s = SidewaysPass(0.0, 10.0, 2.0);
  CameraEffectsConfig fx;
  fx.rolling_shutter.readout_s = 0.05;
  const cv::Mat frame = EffectsFrame(renderer.get(), cam, fx, s);
  EXPECT_TRUE(Identical(frame, CleanFrame(renderer.get(), cam, s)));
}

DistortionConfig Lens() {
  DistortionConfig d;
  d.k1 = -0.18;
  d.k2 = 0.04;
  d.p1 = 0.0015;
  d.p2 = -0.001;
  d.k3 = 0.0;
  return d;
}

TEST(Distortion, DistortPixelIsOpenCvProjectPoints) {
  const Intrinsics K = IntrinsicsOf(LevelCamera());
  DistortionConfig d = Lens();
  d.k3 = 0.01;
  std::vector<cv::Point3d> rays;
  for (double x : {-0.9, -0.3, 0.0, 0.4, 1.0})
    for (double y : {-0.55, 0.0, 0.2, 0.5}) rays.emplace_back(x, y, 1.0);
  std::vector<cv::Point2d> projected;
  cv::projectPoints(rays, cv::Vec3d::all(0), cv::Vec3d::all(0), CameraMatrix(K),
                    DistortionCoefficients(d), projected);
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const Eigen::Vector2d ideal = NormalisedToPixel(K, Eigen::Vector2d(rays[i].x, rays[i].y));
    const Eigen::Vector2d px = DistortPixel(K, d, ideal);
    EXPECT_NEAR(px.x(), projected[i].x, 1e-9);
    EXPECT_NEAR(px.y(), projected[i].y, 1e-9);
  }
}

TEST(Distortion, DistortUndistortRoundTripIsIdentityOverTheImage) {
  const Intrinsics K = IntrinsicsOf(LevelCamera());
  const DistortionConfig d = Lens();
  double worst = 0.0;
  for (int v = 0; v < K.height_px; v += 9)
    for (int u = 0; u < K.width_px; u += 9) {
      const Eigen::Vector2d p(u + 0.25, v - 0.25);
      worst = std::max(worst, (DistortPixel(K, d, UndistortPixel(K, d, p)) - p).norm());
    }
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(-0.5, -0.5), Eigen::Vector2d(1279.5, 719.5),
                                  Eigen::Vector2d(1279.5, -0.5), Eigen::Vector2d(-0.5, 719.5)})
    worst = std::max(worst, (DistortPixel(K, d, UndistortPixel(K, d, p)) - p).norm());
  EXPECT_LT(worst, 1e-6);
}

// A small balloon off-axis at normalised (0.45, 0.25), 8 m ahead.
WorldSample OffAxisBalloon() {
  WorldSample s;
  s.p_WT_W = Eigen::Vector3d(8.0, 0.45 * 8.0, 0.25 * 8.0);
  s.target_radius_m = 0.08;
  return s;
}

TEST(Distortion, RenderedBalloonCentreIsAtProjectPoints) {
  const CameraConfig cam = LevelCamera();
  const Intrinsics K = IntrinsicsOf(cam);
  auto renderer = NullRenderer(cam);
  const WorldSample s = OffAxisBalloon();
  CameraEffectsConfig fx;
  fx.distortion = Lens();
  const cv::Mat frame = EffectsFrame(renderer.get(), cam, fx, s);
  const auto [sky, ball] = SkyAndBalloonBlue(renderer.get(), cam, s);

  std::vector<cv::Point2d> expected;
  const std::vector<cv::Point3d> centre = {{s.p_WT_W.y(), s.p_WT_W.z(), s.p_WT_W.x()}};  // camera frame
  cv::projectPoints(centre, cv::Vec3d::all(0), cv::Vec3d::all(0), CameraMatrix(K),
                    DistortionCoefficients(fx.distortion), expected);
  const cv::Rect window(static_cast<int>(expected[0].x) - 20, static_cast<int>(expected[0].y) - 20, 41, 41);
  const Eigen::Vector2d c =
      Centroid(Coverage(frame(window), sky, ball)) + Eigen::Vector2d(window.x, window.y);
  EXPECT_NEAR(c.x(), expected[0].x, 0.5);
  EXPECT_NEAR(c.y(), expected[0].y, 0.5);
  // The lens moved it by far more than the tolerance.
  const Eigen::Vector2d pinhole = NormalisedToPixel(K, Eigen::Vector2d(0.45, 0.25));
  EXPECT_GT((pinhole - Eigen::Vector2d(expected[0].x, expected[0].y)).norm(), 10.0);
}

TEST(Distortion, SensorUndistortsDetectionsToThePinholeModel) {
  const CameraConfig cam = LevelCamera();
  const Intrinsics K = IntrinsicsOf(cam);
  SensorConfig cfg;
  cfg.source = "render";
  cfg.render.backend = "null";
  cfg.effects.distortion = Lens();
  CameraSensor calibrated(cam, cfg, SkyOnly());
  cfg.effects.distortion.undistort_detections = false;
  CameraSensor raw(cam, cfg, SkyOnly());
  const WorldSample s = OffAxisBalloon();
  std::mt19937_64 rng(3);
  calibrated.Capture(s, &rng);
  raw.Capture(s, &rng);
  const SensorOutput a = calibrated.Latest(0.0), b = raw.Latest(0.0);
  ASSERT_TRUE(a.detected && b.detected);
  const SphereImage img = ProjectSphere(K, StrapdownPose(cam, s.q_WB, s.p_WB_W), s.p_WT_W, s.target_radius_m);
  const Eigen::Vector2d pinhole = PixelToNormalised(K, img.centre_px);
  EXPECT_LT(K.focal_px * (a.p_bar_s - pinhole).norm(), 0.3);
  EXPECT_GT(K.focal_px * (b.p_bar_s - pinhole).norm(), 10.0);
  // The box is undistorted with the centre: it still holds it.
  EXPECT_LT(a.strapdown.bbox_px(0), a.strapdown.centre_px.x());
  EXPECT_GT(a.strapdown.bbox_px(2), a.strapdown.centre_px.x());
}

TEST(Distortion, FoldingLensIsRejectedNamingTheKey) {
  CameraEffectsConfig fx;
  fx.distortion.k1 = -1.5;
  try {
    ValidateCameraEffectsConfig(fx, LevelCamera());
    FAIL() << "accepted a lens that folds over";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.key(), "effects.distortion");
  }
}

// Flat frame with a different grey per channel.
cv::Mat Flat(const cv::Scalar& bgra) { return cv::Mat(720, 1280, CV_8UC4, bgra); }

double ExpectedVariance(const NoiseConfig& c, double dn) {
  const double dn_per_e = 255.0 / c.full_well_e;
  return dn_per_e * dn_per_e * (c.gain * dn / 255.0 * c.full_well_e + c.read_noise_e * c.read_noise_e) + 1.0 / 12.0;
}

TEST(SensorNoise, VarianceAndMeanMatchShotPlusReadPlusQuantisation) {
  const std::vector<NoiseConfig> configs = [] {
    NoiseConfig shot_dominated;
    shot_dominated.enabled = true;
    NoiseConfig with_read = shot_dominated;
    with_read.read_noise_e = 40.0;
    NoiseConfig gained = shot_dominated;
    gained.gain = 2.5;
    gained.full_well_e = 2000.0;
    return std::vector<NoiseConfig>{shot_dominated, with_read, gained};
  }();
  for (const NoiseConfig& c : configs) {
    const cv::Scalar grey = c.gain == 1.0 ? cv::Scalar(128, 60, 200, 255) : cv::Scalar(40, 60, 90, 255);
    cv::Mat image = Flat(grey);
    std::mt19937_64 rng(11);
    AddSensorNoise(&image, c, &rng);
    std::vector<cv::Mat> ch;
    cv::split(image, ch);
    for (int k = 0; k < 3; ++k) {
      cv::Scalar mean, sd;
      cv::meanStdDev(ch[k], mean, sd);
      const double dn = grey[k];
      EXPECT_NEAR(mean[0], c.gain * dn, 0.02) << "channel " << k << " gain " << c.gain;
      EXPECT_NEAR(sd[0] * sd[0] / ExpectedVariance(c, dn), 1.0, 0.03)
          << "channel " << k << " read " << c.read_noise_e << " gain " << c.gain;
    }
    EXPECT_EQ(cv::countNonZero(ch[3] != 255), 0);  // alpha untouched
  }
}

TEST(SensorNoise, ChannelsAreIndependent) {
  NoiseConfig c;
  c.enabled = true;
  cv::Mat image = Flat(cv::Scalar(128, 128, 128, 255));
  std::mt19937_64 rng(5);
  AddSensorNoise(&image, c, &rng);
  std::vector<cv::Mat> ch;
  cv::split(image, ch);
  cv::Mat b, g;
  ch[0].convertTo(b, CV_64F);
  ch[1].convertTo(g, CV_64F);
  b -= cv::mean(b)[0];
  g -= cv::mean(g)[0];
  const double corr = b.dot(g) / std::sqrt(b.dot(b) * g.dot(g));
  EXPECT_LT(std::abs(corr), 0.01);  // 921600 samples: sd of the estimate ~0.001
}

TEST(SensorNoise, SameSeedSameImageOtherSeedOtherImage) {
  NoiseConfig c;
  c.enabled = true;
  cv::Mat a = Flat(cv::Scalar(100, 150, 200, 255)), b = a.clone(), d = a.clone();
  std::mt19937_64 r1(7), r2(7), r3(8);
  AddSensorNoise(&a, c, &r1);
  AddSensorNoise(&b, c, &r2);
  AddSensorNoise(&d, c, &r3);
  EXPECT_TRUE(Identical(a, b));
  EXPECT_GT(cv::norm(a, d, cv::NORM_L1), 1e5);
}

TEST(WorldSampleExtrapolation, BodyRateTurnsTheBodyAndVelocitiesMoveThePoints) {
  WorldSample s;
  s.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()));  // pitched up
  s.w_WB_B = Eigen::Vector3d(0.5, 0.0, 0.0);  // rolling about the body x axis
  s.v_WB_W = Eigen::Vector3d(1.0, 2.0, 3.0);
  s.p_WT_W = Eigen::Vector3d(10.0, 0.0, 0.0);
  s.v_WT_W = Eigen::Vector3d(0.0, -4.0, 0.0);
  const WorldSample w = ExtrapolateWorldSample(s, 0.2);
  EXPECT_NEAR(w.t_s, 0.2, 1e-15);
  EXPECT_TRUE(w.p_WB_W.isApprox(Eigen::Vector3d(0.2, 0.4, 0.6), 1e-12));
  EXPECT_TRUE(w.p_WT_W.isApprox(Eigen::Vector3d(10.0, -0.8, 0.0), 1e-12));
  // Body-frame rate: R_WB(τ) = R_WB Rx(ω τ); the body x axis (about which it rolls) keeps its
  // world direction.
  const Eigen::Matrix3d expected = s.q_WB.toRotationMatrix() * Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_TRUE(w.q_WB.toRotationMatrix().isApprox(expected, 1e-12));
  EXPECT_TRUE((w.q_WB * Eigen::Vector3d::UnitX()).isApprox(s.q_WB * Eigen::Vector3d::UnitX(), 1e-12));
}

TEST(CameraEffectsConfig, OutOfRangeFieldsAreFieldErrorsNamingTheKey) {
  const CameraConfig cam = LevelCamera();  // 10 Hz: frame period 0.1 s
  auto key_of = [&](const CameraEffectsConfig& fx) -> std::string {
    try {
      ValidateCameraEffectsConfig(fx, cam);
    } catch (const FieldError& e) {
      return e.key();
    }
    return "accepted";
  };
  CameraEffectsConfig fx;
  EXPECT_EQ(key_of(fx), "accepted");
  fx.motion_blur.subframes = 1;
  EXPECT_EQ(key_of(fx), "effects.motion_blur.subframes");
  fx = {};
  fx.motion_blur.exposure_s = 0.2;  // longer than a frame
  EXPECT_EQ(key_of(fx), "effects.motion_blur.exposure_s");
  fx = {};
  fx.rolling_shutter.bands = 721;
  EXPECT_EQ(key_of(fx), "effects.rolling_shutter.bands");
  fx = {};
  fx.rolling_shutter.readout_s = -0.01;
  EXPECT_EQ(key_of(fx), "effects.rolling_shutter.readout_s");
  fx = {};
  fx.noise.full_well_e = 0.0;
  EXPECT_EQ(key_of(fx), "effects.noise.full_well_e");
  fx = {};
  fx.distortion.p2 = 2.0;
  EXPECT_EQ(key_of(fx), "effects.distortion.p2");
}

}  // namespace
}  // namespace isim::render
