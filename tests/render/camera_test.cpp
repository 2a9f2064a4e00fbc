// Projection of points and spheres, against hand-computed values.
#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "isim/render/camera.hpp"
#include "isim/base/errors.hpp"

namespace isim::render {
namespace {

constexpr double kDeg = M_PI / 180.0;

Eigen::Quaterniond Yaw(double yaw_rad) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()));
}

TEST(CameraModel, DefaultsArePaperCamera) {
  const CameraConfig c;
  const Intrinsics K = IntrinsicsOf(c);
  EXPECT_EQ(K.width_px, 1280);
  EXPECT_EQ(K.height_px, 720);
  EXPECT_DOUBLE_EQ(K.focal_px, 640.0);
  EXPECT_DOUBLE_EQ(K.cx_px, 639.5);
  EXPECT_DOUBLE_EQ(K.cy_px, 359.5);
  EXPECT_DOUBLE_EQ(c.rate_hz, 10.0);
  EXPECT_DOUBLE_EQ(c.mount_rpy_deg.y(), 15.0);
}

TEST(CameraModel, PointOnOpticalAxisOfUnpitchedCameraHitsPrincipalPoint) {
  CameraConfig c;
  c.mount_rpy_deg.setZero();
  const Intrinsics K = IntrinsicsOf(c);
  const CameraPose pose = StrapdownPose(c, Eigen::Quaterniond::Identity(), {0, 0, -10});
  const PointProjection p = ProjectPoint(K, pose, {10, 0, -10});
  ASSERT_TRUE(p.visible());
  EXPECT_NEAR(p.depth_m, 10.0, 1e-12);
  EXPECT_NEAR(p.pixel_px.x(), 639.5, 1e-9);
  EXPECT_NEAR(p.pixel_px.y(), 359.5, 1e-9);
  // 1 m right and 0.5 m down at 10 m: p̄ = (0.1, 0.05), pixels = centre + 640 p̄.
  const PointProjection q = ProjectPoint(K, pose, {10, 1, -9.5});
  EXPECT_NEAR(q.p_bar.x(), 0.1, 1e-12);
  EXPECT_NEAR(q.p_bar.y(), 0.05, 1e-12);
  EXPECT_NEAR(q.pixel_px.x(), 639.5 + 64.0, 1e-9);
  EXPECT_NEAR(q.pixel_px.y(), 359.5 + 32.0, 1e-9);
}

TEST(CameraModel, PitchedMountFacingEastHandComputed) {
  // Body level, facing east. The optical axis points east and 15° up; camera x points south;
  // camera y = (0, sin α, cos α) in NED (down and a little east).
  const CameraConfig c;  // mount pitch 15°
  const Intrinsics K = IntrinsicsOf(c);
  const double a = 15.0 * kDeg;
  const CameraPose pose = StrapdownPose(c, Yaw(90.0 * kDeg), Eigen::Vector3d::Zero());
  const Eigen::Vector3d p_W(-2.0, 20.0, -5.0);  // 2 m south, 20 m east, 5 m up
  const double x = 2.0;
  const double y = 20.0 * std::sin(a) - 5.0 * std::cos(a);
  const double z = 20.0 * std::cos(a) + 5.0 * std::sin(a);
  const PointProjection p = ProjectPoint(K, pose, p_W);
  ASSERT_TRUE(p.visible());
  EXPECT_NEAR(p.depth_m, z, 1e-12);
  EXPECT_NEAR(p.pixel_px.x(), 639.5 + 640.0 * x / z, 1e-9);
  EXPECT_NEAR(p.pixel_px.y(), 359.5 + 640.0 * y / z, 1e-9);
}

TEST(CameraModel, HorizonOfLevelPitchedCameraIsAboveCentreByTanAlpha) {
  // A far point on the horizon straight ahead sits tan(15°) f above the image centre.
  const CameraConfig c;
  const Intrinsics K = IntrinsicsOf(c);
  const CameraPose pose = StrapdownPose(c, Eigen::Quaterniond::Identity(), {0, 0, -10});
  const PointProjection p = ProjectPoint(K, pose, {1e5, 0, -10});
  ASSERT_TRUE(p.visible());
  EXPECT_NEAR(p.pixel_px.y(), 359.5 + 640.0 * std::tan(15.0 * kDeg), 1e-6);
  EXPECT_NEAR(p.pixel_px.x(), 639.5, 1e-9);
}

TEST(CameraModel, MountOffsetMovesCameraCentreInBodyFrame) {
  CameraConfig c;
  c.mount_rpy_deg.setZero();
  c.mount_offset_B_m = {0.1, 0.0, 0.05};  // 10 cm forward, 5 cm down
  const CameraPose pose = StrapdownPose(c, Yaw(90.0 * kDeg), {1, 2, -3});
  EXPECT_NEAR((pose.p_WC_W - Eigen::Vector3d(1.0, 2.1, -2.95)).norm(), 0.0, 1e-12);
}

// RotatedPixel against two projections: a world point seen by a camera and by the same camera
// turned about its centre (yaw, pitch and roll of up to 0.5 rad) is where RotatedPixel puts
// the first pixel; a direction turned behind the second camera is refused.
TEST(CameraModel, RotatedPixelIsWhereTheTurnedCameraSeesTheSamePoint) {
  const Intrinsics K = IntrinsicsOf(CameraConfig{});
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> a(-0.5, 0.5), off(-15.0, 15.0);
  CameraPose one, two;
  one.R_WC = RotationFromRpy(0.1, -0.3, 0.7);
  one.p_WC_W = two.p_WC_W = {3.0, -2.0, -10.0};
  for (int k = 0; k < 50; ++k) {
    two.R_WC = one.R_WC * RotationFromRpy(a(rng), a(rng), a(rng));
    const Eigen::Vector3d p_W = one.p_WC_W + one.R_WC * Eigen::Vector3d(off(rng), off(rng), 60.0);
    const PointProjection p1 = ProjectPoint(K, one, p_W), p2 = ProjectPoint(K, two, p_W);
    ASSERT_TRUE(p1.in_front && p2.in_front);
    Eigen::Vector2d got;
    ASSERT_TRUE(RotatedPixel(K, two.R_WC.transpose() * one.R_WC, p1.pixel_px, &got));
    EXPECT_LT((got - p2.pixel_px).norm(), 1e-8) << k;
  }
  Eigen::Vector2d untouched(-1.0, -1.0);
  const Eigen::Matrix3d half_turn = RotationFromRpy(0.0, M_PI, 0.0);  // optical axis reversed
  EXPECT_FALSE(RotatedPixel(K, half_turn, {K.cx_px, K.cy_px}, &untouched));
  EXPECT_EQ(untouched, Eigen::Vector2d(-1.0, -1.0));
}

TEST(CameraModel, MountRollRotatesImage) {
  // Mount rolled 90° about body x: camera x = body down, camera y = body left, so a point to
  // the body's right appears above the image centre.
  CameraConfig c;
  c.mount_rpy_deg = {90.0, 0.0, 0.0};
  const Intrinsics K = IntrinsicsOf(c);
  const CameraPose pose = StrapdownPose(c, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero());
  const PointProjection p = ProjectPoint(K, pose, {10, 1, 0});
  EXPECT_NEAR(p.p_bar.x(), 0.0, 1e-12);
  EXPECT_NEAR(p.p_bar.y(), -0.1, 1e-12);
}

TEST(CameraModel, PointsBehindCameraAreInvisible) {
  const CameraConfig c;
  const Intrinsics K = IntrinsicsOf(c);
  const CameraPose pose = StrapdownPose(c, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero());
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(-10, 0, 0), Eigen::Vector3d(-1, 0.01, 0.01),
                                   Eigen::Vector3d(0, 5, 1.0)}) {
    const PointProjection q = ProjectPoint(K, pose, p);
    EXPECT_FALSE(q.in_front) << p.transpose();
    EXPECT_FALSE(q.visible()) << p.transpose();
  }
}

TEST(CameraModel, PointsOutsideImageAreInvisible) {
  CameraConfig c;
  c.mount_rpy_deg.setZero();
  const Intrinsics K = IntrinsicsOf(c);
  const CameraPose pose = StrapdownPose(c, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero());
  // p̄_x = 1.1 → u = 639.5 + 704 > 1279.5.
  const PointProjection right = ProjectPoint(K, pose, {10, 11, 0});
  EXPECT_TRUE(right.in_front);
  EXPECT_FALSE(right.in_image);
  EXPECT_FALSE(right.visible());
  // p̄_y = -0.6 → v = 359.5 - 384 < -0.5.
  EXPECT_FALSE(ProjectPoint(K, pose, {10, 0, -6}).visible());
  // Edges: u = -0.5 is inside, u = width - 0.5 is outside.
  EXPECT_TRUE(InsideImage(K, {-0.5, 0.0}));
  EXPECT_FALSE(InsideImage(K, {1279.5, 0.0}));
  EXPECT_TRUE(InsideImage(K, {1279.49, 719.49}));
  EXPECT_FALSE(InsideImage(K, {0.0, 719.5}));
}

TEST(CameraModel, PrincipalPointFromConfig) {
  CameraConfig c;
  c.mount_rpy_deg.setZero();
  c.principal_point_centred = false;
  c.cx_px = 600.0;
  c.cy_px = 400.0;
  const Intrinsics K = IntrinsicsOf(c);
  const CameraPose pose = StrapdownPose(c, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero());
  const PointProjection p = ProjectPoint(K, pose, {10, 0, 0});
  EXPECT_NEAR(p.pixel_px.x(), 600.0, 1e-12);
  EXPECT_NEAR(p.pixel_px.y(), 400.0, 1e-12);
  EXPECT_NEAR((PixelToNormalised(K, NormalisedToPixel(K, {0.3, -0.2})) -
               Eigen::Vector2d(0.3, -0.2)).norm(), 0.0, 1e-15);
}

TEST(CameraModel, BadConfigThrowsInputError) {
  CameraConfig c;
  c.far_m = c.near_m;
  EXPECT_THROW(IntrinsicsOf(c), InputError);
  c = CameraConfig();
  c.focal_px = 0.0;
  EXPECT_THROW(IntrinsicsOf(c), InputError);
}

TEST(SphereImage, OnAxisSphereIsCircleOfTangentHalfAngle) {
  CameraConfig c;
  c.mount_rpy_deg.setZero();
  const Intrinsics K = IntrinsicsOf(c);
  const CameraPose pose = StrapdownPose(c, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero());
  const double d = 5.0, r = 0.15;
  const SphereImage s = ProjectSphere(K, pose, {d, 0, 0}, r);
  ASSERT_TRUE(s.valid);
  const double radius_px = 640.0 * r / std::sqrt(d * d - r * r);  // f tan(asin(r/d))
  EXPECT_NEAR(s.semi_axes_px.x(), radius_px, 1e-9);
  EXPECT_NEAR(s.semi_axes_px.y(), radius_px, 1e-9);
  EXPECT_NEAR(s.centre_px.x(), 639.5, 1e-9);
  EXPECT_NEAR(s.centre_px.y(), 359.5, 1e-9);
  EXPECT_NEAR(s.area_px2, M_PI * radius_px * radius_px, 1e-6);
  EXPECT_NEAR(s.bbox_px(0), 639.5 - radius_px, 1e-9);
  EXPECT_NEAR(s.bbox_px(3), 359.5 + radius_px, 1e-9);
}

TEST(SphereImage, OffAxisEllipseCentreLiesOutsideCentreProjection) {
  // Sphere in the horizontal plane at angle β right of the axis: its image spans
  // u = f tan(β ± ρ), sin ρ = r / d; the ellipse centre is the mid-point, beyond f tan β.
  CameraConfig c;
  c.mount_rpy_deg.setZero();
  const Intrinsics K = IntrinsicsOf(c);
  const CameraPose pose = StrapdownPose(c, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero());
  const double d = 2.0, r = 0.15, beta = 40.0 * kDeg, rho = std::asin(r / d);
  const SphereImage s = ProjectSphere(K, pose, {d * std::cos(beta), d * std::sin(beta), 0}, r);
  ASSERT_TRUE(s.valid);
  const double u_lo = 640.0 * std::tan(beta - rho), u_hi = 640.0 * std::tan(beta + rho);
  EXPECT_NEAR(s.centre_px.x(), 639.5 + 0.5 * (u_lo + u_hi), 1e-9);
  EXPECT_NEAR(s.semi_axes_px.x(), 0.5 * (u_hi - u_lo), 1e-9);
  EXPECT_NEAR(s.angle_rad, 0.0, 1e-9);
  EXPECT_NEAR(s.centre_projection_px.x(), 639.5 + 640.0 * std::tan(beta), 1e-9);
  EXPECT_GT(s.centre_px.x(), s.centre_projection_px.x() + 1.0);
  EXPECT_NEAR(s.centre_px.y(), 359.5, 1e-9);
}

TEST(SphereImage, SphereCrossingCameraPlaneIsNotAnEllipse) {
  const CameraConfig c;
  const Intrinsics K = IntrinsicsOf(c);
  const CameraPose pose = StrapdownPose(c, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero());
  EXPECT_FALSE(ProjectSphere(K, pose, pose.R_WC * Eigen::Vector3d(0.5, 0, 0.1), 0.15).valid);
  EXPECT_FALSE(ProjectSphere(K, pose, pose.R_WC * Eigen::Vector3d(0, 0, -3), 0.15).valid);
}

// SphereScreenBounds must hold every pixel anything inside the sphere can land on (the GL
// renderer clears depth and draws objects only there), and be close to tight.
TEST(SphereScreenBounds, HoldsEveryVisiblePointOfTheSphereAndIsTight) {
  const CameraConfig c;
  const Intrinsics K = IntrinsicsOf(c);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  int partial = 0, tight_checked = 0;
  for (int k = 0; k < 400; ++k) {
    const CameraPose pose = StrapdownPose(
        c, Eigen::Quaterniond(RotationFromRpy(0.5 * u(rng), 0.5 * u(rng), M_PI * u(rng))),
        Eigen::Vector3d(10 * u(rng), 10 * u(rng), -10 + 5 * u(rng)));
    const double radius = 0.05 + 3.0 * (0.5 + 0.5 * u(rng));
    const double dist = 0.3 + 60.0 * std::pow(0.5 + 0.5 * u(rng), 2);
    const Eigen::Vector3d dir_C(0.9 * u(rng), 0.6 * u(rng), 1.0);
    const Eigen::Vector3d centre = pose.p_WC_W + pose.R_WC * (dist * dir_C.normalized());
    const double near = 0.05;
    const PixelRect r = SphereScreenBounds(K, pose, centre, radius, near);
    int u_min = K.width_px, v_min = K.height_px, u_max = -1, v_max = -1;
    // The ball's image is its surface's: uniform points on the sphere, dense at the limb.
    for (int i = 0; i < 20000; ++i) {
      Eigen::Vector3d d(g(rng), g(rng), g(rng));
      const Eigen::Vector3d p = centre + radius * d.normalized();
      const Eigen::Vector3d pc = pose.R_WC.transpose() * (p - pose.p_WC_W);
      if (pc.z() < near) continue;
      const Eigen::Vector2d px = NormalisedToPixel(K, pc.head<2>() / pc.z());
      const int pu = static_cast<int>(std::lround(px.x())), pv = static_cast<int>(std::lround(px.y()));
      if (pu < 0 || pv < 0 || pu >= K.width_px || pv >= K.height_px) continue;
      ASSERT_FALSE(r.empty()) << "case " << k;
      ASSERT_TRUE(pu >= r.u0 && pu < r.u1 && pv >= r.v0 && pv < r.v1)
          << "case " << k << ": pixel (" << pu << ", " << pv << ") outside [" << r.u0 << ", "
          << r.u1 << ") x [" << r.v0 << ", " << r.v1 << ")";
      u_min = std::min(u_min, pu), u_max = std::max(u_max, pu);
      v_min = std::min(v_min, pv), v_max = std::max(v_max, pv);
    }
    const double zc = (pose.R_WC.transpose() * (centre - pose.p_WC_W)).z();
    if (!r.empty() && r.area() < long(K.width_px) * K.height_px) ++partial;
    // Wholly in view and well in front: the box is the sampled extent plus a few pixels.
    if (zc > 2 * radius && u_max >= 0 && r.u0 > 0 && r.v0 > 0 && r.u1 < K.width_px &&
        r.v1 < K.height_px && radius * K.focal_px / zc > 20) {
      ++tight_checked;
      EXPECT_LE(u_min - r.u0, 4) << "case " << k;
      EXPECT_LE(r.u1 - 1 - u_max, 4) << "case " << k;
      EXPECT_LE(v_min - r.v0, 4) << "case " << k;
      EXPECT_LE(r.v1 - 1 - v_max, 4) << "case " << k;
    }
  }
  EXPECT_GE(partial, 100);
  EXPECT_GE(tight_checked, 30);
}

TEST(SphereScreenBounds, InvisibleAndEnclosingCases) {
  const CameraConfig c;
  const Intrinsics K = IntrinsicsOf(c);
  const CameraPose pose = StrapdownPose(c, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero());
  auto at = [&](double x, double y, double z) {
    return Eigen::Vector3d(pose.p_WC_W + pose.R_WC * Eigen::Vector3d(x, y, z));
  };
  EXPECT_TRUE(SphereScreenBounds(K, pose, at(0, 0, -5), 1.0, 0.05).empty());    // behind
  EXPECT_TRUE(SphereScreenBounds(K, pose, at(0, 0, 0.02), 0.01, 0.05).empty()); // before near
  EXPECT_TRUE(SphereScreenBounds(K, pose, at(80, 0, 10), 1.0, 0.05).empty());   // off to the side
  const PixelRect all = SphereScreenBounds(K, pose, at(0.2, 0, 0.1), 0.5, 0.05);  // camera inside
  EXPECT_EQ(all.u0, 0);
  EXPECT_EQ(all.v0, 0);
  EXPECT_EQ(all.u1, K.width_px);
  EXPECT_EQ(all.v1, K.height_px);
  const PixelRect centre = SphereScreenBounds(K, pose, at(0, 0, 20), 0.5, 0.05);  // ±16 px
  EXPECT_NEAR(0.5 * (centre.u0 + centre.u1 - 1), K.cx_px, 1.0);
  EXPECT_NEAR(centre.u1 - centre.u0, 2 * 640.0 * 0.5 / std::sqrt(400.0 - 0.25) + 5, 2.0);
}

TEST(Rotation, RpyRoundTrip) {
  for (double r : {-2.0, -0.3, 0.0, 0.7})
    for (double p : {-1.2, 0.0, 0.4})
      for (double y : {-3.0, 0.0, 1.5}) {
        const Eigen::Vector3d rpy = RpyFromRotation(RotationFromRpy(r, p, y));
        EXPECT_NEAR(rpy.x(), r, 1e-12);
        EXPECT_NEAR(rpy.y(), p, 1e-12);
        EXPECT_NEAR(rpy.z(), y, 1e-12);
      }
}

}  // namespace
}  // namespace isim::render
