// Flying one scenario: builds the command source from the scenario, runs the closed loop and
// writes the result files.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "isim/render/sensor.hpp"
#include "isim/flight/policy_trace.hpp"
#include "isim/scenarios/scenario.hpp"
#include "isim/sim/runner.hpp"
#include "isim/sim/scripted_commands.hpp"

namespace isim::flight {

using scenarios::Scenario;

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
  bool hit = false;                  // contact with the target (see InterceptObserver)
  double hit_radius_m = 0.0;         // target radius + vehicle collision radius of this run
  // Figures of scenarios/run_metrics.hpp (NaN where not defined):
  // closest-approach offset (vehicle - target) in the target plane normal to the relative
  // velocity, right of and below the approach, m (NaN if the run ended before the pass);
  double impact_h_m = std::nan(""), impact_v_m = std::nan("");
  double image_error_at_closest = std::nan("");   // |p̄| of the last detection before closest approach
  // |p̄| enters and stays within 0.05 while the target is >= 3 m deep, from policy.start_s; and
  // the mean |p̄| over that stay.
  double convergence_time_s = std::nan("");
  double steady_image_error = std::nan("");
  double lyapunov_violation_fraction = std::nan("");  // ticks with D_x + D_y > 0 (true c_z)
  // max |acceleration normal to the velocity| over the integration intervals (mean acceleration
  // of each interval), m/s^2
  double peak_lateral_accel_mps2 = 0.0;
  int detection_dropouts = 0;  // camera frames from policy.start_s on without a detection (out of view too)

  // As result.json holds it (when measured): the impact point as [h, v]; non-finite figures
  // are written as null. Not written: measured, hit_radius_m (the scenario's).
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("hit", &hit);
    a->Visit("miss_distance_m", &miss_distance_m);
    a->Visit("time_to_closest_s", &time_to_closest_s);
    a->Visit("speed_at_closest_mps", &speed_at_closest_mps);
    Eigen::Vector2d impact_point_m(impact_h_m, impact_v_m);
    a->Visit("impact_point_m", &impact_point_m, Bounds::AnyOrNaN());
    impact_h_m = impact_point_m.x();
    impact_v_m = impact_point_m.y();
    a->Visit("image_error_at_closest", &image_error_at_closest, Bounds::AnyOrNaN());
    a->Visit("convergence_time_s", &convergence_time_s, Bounds::AnyOrNaN());
    a->Visit("steady_image_error", &steady_image_error, Bounds::AnyOrNaN());
    a->Visit("lyapunov_violation_fraction", &lyapunov_violation_fraction, Bounds::AnyOrNaN());
    a->Visit("peak_lateral_accel_mps2", &peak_lateral_accel_mps2);
    a->Visit("detection_dropouts", &detection_dropouts);
  }
};

// Runs the scenario once (scripted commands, or the policy with the camera in the loop when
// policy.type is set); fills `trajectory` and `intercept` when non-null. `seed` drives the
// sensor noise and the policy.
sim::RunResult FlyScenario(const Scenario& s, TrajectoryRecorder* trajectory,
                           InterceptSummary* intercept = nullptr, std::uint64_t seed = 1);

// Everything a run can record besides its RunResult (each filled when non-null).
struct FlyRecord {
  TrajectoryRecorder* trajectory = nullptr;       // vehicle state at every control tick
  InterceptSummary* intercept = nullptr;          // closest approach and per-run metrics
  PolicyTrace* policy_trace = nullptr;            // policy ticks (policy scenarios)
  std::vector<render::SensorOutput>* camera_track = nullptr;  // camera ticks (policy scenarios)
};
sim::RunResult FlyScenario(const Scenario& s, std::uint64_t seed, const FlyRecord& record);

// The columns of trajectory.csv (documented in docs/cli.md), and one sample's row of them.
const std::vector<std::string>& TrajectoryColumns();
void TrajectoryRow(const sim::TrajectorySample& sample, double* row);

// trajectory.csv text: header and one row per sample.
std::string TrajectoryCsv(const std::vector<sim::TrajectorySample>& samples);

// result.json of a run: its termination, final state, counters and interception figures.
nlohmann::json FlyResultJson(const Scenario& s, const sim::RunResult& r, const InterceptSummary& intercept);

// Writes DIR/trajectory.csv, DIR/scenario.resolved.yaml and DIR/result.json (and DIR/trace.csv
// when `trace` is given).
void WriteFlyOutputs(const std::string& dir, const Scenario& s, const sim::RunResult& r,
                     const std::vector<sim::TrajectorySample>& samples,
                     const InterceptSummary& intercept = {}, const PolicyTrace* trace = nullptr);

}  // namespace isim::flight
