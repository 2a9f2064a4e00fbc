#include "isim/flight/fly.hpp"

#include <cmath>
#include <cstdio>
#include <optional>

#include <nlohmann/json.hpp>

#include "isim/flight/intercept.hpp"
#include "isim/base/atomic_file.hpp"
#include "isim/flight/run_metrics.hpp"
#include "isim/sim/scripted_commands.hpp"

namespace isim::flight {

std::vector<sim::ScriptStep> MakeScript(const Scenario& s) {
  std::vector<sim::ScriptStep> steps;
  for (const auto& c : s.commands)
    steps.push_back({c.t_s, c.velocity_ned_mps, c.yaw_rate_degps * M_PI / 180.0});
  return steps;
}

namespace {

// The per-run figures of issue "Runs and metrics" from the policy trace, the camera track and
// the closest approach (run_metrics.hpp).
void FillMetrics(const Scenario& s, const PolicyCommandSource& cmd, const CameraObserver& cam,
                 const InterceptObserver& icpt, InterceptSummary* out) {
  const Eigen::Vector2d impact = ImpactPoint(icpt.offset_at_closest(), icpt.relative_velocity_at_closest());
  out->impact_h_m = impact.x();
  out->impact_v_m = impact.y();
  const TraceFigures f = TraceMetrics(cmd.trace(), s.policy.start_s, icpt.time_to_closest_s());
  out->image_error_at_closest = f.image_error_at_closest;
  out->convergence_time_s = f.convergence_time_s;
  out->steady_image_error = f.steady_image_error;
  out->lyapunov_violation_fraction = f.lyapunov_violation_fraction;
  long last_frame = -1;
  for (const auto& o : cam.track())
    if (o.has_frame && o.frame_index != last_frame && o.capture_time_s >= s.policy.start_s) {
      last_frame = o.frame_index;
      out->detection_dropouts += !o.detected;
    }
}

}  // namespace

sim::RunResult FlyScenario(const Scenario& s, TrajectoryRecorder* trajectory,
                           InterceptSummary* intercept, std::uint64_t seed) {
  FlyRecord rec;
  rec.trajectory = trajectory;
  rec.intercept = intercept;
  return FlyScenario(s, seed, rec);
}

sim::RunResult FlyScenario(const Scenario& s, std::uint64_t seed, const FlyRecord& rec) {
  const RunWorld world = MakeRunWorld(s, seed);
  sim::RunConfig cfg = s.MakeRunConfig();
  if (s.wind.gust.type != "none") cfg.wind_at = [&world](double t) { return world.wind.At(t); };
  std::vector<sim::RunObserver*> observers;
  std::optional<InterceptObserver> icpt;
  if (s.target.present) {
    icpt.emplace(s, world);
    observers.push_back(&*icpt);
  }
  InterceptSummary* intercept = rec.intercept;
  sim::RunResult r;
  if (s.policy.type == "none") {
    sim::ScriptedCommands commands(MakeScript(s));
    r = sim::RunClosedLoop(s.vehicle.params, s.vehicle.px4, cfg, s.MakeInitialState(), &commands,
                           observers, rec.trajectory);
  } else {
    CameraObserver camera(s, world, seed);
    PolicyCommandSource commands(s, world, MakePolicy(s), &camera, seed ^ 0x9e3779b97f4a7c15ULL);
    observers.insert(observers.begin(), &camera);
    r = sim::RunClosedLoop(s.vehicle.params, s.vehicle.px4, cfg, s.MakeInitialState(), &commands,
                           observers, rec.trajectory);
    if (intercept && icpt) FillMetrics(s, commands, camera, *icpt, intercept);
    if (rec.policy_trace) *rec.policy_trace = commands.trace();
    if (rec.camera_track) *rec.camera_track = camera.track();
  }
  if (intercept && icpt) {
    intercept->measured = true;
    intercept->miss_distance_m = icpt->miss_distance_m();
    intercept->time_to_closest_s = icpt->time_to_closest_s();
    intercept->speed_at_closest_mps = icpt->speed_at_closest_mps();
    intercept->hit = icpt->hit();
    intercept->hit_radius_m = icpt->hit_radius_m();
    intercept->peak_lateral_accel_mps2 = icpt->peak_lateral_accel_mps2();
  }
  return r;
}

std::string TrajectoryCsv(const std::vector<sim::TrajectorySample>& samples) {
  std::string out =
      "t_s,p_n_m,p_e_m,p_d_m,v_n_mps,v_e_mps,v_d_mps,roll_rad,pitch_rad,yaw_rad,"
      "p_radps,q_radps,r_radps,vsp_n_mps,vsp_e_mps,vsp_d_mps,yaw_rate_sp_radps,"
      "u0,u1,u2,u3,thrust_sp,landed\n";
  char buf[64];
  auto num = [&](double v, bool last = false) {
    std::snprintf(buf, sizeof buf, "%.10g%c", v, last ? '\n' : ',');
    out += buf;
  };
  for (const auto& s : samples) {
    num(s.t_s);
    for (int i = 0; i < 3; ++i) num(s.state.p_W_m[i]);
    for (int i = 0; i < 3; ++i) num(s.state.v_W_mps[i]);
    for (int i = 0; i < 3; ++i) num(s.rpy_rad[i]);
    for (int i = 0; i < 3; ++i) num(s.state.w_B_radps[i]);
    for (int i = 0; i < 3; ++i) num(s.setpoint.v_W_mps[i]);
    num(s.setpoint.yaw_rate_radps);
    for (int i = 0; i < 4; ++i) num(s.u[i]);
    num(s.thrust_sp);
    num(s.landed ? 1.0 : 0.0, true);
  }
  return out;
}

void WriteFlyOutputs(const std::string& dir, const Scenario& s, const sim::RunResult& r,
                     const std::vector<sim::TrajectorySample>& samples,
                     const InterceptSummary& intercept, const PolicyTrace* trace) {
  EnsureDirectory(dir);
  WriteFileAtomic(dir + "/scenario.resolved.yaml", ResolvedScenarioYaml(s));
  WriteFileAtomic(dir + "/trajectory.csv", TrajectoryCsv(samples));
  if (trace) WriteFileAtomic(dir + "/trace.csv", PolicyTraceCsv(*trace));
  nlohmann::json j;
  j["scenario"] = s.name;
  j["termination"] = r.termination;
  j["message"] = r.message;
  j["t_end_s"] = r.t_end_s;
  j["max_tilt_deg"] = r.max_tilt_rad * 180.0 / M_PI;
  j["final_position_ned_m"] = {r.final_state.p_W_m.x(), r.final_state.p_W_m.y(), r.final_state.p_W_m.z()};
  j["final_velocity_ned_mps"] = {r.final_state.v_W_mps.x(), r.final_state.v_W_mps.y(), r.final_state.v_W_mps.z()};
  j["rate_ticks"] = r.rate_ticks;
  j["integrator_steps"] = r.integrator_steps;
  j["rhs_evaluations"] = r.rhs_evaluations;
  if (intercept.measured) {
    j["hit"] = intercept.hit;
    j["miss_distance_m"] = intercept.miss_distance_m;
    j["time_to_closest_s"] = intercept.time_to_closest_s;
    j["speed_at_closest_mps"] = intercept.speed_at_closest_mps;
    auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
    j["impact_point_m"] = {num(intercept.impact_h_m), num(intercept.impact_v_m)};
    j["image_error_at_closest"] = num(intercept.image_error_at_closest);
    j["convergence_time_s"] = num(intercept.convergence_time_s);
    j["steady_image_error"] = num(intercept.steady_image_error);
    j["lyapunov_violation_fraction"] = num(intercept.lyapunov_violation_fraction);
    j["peak_lateral_accel_mps2"] = intercept.peak_lateral_accel_mps2;
    j["detection_dropouts"] = intercept.detection_dropouts;
  }
  WriteFileAtomic(dir + "/result.json", j.dump(2) + "\n");
}

}  // namespace isim::flight
