#include <cmath>

#include "isim/policy/policy.hpp"

namespace isim::policy {

Eigen::Matrix3d R_WG(double yaw) {
  // Columns: the gimbal x (right), y (down), z (forward) axes expressed in NED.
  const double c = std::cos(yaw), s = std::sin(yaw);
  Eigen::Matrix3d R;
  R << -s, 0, c,
        c, 0, s,
        0, 1, 0;
  return R;
}

}  // namespace isim::policy
