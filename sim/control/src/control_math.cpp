// Geometry helpers of the cascade (PX4 ControlMath and the matrix-library quaternion ops it
// relies on), written against Eigen in double precision.
#include <algorithm>
#include <cmath>

#include "isim/control/px4_cascade.hpp"

namespace isim::control::detail {

Eigen::Vector3d LimitTilt(const Eigen::Vector3d& body_unit, const Eigen::Vector3d& world_unit,
                          double max_tilt_rad) {
  // Angle between the two unit vectors, clamped to the tilt limit (dot clamped for acos).
  const double dot = std::clamp(body_unit.dot(world_unit), -1.0, 1.0);
  const double angle = std::min(std::acos(dot), max_tilt_rad);
  // Direction of the tilt: the component of body_unit orthogonal to world_unit; when the
  // vectors are parallel any orthogonal direction works, and the angle is 0 or clamped anyway.
  Eigen::Vector3d rejection = body_unit - dot * world_unit;
  if (rejection.squaredNorm() < 1e-12) rejection = world_unit.unitOrthogonal();
  return std::cos(angle) * world_unit + std::sin(angle) * rejection.normalized();
}

Eigen::Quaterniond ThrustToAttitude(const Eigen::Vector3d& thrust_W, double yaw_sp_rad) {
  // Desired body z (FRD down) opposes the thrust; no thrust direction -> level.
  Eigen::Vector3d z_d = -thrust_W;
  if (!z_d.allFinite() || z_d.squaredNorm() < 1e-12) z_d = Eigen::Vector3d::UnitZ();
  z_d.normalize();
  const double yaw = std::isfinite(yaw_sp_rad) ? yaw_sp_rad : 0.0;

  // Body x from the yaw direction rotated by +90 deg crossed with body z; flipped when upside
  // down so the nose stays on the yaw heading; thrust in the horizontal plane: x points down.
  const Eigen::Vector3d y_c(-std::sin(yaw), std::cos(yaw), 0.0);
  Eigen::Vector3d x_d = y_c.cross(z_d);
  if (z_d.z() < 0.0) x_d = -x_d;
  if (std::abs(z_d.z()) < 1e-6) x_d = Eigen::Vector3d::UnitZ();
  x_d.normalize();
  const Eigen::Vector3d y_d = z_d.cross(x_d);

  // Rotation matrix with the body axes as columns -> canonical quaternion.
  Eigen::Matrix3d r_sp;
  r_sp.col(0) = x_d;
  r_sp.col(1) = y_d;
  r_sp.col(2) = z_d;
  return Canonical(Eigen::Quaterniond(r_sp).normalized());
}

Eigen::Quaterniond Canonical(const Eigen::Quaterniond& q) {
  // Scan w, x, y, z; the first clearly non-zero component decides the sign.
  const double c[4] = {q.w(), q.x(), q.y(), q.z()};
  for (double ci : c) {
    if (std::abs(ci) > 1e-12) {
      if (ci > 0.0) return q;
      return Eigen::Quaterniond(-q.w(), -q.x(), -q.y(), -q.z());
    }
  }
  return q;
}

Eigen::Quaterniond ShortestArc(const Eigen::Vector3d& src, const Eigen::Vector3d& dst) {
  // Half-way quaternion (w = cos + 1, v = sin * axis), normalised; antiparallel vectors get a
  // 180 deg rotation about some axis orthogonal to src.
  const Eigen::Vector3d cr = src.cross(dst);
  const double d = src.dot(dst);
  if (cr.norm() < 1e-5 && d < 0.0) {
    const Eigen::Vector3d axis = src.unitOrthogonal();
    return Eigen::Quaterniond(0.0, axis.x(), axis.y(), axis.z());
  }
  Eigen::Quaterniond q(d + std::sqrt(src.squaredNorm() * dst.squaredNorm()), cr.x(), cr.y(),
                       cr.z());
  return q.normalized();
}

double YawOf(const Eigen::Quaterniond& q) {
  // ZYX Euler yaw = atan2(R(1,0), R(0,0)) written in quaternion components.
  return std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()),
                    1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
}

double LowPassAlpha(double dt_s, double cutoff_hz) {
  // Exact-step first-order filter would be 1 - exp(-dt/tau); PX4's AlphaFilter uses this
  // rational form, which we follow.
  if (!(cutoff_hz > 0.0) || !(dt_s > 0.0)) return 1.0;
  const double tau = 1.0 / (2.0 * 3.14159265358979323846 * cutoff_hz);
  return dt_s / (dt_s + tau);
}

}  // namespace isim::control::detail
