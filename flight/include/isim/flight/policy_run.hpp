// One policy run of a scenario, assembled once for both ways of flying it: FlyScenario runs it
// to the end, AgentRun (agent_run.hpp) pauses it at every policy tick for an outside agent.
// The run's moving world, its loop configuration, the camera, the closest-approach observer,
// the policy as command source and the stepped loop, wired as `fly` and `batch` fly them.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "isim/flight/camera_loop.hpp"
#include "isim/flight/fly.hpp"
#include "isim/flight/intercept_observer.hpp"
#include "isim/flight/make_policy.hpp"
#include "isim/flight/policy_command_source.hpp"

namespace isim::flight {

// The seed a run's policy is reset with (Policy::Reset), from the run's seed.
std::uint64_t PolicySeed(std::uint64_t run_seed);

class PolicyRun {
 public:
  // `s` (a policy scenario) must outlive the run; `seed` as FlyScenario takes it; `policy`
  // replaces the scenario's own (null: MakePolicy(s)). Throws as FlyScenario does.
  PolicyRun(const Scenario& s, std::uint64_t seed, std::unique_ptr<policy::Policy> policy,
            sim::TrajectorySink* sink);

  sim::SteppedClosedLoop& loop() { return *loop_; }
  PolicyCommandSource& commands() { return commands_; }
  const PolicyCommandSource& commands() const { return commands_; }
  CameraObserver& camera() { return camera_; }
  const RunWorld& world() const { return world_; }
  const InterceptObserver* intercept() const { return icpt_ ? &*icpt_ : nullptr; }
  // The run's figures so far (final once the loop has ended), as FlyScenario reports them.
  void FillSummary(InterceptSummary* out) const;

 private:
  const Scenario& s_;
  RunWorld world_;
  sim::RunConfig cfg_;
  std::optional<InterceptObserver> icpt_;
  CameraObserver camera_;
  PolicyCommandSource commands_;
  std::vector<sim::RunObserver*> observers_;
  std::unique_ptr<sim::SteppedClosedLoop> loop_;
};

}  // namespace isim::flight
