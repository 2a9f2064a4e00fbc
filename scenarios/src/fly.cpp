#include "isim/scenarios/fly.hpp"

#include <cmath>
#include <cstdio>
#include <optional>

#include <nlohmann/json.hpp>

#include "isim/scenarios/intercept.hpp"
#include "isim/scenarios/output.hpp"
#include "isim/sim/scripted_commands.hpp"

namespace isim::scenarios {

std::vector<sim::ScriptStep> MakeScript(const Scenario& s) {
  std::vector<sim::ScriptStep> steps;
  for (const auto& c : s.commands)
    steps.push_back({c.t_s, c.velocity_ned_mps, c.yaw_rate_degps * M_PI / 180.0});
  return steps;
}

namespace {

// Convergence is judged while the target is at least this deep: closer in, p̄ = offset / depth
// grows for any finite miss, however good the run.
constexpr double kConvergenceMinDepth_m = 3.0;

// The per-run figures of issue "Runs and metrics" from the policy trace, the camera track and
// the closest approach.
void FillMetrics(const Scenario& s, const PolicyCommandSource& cmd, const CameraObserver& cam,
                 const InterceptObserver& icpt, InterceptSummary* out) {
  // Impact point in the target plane (normal: the relative velocity at closest approach).
  const Eigen::Vector3d n = icpt.relative_velocity_at_closest().normalized();
  Eigen::Vector3d e_h = Eigen::Vector3d::UnitZ().cross(n);
  e_h = e_h.norm() > 1e-9 ? e_h.normalized() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d e_v = n.cross(e_h);
  out->impact_h_m = icpt.offset_at_closest().dot(e_h);
  out->impact_v_m = icpt.offset_at_closest().dot(e_v);

  const auto& tr = cmd.trace();
  const double t_cpa = icpt.time_to_closest_s();
  double conv_t = std::nan("");
  int d_pos = 0, d_n = 0;
  double last_err = std::nan("");
  for (std::size_t i = 0; i < tr.size(); ++i) {
    const auto& e = tr[i];
    if (e.obs.t_s > t_cpa) break;
    if (!e.obs.target_valid) continue;
    const double err = e.obs.p_bar.norm();
    last_err = err;
    if (e.c_z_true_m >= kConvergenceMinDepth_m) {
      if (err >= 0.05) conv_t = std::nan("");
      else if (std::isnan(conv_t)) conv_t = e.obs.t_s;
    }
    const double c = e.c_z_true_m;
    if (c > 0) {
      const double px = e.obs.p_bar.x(), py = e.obs.p_bar.y();
      const double vx = e.act.v_G_mps.x(), vy = e.act.v_G_mps.y(), vz = e.act.v_G_mps.z(),
                   w = e.act.yaw_rate_radps;
      const double D = px * (-vx / c + vz * px / c - (1 + px * px) * w) +
                       py * (-vy / c + vz * py / c - px * py * w);
      d_pos += D > 0;
      ++d_n;
    }
  }
  out->image_error_at_closest = last_err;
  if (!std::isnan(conv_t)) {
    out->convergence_time_s = conv_t - s.policy.start_s;
    double sum = 0;
    int k = 0;
    for (const auto& e : tr)
      if (e.obs.target_valid && e.obs.t_s >= conv_t && e.obs.t_s <= t_cpa && e.c_z_true_m >= kConvergenceMinDepth_m)
        sum += e.obs.p_bar.norm(), ++k;
    out->steady_image_error = k ? sum / k : std::nan("");
  }
  out->lyapunov_violation_fraction = d_n ? static_cast<double>(d_pos) / d_n : std::nan("");
  for (std::size_t i = 1; i < tr.size(); ++i) {
    const double dt = tr[i].obs.t_s - tr[i - 1].obs.t_s;
    if (dt <= 0) continue;
    const Eigen::Vector3d a = (tr[i].obs.v_W_mps - tr[i - 1].obs.v_W_mps) / dt;
    const Eigen::Vector3d v = tr[i].obs.v_W_mps;
    const Eigen::Vector3d lat = v.norm() > 0.5 ? a - a.dot(v.normalized()) * v.normalized() : a;
    out->peak_lateral_accel_mps2 = std::max(out->peak_lateral_accel_mps2, lat.norm());
  }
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
    j["impact_point_m"] = {intercept.impact_h_m, intercept.impact_v_m};
    auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
    j["image_error_at_closest"] = num(intercept.image_error_at_closest);
    j["convergence_time_s"] = num(intercept.convergence_time_s);
    j["steady_image_error"] = num(intercept.steady_image_error);
    j["lyapunov_violation_fraction"] = num(intercept.lyapunov_violation_fraction);
    j["peak_lateral_accel_mps2"] = intercept.peak_lateral_accel_mps2;
    j["detection_dropouts"] = intercept.detection_dropouts;
  }
  WriteFileAtomic(dir + "/result.json", j.dump(2) + "\n");
}

}  // namespace isim::scenarios
