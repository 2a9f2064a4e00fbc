#include "isim/sim/scripted_commands.hpp"

#include <cmath>

#include "isim/base/errors.hpp"

namespace isim::sim {

ScriptedCommands::ScriptedCommands(std::vector<ScriptStep> steps) : steps_(std::move(steps)) {
  for (std::size_t i = 1; i < steps_.size(); ++i)
    ISIM_CHECK(steps_[i].t_s > steps_[i - 1].t_s, "script steps must have increasing times");
}

control::OffboardSetpoint ScriptedCommands::At(double t) const {
  control::OffboardSetpoint sp;
  sp.v_W_mps.setZero();
  sp.yaw_rate_radps = 0.0;
  // Small tolerance so a step at t_s is in force at the tick that lands on t_s.
  for (const auto& s : steps_) {
    if (s.t_s > t + 1e-9) break;
    for (int i = 0; i < 3; ++i)
      if (std::isfinite(s.v_W_mps[i])) sp.v_W_mps[i] = s.v_W_mps[i];
    if (std::isfinite(s.yaw_rate_radps)) sp.yaw_rate_radps = s.yaw_rate_radps;
  }
  return sp;
}

control::OffboardSetpoint ScriptedCommands::Command(const TickContext& ctx, std::optional<Termination>*) {
  return At(ctx.t_s);
}

}  // namespace isim::sim
