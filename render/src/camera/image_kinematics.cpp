#include "isim/render/image_kinematics.hpp"

namespace isim::render {

Eigen::Matrix<double, 2, 6> ImageJacobian(const Eigen::Vector2d& p, double z) {
  const double x = p.x(), y = p.y();
  Eigen::Matrix<double, 2, 6> L;
  L << -1.0 / z, 0.0, x / z, x * y, -(1.0 + x * x), y,
       0.0, -1.0 / z, y / z, 1.0 + y * y, -x * y, -x;
  return L;
}

Eigen::Matrix<double, 2, 4> ReducedImageJacobian(const Eigen::Vector2d& p, double z) {
  const Eigen::Matrix<double, 2, 6> L = ImageJacobian(p, z);
  Eigen::Matrix<double, 2, 4> Lr;
  Lr << L.col(0), L.col(1), L.col(2), L.col(4);
  return Lr;
}

}  // namespace isim::render
