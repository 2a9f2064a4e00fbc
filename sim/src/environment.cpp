#include "isim/sim/environment.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "isim/base/errors.hpp"
#include "isim/base/format.hpp"
#include "isim/base/random.hpp"

namespace isim::sim {

void ValidateTargetMotionConfig(const TargetMotionConfig& c) {
  if (c.type == "random_walk" && c.velocity_ned_mps.norm() > c.max_speed_mps)
    throw FieldError("velocity_ned_mps", "a random walk starts no faster than its max_speed_mps (" +
                                             ExactNumber(c.max_speed_mps) + " m/s); |velocity_ned_mps| is " +
                                             ExactNumber(c.velocity_ned_mps.norm()) + " m/s");
}

TargetMotion::TargetMotion(const TargetMotionConfig& c, const Eigen::Vector3d& p0, double horizon,
                           std::uint64_t seed)
    : c_(c), p0_(p0), axis_(c.weave_axis_ned.norm() > 0 ? c.weave_axis_ned.normalized()
                                                        : Eigen::Vector3d(0, 1, 0)) {
  kind_ = c_.type == "static" ? Kind::kStatic
          : c_.type == "constant_velocity" ? Kind::kConstantVelocity
          : c_.type == "weave" ? Kind::kWeave
                               : Kind::kRandomWalk;
  if (kind_ != Kind::kRandomWalk) return;
  ValidateTargetMotionConfig(c_);
  std::mt19937_64 rng(seed);
  const double dt = c_.random_walk_step_s;
  const int n = static_cast<int>(std::ceil(std::max(horizon, dt) / dt)) + 1;
  Eigen::Vector3d p = p0, v = c_.velocity_ned_mps;
  for (int k = 0; k < n; ++k) {
    knots_p_.push_back(p);
    knots_v_.push_back(v);
    p += v * dt;
    v += c_.random_walk_accel_sigma_mps2 * dt * Eigen::Vector3d(Normal01(&rng), Normal01(&rng), Normal01(&rng));
    if (v.norm() > c_.max_speed_mps) v *= c_.max_speed_mps / v.norm();
  }
}

Eigen::Vector3d TargetMotion::Position(double t) const {
  if (kind_ == Kind::kStatic) return p0_;
  if (kind_ == Kind::kConstantVelocity) return p0_ + c_.velocity_ned_mps * t;
  if (kind_ == Kind::kWeave)
    return p0_ + c_.velocity_ned_mps * t +
           axis_ * c_.weave_amplitude_m * std::sin(2 * M_PI * c_.weave_frequency_hz * t);
  // Random walk: velocity constant within each step.
  const double dt = c_.random_walk_step_s;
  const int last = static_cast<int>(knots_p_.size()) - 1;
  const int k = std::clamp(static_cast<int>(std::floor(std::max(t, 0.0) / dt)), 0, last);
  return knots_p_[k] + knots_v_[k] * (std::max(t, 0.0) - k * dt);
}

Eigen::Vector3d TargetMotion::Velocity(double t) const {
  if (kind_ == Kind::kStatic) return Eigen::Vector3d::Zero();
  if (kind_ == Kind::kConstantVelocity) return c_.velocity_ned_mps;
  if (kind_ == Kind::kWeave)
    return c_.velocity_ned_mps + axis_ * c_.weave_amplitude_m * 2 * M_PI * c_.weave_frequency_hz *
                                     std::cos(2 * M_PI * c_.weave_frequency_hz * t);
  const int last = static_cast<int>(knots_v_.size()) - 1;
  const int k = std::clamp(static_cast<int>(std::floor(std::max(t, 0.0) / c_.random_walk_step_s)), 0, last);
  return knots_v_[k];
}

WindModel::WindModel(const Eigen::Vector3d& mean, const GustConfig& g, std::uint64_t seed) : mean_(mean) {
  if (g.type == "none") return;
  std::mt19937_64 rng(seed);
  for (int axis = 0; axis < 3; ++axis) {
    // Equal-amplitude components whose sum has standard deviation sigma.
    const double amp = g.sigma_mps[axis] * std::sqrt(2.0 / g.components);
    for (int i = 0; i < g.components; ++i) {
      const double f_hz = UniformReal(&rng, g.min_frequency_hz, g.max_frequency_hz);
      comps_.push_back({axis, amp, 2 * M_PI * f_hz, UniformReal(&rng, 0.0, 2 * M_PI)});
    }
  }
}

Eigen::Vector3d WindModel::At(double t) const {
  Eigen::Vector3d w = mean_;
  for (const auto& c : comps_) w[c.axis] += c.amplitude * std::sin(c.omega * t + c.phase);
  return w;
}

}  // namespace isim::sim
