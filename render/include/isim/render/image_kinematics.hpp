// Image kinematics of a point feature: the one home of the paper's image model, used by the
// camera model, the paper's method (dataset, verification, particle simulation), the IBVS policy
// and the per-run metrics.
//
// Normalised image coordinates p̄ = (x / z, y / z) of a point at (x, y, z) in a camera frame
// (x right, y down, z optical axis). d/dt p̄ = L_s(p̄, c_z) [v; ω] (paper Eq. imageJacobianMatrix,
// Chaumette & Hutchinson 2006), with v (m/s) and ω (rad/s) the camera's linear and angular
// velocity expressed in the camera frame itself, the point fixed in the world, and c_z > 0 its
// depth (camera-frame z), metres.
#pragma once

#include <Eigen/Core>

namespace isim::render {

// p̄ of a camera-frame point (z != 0).
inline Eigen::Vector2d NormalisedImagePoint(const Eigen::Vector3d& p_C_m) {
  return Eigen::Vector2d(p_C_m.x() / p_C_m.z(), p_C_m.y() / p_C_m.z());
}

// 2x6, columns (v_x, v_y, v_z, ω_x, ω_y, ω_z).
Eigen::Matrix<double, 2, 6> ImageJacobian(const Eigen::Vector2d& p_bar, double c_z_m);

// Reduced 2x4 form (Eq. imageJacobianMatrix_small) with ω_x = ω_z = 0:
// columns (v_x, v_y, v_z, ω_y) of the gimbal camera.
Eigen::Matrix<double, 2, 4> ReducedImageJacobian(const Eigen::Vector2d& p_bar, double c_z_m);

// The rows of L_s' (v_x, v_y, v_z, ω_y) applied, written out as the paper writes them:
//   d p̄_x / dt = -v_x / c_z + v_z p̄_x / c_z - (1 + p̄_x²) ω_y
//   d p̄_y / dt = -v_y / c_z + v_z p̄_y / c_z - p̄_x p̄_y ω_y
inline double ImageRateX(double p_x, double v_x_mps, double v_z_mps, double c_z_m, double omega_y_radps) {
  return -v_x_mps / c_z_m + v_z_mps * p_x / c_z_m - (1 + p_x * p_x) * omega_y_radps;
}
inline double ImageRateY(double p_x, double p_y, double v_y_mps, double v_z_mps, double c_z_m,
                         double omega_y_radps) {
  return -v_y_mps / c_z_m + v_z_mps * p_y / c_z_m - p_x * p_y * omega_y_radps;
}

// The same rates times the depth c_z, polynomial in every argument (no 1/c_z):
//   c_z d p̄_x / dt = -v_x + v_z p̄_x - c_z (1 + p̄_x²) ω_y
//   c_z d p̄_y / dt = -v_y + v_z p̄_y - c_z p̄_x p̄_y ω_y
// With c_z > 0 they have the sign of the rates, and D_x = p̄_x (c_z ṗ̄_x) / c_z
// (LyapunovDerivativeFromDepthScaledRate). T is double or a bound type with +, - and * (the
// intervals and affine forms of certification, policy/method/certify.hpp, which bounds D over
// boxes of states through these).
template <class T>
T DepthScaledImageRateX(const T& p_x, const T& v_x_mps, const T& v_z_mps, const T& c_z_m,
                        const T& omega_y_radps) {
  return v_z_mps * p_x - v_x_mps - c_z_m * ((T(1.0) + p_x * p_x) * omega_y_radps);
}
template <class T>
T DepthScaledImageRateY(const T& p_x, const T& p_y, const T& v_y_mps, const T& v_z_mps, const T& c_z_m,
                        const T& omega_y_radps) {
  return v_z_mps * p_y - v_y_mps - c_z_m * (p_x * (p_y * omega_y_radps));
}
// D of one axis, p̄ ṗ̄ = p̄ (c_z ṗ̄) / c_z, from the depth-scaled rate.
template <class T>
T LyapunovDerivativeFromDepthScaledRate(const T& p, const T& depth_scaled_rate, const T& c_z_m) {
  return p * depth_scaled_rate / c_z_m;
}

// The case study's D-functions (Eq. derived_Lyapunov): D_x = p̄_x ṗ̄_x (V_x = p̄_x² / 2) and
// D_y = p̄_y ṗ̄_y, for the gimbal-frame command (v_x, v_y, v_z), yaw rate ω_y and depth c_z.
inline double LyapunovDerivativeX(double p_x, double v_x_mps, double v_z_mps, double c_z_m,
                                  double omega_y_radps) {
  return p_x * ImageRateX(p_x, v_x_mps, v_z_mps, c_z_m, omega_y_radps);
}
inline double LyapunovDerivativeY(double p_x, double p_y, double v_y_mps, double v_z_mps, double c_z_m,
                                  double omega_y_radps) {
  return p_y * ImageRateY(p_x, p_y, v_y_mps, v_z_mps, c_z_m, omega_y_radps);
}
// D = D_x + D_y, the derivative of V = |p̄|² / 2.
inline double LyapunovDerivative(const Eigen::Vector2d& p_bar, const Eigen::Vector3d& v_G_mps,
                                 double omega_y_radps, double c_z_m) {
  return LyapunovDerivativeX(p_bar.x(), v_G_mps.x(), v_G_mps.z(), c_z_m, omega_y_radps) +
         LyapunovDerivativeY(p_bar.x(), p_bar.y(), v_G_mps.y(), v_G_mps.z(), c_z_m, omega_y_radps);
}

// The one definition of a violation: the (almost) Lyapunov condition asks D < 0, so a state
// with D >= 0, or a D that is not a number, violates it (verification of a network and the run
// metrics both count with this).
constexpr bool ViolatesLyapunov(double D) { return !(D < 0.0); }

}  // namespace isim::render
