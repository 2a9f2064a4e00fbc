// The observer that measures the continuous closest approach to the target and ends the run at
// a hit, a collision with the scene or once the target has been passed.
#pragma once

#include <limits>
#include <optional>

#include <Eigen/Core>

#include "isim/flight/run_world.hpp"
#include "isim/sim/collision_world.hpp"
#include "isim/sim/runner.hpp"

namespace isim::flight {

// Closest approach between the vehicle centre and the (moving) target, continuous within each
// integration interval (linear relative motion between its ends), and contact by continuous
// collision detection in a Bullet world (sim::CollisionWorld: the vehicle's collision sphere swept
// along the interval against the target sphere and the scene's objects as obstacles). Ends the
// run at contact with the target ("hit"; the miss distance is then the closest approach of the
// straight line the vehicle is on), at contact with an obstacle ("collision", naming it), or once
// the target has been passed ("target_passed").
class InterceptObserver final : public sim::RunObserver {
 public:
  InterceptObserver(const Scenario& s, const RunWorld& world);
  int rate_hz() const override { return 1; }  // no tick work; all in AfterInterval
  std::optional<sim::Termination> Tick(const sim::TickContext&) override { return std::nullopt; }
  std::optional<sim::Termination> AfterInterval(double t0, const sim::PlantState& x0, double t1,
                                                const sim::PlantState& x1) override;

  double miss_distance_m() const { return min_dist_; }
  double time_to_closest_s() const { return t_min_; }
  double speed_at_closest_mps() const { return speed_min_; }
  bool hit() const { return hit_; }
  // Closest-approach offset vehicle - target (NED) and the relative velocity there.
  const Eigen::Vector3d& offset_at_closest() const { return rel_min_; }
  const Eigen::Vector3d& relative_velocity_at_closest() const { return vrel_min_; }
  double hit_radius_m() const { return hit_radius_; }
  // max |mean acceleration of an interval, normal to the velocity| (speeds >= 0.5 m/s), m/s^2.
  double peak_lateral_accel_mps2() const { return peak_lat_; }

 private:
  const sim::TargetMotion& target_;
  double hit_radius_;
  sim::CollisionWorld collision_;
  bool hit_ = false, first_interval_ = true;
  double peak_lat_ = 0.0;
  double min_dist_ = std::numeric_limits<double>::infinity();
  double t_min_ = 0, speed_min_ = 0;
  Eigen::Vector3d rel_min_ = Eigen::Vector3d::Zero(), vrel_min_ = Eigen::Vector3d::UnitX();
};

}  // namespace isim::flight
