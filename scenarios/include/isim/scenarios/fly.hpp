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

// Runs the scenario once; fills `trajectory` when non-null.
sim::RunResult FlyScenario(const Scenario& s, TrajectoryRecorder* trajectory);

// trajectory.csv text: header and one row per sample (columns documented in README).
std::string TrajectoryCsv(const std::vector<sim::TrajectorySample>& samples);

// Writes DIR/trajectory.csv, DIR/scenario.resolved.yaml and DIR/result.json.
void WriteFlyOutputs(const std::string& dir, const Scenario& s, const sim::RunResult& r,
                     const std::vector<sim::TrajectorySample>& samples);

}  // namespace isim::scenarios
