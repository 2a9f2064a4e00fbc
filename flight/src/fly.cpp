#include "isim/flight/fly.hpp"

#include <cmath>
#include <cstdio>
#include <optional>

#include <nlohmann/json.hpp>

#include "isim/flight/intercept_observer.hpp"
#include "isim/flight/policy_run.hpp"
#include "isim/base/atomic_file.hpp"
#include "isim/base/json_archive.hpp"
#include "isim/sim/scripted_commands.hpp"

namespace isim::flight {

std::vector<sim::ScriptStep> MakeScript(const Scenario& s) {
  std::vector<sim::ScriptStep> steps;
  for (const auto& c : s.commands)
    steps.push_back({c.t_s, c.velocity_ned_mps, c.yaw_rate_degps * M_PI / 180.0});
  return steps;
}

sim::RunResult FlyScenario(const Scenario& s, TrajectoryRecorder* trajectory,
                           InterceptSummary* intercept, std::uint64_t seed) {
  FlyRecord rec;
  rec.trajectory = trajectory;
  rec.intercept = intercept;
  return FlyScenario(s, seed, rec);
}

sim::RunResult FlyScenario(const Scenario& s, std::uint64_t seed, const FlyRecord& rec) {
  if (s.policy.present()) {
    PolicyRun run(s, seed, nullptr, rec.trajectory);
    while (run.loop().Resume()) {
    }
    if (rec.intercept) run.FillSummary(rec.intercept);
    if (rec.policy_trace) *rec.policy_trace = run.commands().trace();
    if (rec.camera_track) *rec.camera_track = run.camera().track();
    return run.loop().result();
  }
  // Scripted commands.
  const RunWorld world = MakeRunWorld(s, seed);
  sim::RunConfig cfg = s.MakeRunConfig();
  if (s.wind.gust.type != "none") cfg.wind_at = [&world](double t) { return world.wind.At(t); };
  std::vector<sim::RunObserver*> observers;
  std::optional<InterceptObserver> icpt;
  if (s.target.present) {
    icpt.emplace(s, world);
    observers.push_back(&*icpt);
  }
  sim::ScriptedCommands commands(MakeScript(s));
  const sim::RunResult r = sim::RunClosedLoop(s.vehicle.params, s.vehicle.px4, cfg, s.MakeInitialState(),
                                              &commands, observers, rec.trajectory);
  if (rec.intercept && icpt) {
    rec.intercept->measured = true;
    rec.intercept->miss_distance_m = icpt->miss_distance_m();
    rec.intercept->time_to_closest_s = icpt->time_to_closest_s();
    rec.intercept->speed_at_closest_mps = icpt->speed_at_closest_mps();
    rec.intercept->hit = icpt->hit();
    rec.intercept->hit_radius_m = icpt->hit_radius_m();
    rec.intercept->peak_lateral_accel_mps2 = icpt->peak_lateral_accel_mps2();
  }
  return r;
}

const std::vector<std::string>& TrajectoryColumns() {
  static const std::vector<std::string> columns = {
      "t_s",       "p_n_m",     "p_e_m",     "p_d_m",      "v_n_mps",   "v_e_mps",
      "v_d_mps",   "roll_rad",  "pitch_rad", "yaw_rad",    "p_radps",   "q_radps",
      "r_radps",   "vsp_n_mps", "vsp_e_mps", "vsp_d_mps",  "yaw_rate_sp_radps",
      "u0",        "u1",        "u2",        "u3",         "thrust_sp", "landed"};
  return columns;
}

void TrajectoryRow(const sim::TrajectorySample& s, double* row) {
  int i = 0;
  row[i++] = s.t_s;
  for (int k = 0; k < 3; ++k) row[i++] = s.state.p_W_m[k];
  for (int k = 0; k < 3; ++k) row[i++] = s.state.v_W_mps[k];
  for (int k = 0; k < 3; ++k) row[i++] = s.rpy_rad[k];
  for (int k = 0; k < 3; ++k) row[i++] = s.state.w_B_radps[k];
  for (int k = 0; k < 3; ++k) row[i++] = s.setpoint.v_W_mps[k];
  row[i++] = s.setpoint.yaw_rate_radps;
  for (int k = 0; k < 4; ++k) row[i++] = s.u[k];
  row[i++] = s.thrust_sp;
  row[i++] = s.landed ? 1.0 : 0.0;
}

std::string TrajectoryCsv(const std::vector<sim::TrajectorySample>& samples) {
  const std::vector<std::string>& cols = TrajectoryColumns();
  std::string out;
  for (std::size_t i = 0; i < cols.size(); ++i) out += cols[i] + (i + 1 < cols.size() ? "," : "\n");
  std::vector<double> row(cols.size());
  char buf[64];
  for (const auto& s : samples) {
    TrajectoryRow(s, row.data());
    for (std::size_t i = 0; i < row.size(); ++i) {
      std::snprintf(buf, sizeof buf, "%.10g%c", row[i], i + 1 < row.size() ? ',' : '\n');
      out += buf;
    }
  }
  return out;
}

nlohmann::json FlyResultJson(const Scenario& s, const sim::RunResult& r, const InterceptSummary& intercept) {
  nlohmann::json j = JsonWriter::WriteStruct(r);
  j["scenario"] = s.name;
  if (intercept.measured) j.update(JsonWriter::WriteStruct(intercept));
  return j;
}

void WriteFlyOutputs(const std::string& dir, const Scenario& s, const sim::RunResult& r,
                     const std::vector<sim::TrajectorySample>& samples,
                     const InterceptSummary& intercept, const PolicyTrace* trace) {
  EnsureDirectory(dir);
  WriteFileAtomic(dir + "/scenario.resolved.yaml", ResolvedScenarioYaml(s));
  WriteFileAtomic(dir + "/trajectory.csv", TrajectoryCsv(samples));
  if (trace) WriteFileAtomic(dir + "/trace.csv", PolicyTraceCsv(*trace, s.sensor.tracker.enabled));
  WriteFileAtomic(dir + "/result.json", FlyResultJson(s, r, intercept).dump(2) + "\n");
}

}  // namespace isim::flight
