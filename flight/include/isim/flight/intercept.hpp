// Interception in the closed loop: the onboard policy as a command source (sensor output ->
// Observation -> Policy -> gimbal-frame Action -> NED velocity setpoint + yaw rate), and the
// observer that measures the continuous closest approach to the target.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "isim/policy/builtin.hpp"
#include "isim/policy/policy.hpp"
#include "isim/flight/camera_loop.hpp"
#include "isim/flight/policy_trace.hpp"
#include "isim/sim/collision_world.hpp"
#include "isim/sim/runner.hpp"

namespace isim::flight {

class PolicyCommandSource final : public sim::CommandSource {
 public:
  // `camera` supplies the detections; `policy` is owned.
  PolicyCommandSource(const Scenario& s, const RunWorld& world,
                      std::unique_ptr<policy::Policy> policy, CameraObserver* camera,
                      std::uint64_t seed);
  void Reset() override;
  control::OffboardSetpoint Command(const sim::TickContext& ctx,
                                    std::optional<sim::Termination>* stop) override;
  // With pausing on (SetPauseForAgent), the loop pauses before every tick at which the policy
  // acts (from policy.start_s, with a detection): last_observation() is then that tick's
  // observation, and the policy's Act runs when the loop resumes.
  bool PauseBeforeCommand(const sim::TickContext& ctx) override;
  void SetPauseForAgent(bool on) { pause_for_agent_ = on; }

  // The observation of the latest tick (for logging and tests).
  const policy::Observation& last_observation() const { return obs_; }
  // The vehicle's true position at that observation's tick, NED.
  const Eigen::Vector3d& observed_position_W_m() const { return obs_p_W_m_; }
  // Every policy tick after start_s.
  const PolicyTrace& trace() const { return trace_; }
  const policy::Action& last_action() const { return act_; }
  // Commanded forward speed of the ramp at time t.
  double ForwardSpeed(double t_s) const;

 private:
  policy::Observation Observe(const sim::TickContext& ctx);

  const Scenario& s_;
  const RunWorld& world_;
  std::unique_ptr<policy::Policy> policy_;
  CameraObserver* camera_;
  std::uint64_t seed_;
  bool pause_for_agent_ = false;
  std::int64_t observed_tick_ = -1;  // the tick obs_ was observed at by PauseBeforeCommand
  policy::Observation obs_;
  Eigen::Vector3d obs_p_W_m_ = Eigen::Vector3d::Zero();
  policy::Action act_;
  bool have_valid_ = false;
  double t_last_valid_ = -1e9;
  policy::Action last_valid_action_;
  PolicyTrace trace_;
};

// Creates the scenario's policy (throws InputError for bad parameters or files).
std::unique_ptr<policy::Policy> MakePolicy(const Scenario& s);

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
