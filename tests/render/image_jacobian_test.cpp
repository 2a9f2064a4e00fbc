// Image Jacobian against finite differences of the projection of a point seen by a moving
// camera, one degree of freedom at a time and combined.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "isim/render/camera.hpp"
#include "isim/render/image_jacobian.hpp"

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

}  // namespace
}  // namespace isim::render
