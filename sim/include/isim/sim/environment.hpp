// The moving world around the vehicle: target motion and wind, as pure functions of time built
// once per run from a config and the run's seed (so threads and resumes give the same answer).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "isim/base/serialize.hpp"

namespace isim::sim {

struct TargetMotionConfig {
  // static | constant_velocity | weave (constant velocity + sinusoid along an axis) |
  // random_walk (velocity driven by white acceleration noise, piecewise constant per step)
  std::string type = "static";
  Eigen::Vector3d velocity_ned_mps = Eigen::Vector3d::Zero();    // mean velocity
  Eigen::Vector3d weave_axis_ned = Eigen::Vector3d(0, 1, 0);     // direction of the weave
  double weave_amplitude_m = 2.0;
  double weave_frequency_hz = 0.3;
  double random_walk_accel_sigma_mps2 = 1.0;  // std of the acceleration noise per axis
  double random_walk_step_s = 0.1;
  double max_speed_mps = 10.0;                // random walk speed cap

  template <class Archive>
  void Serialize(Archive* a) {
    a->VisitChoice("type", &type, {"static", "constant_velocity", "weave", "random_walk"});
    a->Visit("velocity_ned_mps", &velocity_ned_mps, Bounds::Closed(-100, 100));
    a->Visit("weave_axis_ned", &weave_axis_ned);
    a->Visit("weave_amplitude_m", &weave_amplitude_m, Bounds::Closed(0.0, Bounds::kMaxWorldExtent_m));
    a->Visit("weave_frequency_hz", &weave_frequency_hz, Bounds::NonNegative());
    a->Visit("random_walk_accel_sigma_mps2", &random_walk_accel_sigma_mps2, Bounds::NonNegative());
    a->Visit("random_walk_step_s", &random_walk_step_s, Bounds{0.001, 10.0, false, false});
    a->Visit("max_speed_mps", &max_speed_mps, Bounds::Positive());
  }
};

// The checks across the fields: a random walk starts no faster than its cap (it never exceeds
// it). Throws FieldError keyed like the config ("velocity_ned_mps").
void ValidateTargetMotionConfig(const TargetMotionConfig& c);

class TargetMotion {
 public:
  // p0: position at t = 0; horizon_s: how far a random walk is generated (held after). Throws
  // FieldError for a config ValidateTargetMotionConfig rejects.
  TargetMotion(const TargetMotionConfig& c, const Eigen::Vector3d& p0, double horizon_s,
               std::uint64_t seed);
  Eigen::Vector3d Position(double t_s) const;
  Eigen::Vector3d Velocity(double t_s) const;

 private:
  enum class Kind { kStatic, kConstantVelocity, kWeave, kRandomWalk };
  TargetMotionConfig c_;
  Kind kind_ = Kind::kStatic;  // c_.type, decided once (Position runs every tick)
  Eigen::Vector3d p0_, axis_;
  std::vector<Eigen::Vector3d> knots_p_, knots_v_;  // random walk
};

struct GustConfig {
  // none | sinusoids: a sum of sinusoids per axis with seeded random phases and frequencies in
  // [min_frequency_hz, max_frequency_hz], scaled to the given standard deviation.
  std::string type = "none";
  Eigen::Vector3d sigma_mps = Eigen::Vector3d(1.5, 1.5, 0.5);
  double min_frequency_hz = 0.05;
  double max_frequency_hz = 1.0;
  int components = 8;

  template <class Archive>
  void Serialize(Archive* a) {
    a->VisitChoice("type", &type, {"none", "sinusoids"});
    a->Visit("sigma_mps", &sigma_mps, Bounds::NonNegative());
    a->Visit("min_frequency_hz", &min_frequency_hz, Bounds::Positive());
    a->Visit("max_frequency_hz", &max_frequency_hz, Bounds::Positive());
    a->Visit("components", &components, Bounds::Closed(1, 64));
  }
};

class WindModel {
 public:
  WindModel(const Eigen::Vector3d& mean_ned_mps, const GustConfig& gust, std::uint64_t seed);
  Eigen::Vector3d At(double t_s) const;

 private:
  Eigen::Vector3d mean_;
  struct Component {
    int axis;
    double amplitude, omega, phase;
  };
  std::vector<Component> comps_;
};

}  // namespace isim::sim
