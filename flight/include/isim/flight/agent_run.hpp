// A policy run flown by an outside agent, one policy tick at a time (the RL environments of
// python/ use it). The scenario's closed loop is the one FlyScenario flies (PolicyRun), paused
// at every tick at which the scenario's policy would act (from policy.start_s, with a
// detection); the agent's action replaces the policy's there. Hover before the start, hold and
// search while the target is lost, the limits and every termination stay the runner's, so an
// agent that acts as the scenario's policy does gives FlyScenario's run exactly.
#pragma once

#include <cstdint>
#include <memory>

#include "isim/flight/policy_run.hpp"

namespace isim::flight {

class AgentRun {
 public:
  // `s`: the run's scenario (a policy scenario; copied), `seed` as FlyScenario takes it. Runs to
  // the first agent tick. Throws InputError for a scenario without a policy.
  AgentRun(const Scenario& s, std::uint64_t seed);
  ~AgentRun();

  bool ended() const { return run_->loop().ended(); }
  // The observation at the current agent tick (the last one once ended).
  const policy::Observation& observation() const { return run_->commands().last_observation(); }
  // The target's depth along the gimbal z axis at the current agent tick, m.
  double true_depth_m() const;
  // Acts at the current agent tick and runs to the next one (or the end).
  void Act(const policy::Action& a);

  const sim::RunResult& result() const { return run_->loop().result(); }
  // The closest approach between vehicle and target so far, m.
  double closest_approach_m() const { return run_->intercept()->miss_distance_m(); }
  // The closest approach (final once ended), hit, and the run's figures.
  InterceptSummary Summary() const;
  const Scenario& scenario() const { return s_; }
  // The last rendered frame, BGR (empty unless the sensor renders).
  const cv::Mat& last_frame() { return run_->camera().sensor().last_frame(); }

 private:
  class Agent;
  Scenario s_;
  Agent* agent_ = nullptr;  // owned by run_'s command source
  std::unique_ptr<PolicyRun> run_;
};

}  // namespace isim::flight
