// The onboard policy as the loop's command source: sensor output -> Observation -> Policy ->
// gimbal-frame Action -> NED velocity setpoint + yaw rate, with the hover before the start, the
// forward-speed ramp, the hold and search after a lost target, and the policy trace.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "isim/policy/builtin.hpp"
#include "isim/policy/policy.hpp"
#include "isim/flight/camera_loop.hpp"
#include "isim/flight/policy_trace.hpp"
#include "isim/flight/run_world.hpp"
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
  bool obs_coasted_ = false;  // obs_'s report is the tracker's prediction
  Eigen::Vector3d obs_p_W_m_ = Eigen::Vector3d::Zero();
  policy::Action act_;
  bool have_valid_ = false;
  double t_last_valid_ = -1e9;
  policy::Action last_valid_action_;
  PolicyTrace trace_;
};

}  // namespace isim::flight
