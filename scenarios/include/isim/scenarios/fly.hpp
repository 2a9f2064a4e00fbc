// Flying one scenario: builds the command source from the scenario, runs the closed loop and
// writes the result files.
#pragma once

#include <string>
#include <vector>

#include "isim/scenarios/scenario.hpp"
#include "isim/sim/runner.hpp"
#include "isim/sim/scripted_commands.hpp"

namespace isim::scenarios {

// Collects trajectory samples in memory.
class TrajectoryRecorder final : public sim::TrajectorySink {
 public:
  void Append(const sim::TrajectorySample& s) override { samples.push_back(s); }
  std::vector<sim::TrajectorySample> samples;
};

// The scripted command source the scenario's `commands:` describe.
std::vector<sim::ScriptStep> MakeScript(const Scenario& s);

// Interception figures of a run with a target.
struct InterceptSummary {
  bool measured = false;             // the scenario has a target
  double miss_distance_m = 0.0;      // closest approach, vehicle centre to target centre
  double time_to_closest_s = 0.0;
  double speed_at_closest_mps = 0.0;
  bool hit = false;                  // miss distance <= target radius + vehicle radius
};

// Runs the scenario once (scripted commands, or the policy with the camera in the loop when
// policy.type is set); fills `trajectory` and `intercept` when non-null. `seed` drives the
// sensor noise and the policy.
sim::RunResult FlyScenario(const Scenario& s, TrajectoryRecorder* trajectory,
                           InterceptSummary* intercept = nullptr, std::uint64_t seed = 1);

// trajectory.csv text: header and one row per sample (columns documented in README).
std::string TrajectoryCsv(const std::vector<sim::TrajectorySample>& samples);

// Writes DIR/trajectory.csv, DIR/scenario.resolved.yaml and DIR/result.json.
void WriteFlyOutputs(const std::string& dir, const Scenario& s, const sim::RunResult& r,
                     const std::vector<sim::TrajectorySample>& samples,
                     const InterceptSummary& intercept = {});

}  // namespace isim::scenarios
