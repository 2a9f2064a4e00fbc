// Image Jacobian of a point feature (paper Eq. imageJacobianMatrix, Chaumette & Hutchinson 2006).
//
// d/dt p̄ = L_s(p̄, c_z) [v; ω], with v (m/s) and ω (rad/s) the camera's linear and angular
// velocity expressed in the camera frame itself (x right, y down, z optical axis), the point
// fixed in the world, and c_z > 0 its depth (camera-frame z), metres.
#pragma once

#include <Eigen/Core>

namespace isim::render {

// 2x6, columns (v_x, v_y, v_z, ω_x, ω_y, ω_z).
Eigen::Matrix<double, 2, 6> ImageJacobian(const Eigen::Vector2d& p_bar, double c_z_m);

// Reduced 2x4 form (Eq. imageJacobianMatrix_small) with ω_x = ω_z = 0:
// columns (v_x, v_y, v_z, ω_y) of the gimbal camera.
Eigen::Matrix<double, 2, 4> ReducedImageJacobian(const Eigen::Vector2d& p_bar, double c_z_m);

}  // namespace isim::render
