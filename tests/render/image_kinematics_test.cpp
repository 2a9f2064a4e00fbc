// Image Jacobian against finite differences of the projection of a point seen by a moving
// camera, one degree of freedom at a time and combined.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "isim/render/camera.hpp"
#include "isim/render/image_kinematics.hpp"

namespace isim::render {
namespace {

// Normalised image coordinates of the fixed world point p_W seen by the camera after moving
// for time t with constant body-frame twist (v, ω) from pose0 (v, ω in the camera frame).
Eigen::Vector2d ProjectAfter(const CameraPose& pose0, const Eigen::Matrix<double, 6, 1>& twist,
                             double t, const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d v = twist.head<3>(), w = twist.tail<3>();
  CameraPose pose = pose0;
  const double angle = w.norm() * t;
  const Eigen::Matrix3d dR = w.norm() > 0 ? Eigen::AngleAxisd(angle, w.normalized()).toRotationMatrix()
                                       : Eigen::Matrix3d::Identity();
  pose.R_WC = pose0.R_WC * dR;
  // Constant body-frame velocity under constant body rate: integrate exactly enough for a
  // central difference (the O(t^2) path curvature cancels).
  pose.p_WC_W = pose0.p_WC_W + pose0.R_WC * (v * t);
  const Intrinsics K;
  return ProjectPoint(K, pose, p_W).p_bar;
}

TEST(ImageJacobian, MatchesFiniteDifferencesAllSixDof) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double h = 1e-5;
  double worst = 0.0;
  for (int trial = 0; trial < 40; ++trial) {
    CameraPose pose;
    pose.R_WC = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
    pose.p_WC_W = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 20.0;
    const double depth = 1.0 + 29.0 * (0.5 + 0.5 * u(rng));
    const Eigen::Vector3d p_C(u(rng) * depth, 0.6 * u(rng) * depth, depth);
    const Eigen::Vector3d p_W = pose.p_WC_W + pose.R_WC * p_C;
    const Eigen::Vector2d p_bar = p_C.head<2>() / p_C.z();
    const Eigen::Matrix<double, 2, 6> L = ImageJacobian(p_bar, p_C.z());
    for (int k = 0; k < 7; ++k) {
      Eigen::Matrix<double, 6, 1> twist = Eigen::Matrix<double, 6, 1>::Zero();
      if (k < 6) twist(k) = (k < 3 ? 5.0 : 0.7);  // m/s or rad/s
      else
        for (int j = 0; j < 6; ++j) twist(j) = u(rng) * (j < 3 ? 5.0 : 0.7);
      const Eigen::Vector2d fd =
          (ProjectAfter(pose, twist, h, p_W) - ProjectAfter(pose, twist, -h, p_W)) / (2 * h);
      const double err = (fd - L * twist).norm();
      worst = std::max(worst, err);
      EXPECT_LT(err, 1e-6) << "trial " << trial << " dof " << k;
    }
  }
  ::testing::Test::RecordProperty("worst_error", std::to_string(worst));
}

TEST(ImageJacobian, ReducedFormKeepsVelocitiesAndPitchRate) {
  const Eigen::Vector2d p(0.3, -0.2);
  const Eigen::Matrix<double, 2, 6> L = ImageJacobian(p, 12.0);
  const Eigen::Matrix<double, 2, 4> Lr = ReducedImageJacobian(p, 12.0);
  for (int i = 0; i < 3; ++i) EXPECT_EQ((Lr.col(i) - L.col(i)).norm(), 0.0);
  EXPECT_EQ((Lr.col(3) - L.col(4)).norm(), 0.0);
  // Eq. imageJacobianMatrix_small by hand.
  EXPECT_DOUBLE_EQ(Lr(0, 0), -1.0 / 12.0);
  EXPECT_DOUBLE_EQ(Lr(0, 2), 0.3 / 12.0);
  EXPECT_DOUBLE_EQ(Lr(0, 3), -(1.0 + 0.09));
  EXPECT_DOUBLE_EQ(Lr(1, 1), -1.0 / 12.0);
  EXPECT_DOUBLE_EQ(Lr(1, 2), -0.2 / 12.0);
  EXPECT_DOUBLE_EQ(Lr(1, 3), 0.3 * 0.2);
}

TEST(LyapunovDerivative, MatchesTheCaseStudyTerms) {
  // D_x = p_x (-v_x/c + v_z p_x / c - (1 + p_x^2) w), D_y = p_y (-v_y/c + v_z p_y / c - p_x p_y w).
  const Eigen::Vector2d p(0.1, -0.2);
  const double c = 8.0, w = 0.05;
  const Eigen::Vector3d v(1.0, -2.0, 15.0);
  const double dx = 0.1 * (-1.0 / c + 15.0 * 0.1 / c - (1 + 0.01) * w);
  const double dy = -0.2 * (2.0 / c + 15.0 * -0.2 / c - 0.1 * -0.2 * w);
  EXPECT_NEAR(LyapunovDerivativeX(p.x(), v.x(), v.z(), c, w), dx, 1e-15);
  EXPECT_NEAR(LyapunovDerivativeY(p.x(), p.y(), v.y(), v.z(), c, w), dy, 1e-15);
  EXPECT_NEAR(LyapunovDerivative(p, v, w, c), dx + dy, 1e-15);
}

// The written-out image rates are the reduced Jacobian applied to (v_x, v_y, v_z, ω_y), and D is
// the gradient of V = |p̄|²/2 along them, over a sweep of states and commands.
TEST(ImageKinematics, RatesAreTheReducedJacobianAppliedAndDIsTheirLyapunovDerivative) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pb(-1, 1), cz(0.5, 50), vel(-15, 15), wy(-0.2, 0.2);
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector2d p(pb(rng), pb(rng));
    const double c = cz(rng), w = wy(rng);
    const Eigen::Vector3d v(vel(rng), vel(rng), vel(rng));
    const Eigen::Vector4d u(v.x(), v.y(), v.z(), w);
    const Eigen::Vector2d pdot = ReducedImageJacobian(p, c) * u;
    const double scale = 1.0 + pdot.cwiseAbs().maxCoeff();
    EXPECT_NEAR(ImageRateX(p.x(), v.x(), v.z(), c, w), pdot.x(), 1e-13 * scale);
    EXPECT_NEAR(ImageRateY(p.x(), p.y(), v.y(), v.z(), c, w), pdot.y(), 1e-13 * scale);
    EXPECT_NEAR(LyapunovDerivative(p, v, w, c), p.dot(pdot), 1e-13 * scale);
  }
}

// The depth-scaled rates (what certification bounds) are c_z times the rates, and D rebuilt from
// them is the case study's D, over the same sweep.
TEST(ImageKinematics, DepthScaledRatesAreDepthTimesRates) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> pb(-1, 1), cz(0.5, 50), vel(-150, 150), vz(0.1, 15), wy(-0.2, 0.2);
  for (int k = 0; k < 2000; ++k) {
    const double px = pb(rng), py = pb(rng), c = cz(rng), w = wy(rng), vx = vel(rng), vy = vel(rng), v = vz(rng);
    const double rx = ImageRateX(px, vx, v, c, w), ry = ImageRateY(px, py, vy, v, c, w);
    const double sx = DepthScaledImageRateX(px, vx, v, c, w), sy = DepthScaledImageRateY(px, py, vy, v, c, w);
    EXPECT_NEAR(sx, c * rx, 1e-12 * (1 + std::abs(sx)));
    EXPECT_NEAR(sy, c * ry, 1e-12 * (1 + std::abs(sy)));
    const double dx = LyapunovDerivativeX(px, vx, v, c, w), dy = LyapunovDerivativeY(px, py, vy, v, c, w);
    EXPECT_NEAR(LyapunovDerivativeFromDepthScaledRate(px, sx, c), dx, 1e-12 * (1 + std::abs(dx)));
    EXPECT_NEAR(LyapunovDerivativeFromDepthScaledRate(py, sy, c), dy, 1e-12 * (1 + std::abs(dy)));
  }
}

// One definition of a violation: D < 0 satisfies the condition; zero, positive and NaN do not.
TEST(ImageKinematics, ViolationIsDNotNegative) {
  EXPECT_FALSE(ViolatesLyapunov(-1e-300));
  EXPECT_FALSE(ViolatesLyapunov(-3.0));
  EXPECT_TRUE(ViolatesLyapunov(0.0));
  EXPECT_TRUE(ViolatesLyapunov(-0.0));
  EXPECT_TRUE(ViolatesLyapunov(2.5));
  EXPECT_TRUE(ViolatesLyapunov(std::nan("")));
}

// The normalised projection is (x/z, y/z), as ProjectPoint reports it.
TEST(ImageKinematics, NormalisedImagePointIsXOverZYOverZ) {
  const Eigen::Vector2d p = NormalisedImagePoint(Eigen::Vector3d(2.0, -3.0, 8.0));
  EXPECT_DOUBLE_EQ(p.x(), 0.25);
  EXPECT_DOUBLE_EQ(p.y(), -0.375);
}

}  // namespace
}  // namespace isim::render
