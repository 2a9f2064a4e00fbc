#include "isim/flight/agent_run.hpp"

#include "isim/base/errors.hpp"

namespace isim::flight {

// The policy slot of the run, filled with the agent's action at every agent tick.
class AgentRun::Agent final : public policy::Policy {
 public:
  void Reset(std::uint64_t) override {}
  policy::Action Act(const policy::Observation&) override { return action; }
  std::string name() const override { return "agent"; }
  policy::Action action;
};

namespace {

Scenario ForAgent(Scenario s) {
  if (!s.policy.present())
    throw InputError(s.source_path + ": key 'policy.type': an agent flies a policy scenario (not 'none'); "
                     "its policy section sets the start, the forward speed and the distance estimate");
  if (!s.target.present)
    throw InputError(s.source_path + ": key 'target.present': an agent flies at a target; the scenario has none");
  if (s.sensor.source == "render") s.sensor.keep_frames = true;  // for render(); changes no result
  return s;
}

}  // namespace

AgentRun::AgentRun(const Scenario& s, std::uint64_t seed) : s_(ForAgent(s)) {
  auto agent = std::make_unique<Agent>();
  agent_ = agent.get();
  run_ = std::make_unique<PolicyRun>(s_, seed, std::move(agent), nullptr);
  run_->commands().SetPauseForAgent(true);
  run_->loop().Resume();
}

AgentRun::~AgentRun() = default;

double AgentRun::true_depth_m() const {
  const policy::Observation& o = observation();
  const Eigen::Vector3d& p_W = run_->commands().observed_position_W_m();
  return policy::NedToGimbal(o.yaw_rad, run_->world().target.Position(o.t_s) - p_W).z();
}

void AgentRun::Act(const policy::Action& a) {
  if (ended()) throw std::logic_error("AgentRun::Act after the run ended");
  agent_->action = a;
  run_->loop().Resume();
}

InterceptSummary AgentRun::Summary() const {
  InterceptSummary s;
  run_->FillSummary(&s);
  return s;
}

}  // namespace isim::flight
