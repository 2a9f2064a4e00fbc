// A command source that replays a time-stamped script of velocity and yaw-rate setpoints.
#pragma once

#include <vector>

#include "isim/sim/runner.hpp"

namespace isim::sim {

struct ScriptStep {
  double t_s = 0.0;
  Eigen::Vector3d v_W_mps;   // NED velocity from t_s on; NaN component: keep the previous
  double yaw_rate_radps;     // from t_s on; NaN: keep the previous
};

class ScriptedCommands final : public CommandSource {
 public:
  // Steps must be sorted by strictly increasing t_s. Before the first step (and for values
  // never set) the setpoint is zero velocity and zero yaw rate.
  explicit ScriptedCommands(std::vector<ScriptStep> steps);
  control::OffboardSetpoint Command(const TickContext& ctx, std::optional<Termination>* stop) override;
  // The setpoint in force at time t (pure; Command calls it).
  control::OffboardSetpoint At(double t_s) const;

 private:
  std::vector<ScriptStep> steps_;
};

}  // namespace isim::sim
