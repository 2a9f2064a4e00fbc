// Strapdown → gimbal conversion: paper Eqs. convert1-2 and the exact re-projection.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "isim/render/camera.hpp"
#include "isim/render/gimbal.hpp"

namespace isim::render {
namespace {

constexpr double kDeg = M_PI / 180.0;

Eigen::Quaterniond Attitude(double roll_deg, double pitch_deg, double yaw_deg) {
  return Eigen::Quaterniond(RotationFromRpy(roll_deg * kDeg, pitch_deg * kDeg, yaw_deg * kDeg));
}

TEST(CameraAngles, LevelBodyGivesMountPitchAndBodyYaw) {
  const CameraConfig c;
  for (double yaw : {-170.0, -30.0, 0.0, 75.0}) {
    const CameraPose S = StrapdownPose(c, Attitude(0, 0, yaw), Eigen::Vector3d::Zero());
    const CameraAngles a = CameraAnglesOf(S.R_WC);
    EXPECT_NEAR(a.roll_rad, 0.0, 1e-12);
    EXPECT_NEAR(a.pitch_rad, 15.0 * kDeg, 1e-12);
    EXPECT_NEAR(a.yaw_rad, yaw * kDeg, 1e-12);
  }
}

TEST(CameraAngles, BodyPitchAddsToMountPitchAndRollPassesThroughWithoutMountPitch) {
  const CameraConfig c;
  const CameraAngles a = CameraAnglesOf(StrapdownPose(c, Attitude(0, -20, 40), {}).R_WC);
  EXPECT_NEAR(a.pitch_rad, -5.0 * kDeg, 1e-12);
  EXPECT_NEAR(a.roll_rad, 0.0, 1e-12);
  CameraConfig flat;
  flat.mount_rpy_deg.setZero();
  const CameraAngles b = CameraAnglesOf(StrapdownPose(flat, Attitude(25, -10, 40), {}).R_WC);
  EXPECT_NEAR(b.roll_rad, 25.0 * kDeg, 1e-12);
  EXPECT_NEAR(b.pitch_rad, -10.0 * kDeg, 1e-12);
  EXPECT_NEAR(b.yaw_rad, 40.0 * kDeg, 1e-12);
}

TEST(Conversion, ZeroBodyRollPitchDifferOnlyByMountPitch) {
  // With a level body, gimbal and strapdown cameras differ by the rotation α about camera x:
  // d_G = (x, c y - s, c + s y) for d_S = (x, y, 1).
  const CameraConfig c;
  const double a = 15.0 * kDeg, ca = std::cos(a), sa = std::sin(a);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0), yaw(-180.0, 180.0);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector2d ps(u(rng), 0.5625 * u(rng));
    const Eigen::Quaterniond q = Attitude(0, 0, yaw(rng));
    const double den = ca + sa * ps.y();
    const Eigen::Vector2d expected(ps.x() / den, (ca * ps.y() - sa) / den);
    const GimbalConversion exact = ConvertToGimbal(c, q, ps, ConversionMode::kExact);
    ASSERT_TRUE(exact.ok);
    EXPECT_NEAR((exact.p_bar_g - expected).norm(), 0.0, 1e-12);
    // Paper: the y part is the same rotation, x is passed through unscaled.
    const GimbalConversion paper = ConvertToGimbal(c, q, ps, ConversionMode::kPaper);
    ASSERT_TRUE(paper.ok);
    EXPECT_NEAR(paper.p_bar_g.y(), expected.y(), 1e-12);
    EXPECT_NEAR(paper.p_bar_g.x(), ps.x(), 1e-12);
    EXPECT_NEAR(paper.strapdown_angles.roll_rad, 0.0, 1e-12);
    EXPECT_NEAR(paper.strapdown_angles.pitch_rad, a, 1e-12);
  }
}

TEST(Conversion, ExactConversionEqualsDirectGimbalProjection) {
  // Independent check: project a world point straight into the virtual gimbal camera.
  const CameraConfig c;
  const Intrinsics K = IntrinsicsOf(c);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ang(-35.0, 35.0), yaw(-180.0, 180.0), u(-1.0, 1.0);
  int checked = 0;
  for (int i = 0; i < 500; ++i) {
    const Eigen::Quaterniond q = Attitude(ang(rng), ang(rng), yaw(rng));
    const Eigen::Vector3d p_WB(u(rng) * 50, u(rng) * 50, -10 + u(rng) * 5);
    const CameraPose S = StrapdownPose(c, q, p_WB);
    const Eigen::Vector3d target = p_WB + S.R_WC * (Eigen::Vector3d(u(rng), 0.5 * u(rng), 1.0) *
                                                    (5.0 + 20.0 * (1 + u(rng))));
    const PointProjection ps = ProjectPoint(K, S, target);
    const PointProjection pg = ProjectPoint(K, GimbalPose(q, p_WB), target);
    if (!ps.in_front || !pg.in_front) continue;
    const GimbalConversion exact = ConvertToGimbal(c, q, ps.p_bar, ConversionMode::kExact);
    ASSERT_TRUE(exact.ok);
    EXPECT_NEAR((exact.p_bar_g - pg.p_bar).norm(), 0.0, 1e-9);
    ++checked;
  }
  EXPECT_GT(checked, 300);
}

TEST(Conversion, TargetAheadOfLevelGimbalMapsToCentre) {
  // Target on the gimbal's optical axis (horizontal, along the vehicle heading): gimbal
  // coordinates are (0, 0) whatever the body roll and pitch. Exact mode < 1e-9. The paper's
  // equations are exact for zero body roll; with roll the pitched camera's heading moves off the
  // vehicle yaw (by atan(tan α sin φ) for a level body), which Eqs. convert1-2 do not model.
  const CameraConfig c;
  const Intrinsics K = IntrinsicsOf(c);
  double worst_exact = 0.0, worst_paper_no_roll = 0.0;
  double worst_paper_by_roll[4] = {0, 0, 0, 0};  // |roll| <= 5, 10, 20, 30 deg
  const double roll_band[4] = {5, 10, 20, 30};
  int visible = 0;
  for (double roll = -30; roll <= 30; roll += 2.5) {
    for (double pitch = -30; pitch <= 30; pitch += 2.5) {
      for (double yaw : {-120.0, 0.0, 33.0}) {
        const Eigen::Quaterniond q = Attitude(roll, pitch, yaw);
        const Eigen::Vector3d p_WB(3, -4, -10);
        const Eigen::Vector3d target =
            p_WB + 30.0 * Eigen::Vector3d(std::cos(yaw * kDeg), std::sin(yaw * kDeg), 0);
        const PointProjection ps = ProjectPoint(K, StrapdownPose(c, q, p_WB), target);
        if (!ps.visible()) continue;  // nose up: the horizon leaves the pitched-up camera's view
        ++visible;
        const GimbalConversion exact = ConvertToGimbal(c, q, ps.p_bar, ConversionMode::kExact);
        const GimbalConversion paper = ConvertToGimbal(c, q, ps.p_bar, ConversionMode::kPaper);
        ASSERT_TRUE(exact.ok && paper.ok);
        worst_exact = std::max(worst_exact, exact.p_bar_g.norm());
        const double e = paper.p_bar_g.norm();
        if (roll == 0.0) worst_paper_no_roll = std::max(worst_paper_no_roll, e);
        for (int b = 0; b < 4; ++b)
          if (std::abs(roll) <= roll_band[b]) worst_paper_by_roll[b] = std::max(worst_paper_by_roll[b], e);
      }
    }
  }
  EXPECT_GT(visible, 1000);
  EXPECT_LT(worst_exact, 1e-9);
  EXPECT_LT(worst_paper_no_roll, 1e-12);
  std::printf("paper conversion, target on the gimbal axis, body pitch in [-30, 30] deg:\n");
  for (int b = 0; b < 4; ++b) {
    std::printf("  |roll| <= %2.0f deg: max |p_bar_g| = %.4f (%.1f px)\n", roll_band[b],
                worst_paper_by_roll[b], 640.0 * worst_paper_by_roll[b]);
    ::testing::Test::RecordProperty(
        "paper_error_px_roll_le_" + std::to_string(static_cast<int>(roll_band[b])),
        std::to_string(640.0 * worst_paper_by_roll[b]));
  }
  // The residual is the heading offset: at most tan(atan(tan α sin φ)) ≈ tan α sin φ for level
  // flight, and it grows with pitch; bound it loosely so a sign error would still fail.
  EXPECT_LT(worst_paper_by_roll[0], 0.05);
  EXPECT_LT(worst_paper_by_roll[3], 0.25);
}

TEST(Conversion, PaperAccuracyOverTheImage) {
  // Reports the paper conversion's error against the exact one (printed and recorded; sanity
  // bounds only) for strapdown points whose exact gimbal position is (a) near the gimbal centre,
  // |p̄_g| <= 0.25, where the policy keeps the target, and (b) anywhere in the gimbal image.
  const CameraConfig c;
  for (double band : {0.0, 5.0, 10.0, 20.0, 30.0}) {
    double worst_near = 0.0, worst_all = 0.0, sum_all = 0.0;
    int n_all = 0;
    const double step = std::max(band / 4, 1.0);
    for (double roll = -band; roll <= band + 1e-9; roll += step) {
      for (double pitch = -band; pitch <= band + 1e-9; pitch += step) {
        const Eigen::Quaterniond q = Attitude(roll, pitch, 20);
        for (double x = -1.0; x <= 1.0 + 1e-9; x += 1.0 / 32) {
          for (double y = -0.5625; y <= 0.5625 + 1e-9; y += 0.5625 / 16) {
            const GimbalConversion e = ConvertToGimbal(c, q, {x, y}, ConversionMode::kExact);
            const GimbalConversion p = ConvertToGimbal(c, q, {x, y}, ConversionMode::kPaper);
            if (!e.ok || !p.ok) continue;
            if (std::abs(e.p_bar_g.x()) > 1.0 || std::abs(e.p_bar_g.y()) > 0.5625) continue;
            const double err = 640.0 * (e.p_bar_g - p.p_bar_g).norm();
            worst_all = std::max(worst_all, err);
            sum_all += err;
            ++n_all;
            if (e.p_bar_g.norm() <= 0.25) worst_near = std::max(worst_near, err);
          }
        }
      }
    }
    ASSERT_GT(n_all, 100);
    std::printf("paper vs exact, |roll|,|pitch| <= %2.0f deg: near centre max %.1f px; "
                "whole gimbal image mean %.1f px, max %.1f px\n",
                band, worst_near, sum_all / n_all, worst_all);
    const std::string b = std::to_string(static_cast<int>(band));
    ::testing::Test::RecordProperty("paper_near_centre_max_px_" + b, std::to_string(worst_near));
    ::testing::Test::RecordProperty("paper_image_max_px_" + b, std::to_string(worst_all));
    EXPECT_GT(worst_all, 0.0);  // the paper's equations are an approximation...
    if (band == 0.0) {
      EXPECT_LT(worst_near, 16.0);  // ...fair near the centre (a sign slip gives > 100 px)
    }
  }
}

TEST(Conversion, PaperEquationsByHand) {
  // convert1: rotate by φ; convert2: y_g = tan(atan(y_1) - θ).
  const Eigen::Vector2d p = StrapdownToGimbalPaper({0.2, -0.1}, 30.0 * kDeg, 10.0 * kDeg);
  const double c = std::cos(30.0 * kDeg), s = std::sin(30.0 * kDeg);
  const double x1 = 0.2 * c + 0.1 * s, y1 = 0.2 * s - 0.1 * c;
  EXPECT_NEAR(p.x(), x1, 1e-15);
  EXPECT_NEAR(p.y(), std::tan(std::atan(y1) - 10.0 * kDeg), 1e-15);
}

TEST(Conversion, RayBehindGimbalIsRejected) {
  // Body pitched 89° nose down: the optical axis is 74° below the horizon, and a point low in
  // the strapdown image (26.6° further down) lies behind the level gimbal camera.
  const CameraConfig c;
  EXPECT_FALSE(ConvertToGimbal(c, Attitude(0, -89, 0), {0.0, 0.5}, ConversionMode::kExact).ok);
  EXPECT_FALSE(ConvertToGimbal(c, Attitude(0, -89, 0), {0.0, 0.5}, ConversionMode::kPaper).ok);
  EXPECT_TRUE(ConvertToGimbal(c, Attitude(0, -89, 0), {0.0, -0.5}, ConversionMode::kExact).ok);
}

}  // namespace
}  // namespace isim::render
