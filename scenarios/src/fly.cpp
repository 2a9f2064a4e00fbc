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

sim::RunResult FlyScenario(const Scenario& s, TrajectoryRecorder* trajectory,
                           InterceptSummary* intercept, std::uint64_t seed) {
  const RunWorld world = MakeRunWorld(s, seed);
  sim::RunConfig cfg = s.MakeRunConfig();
  if (s.wind.gust.type != "none") cfg.wind_at = [&world](double t) { return world.wind.At(t); };
  std::vector<sim::RunObserver*> observers;
  std::optional<InterceptObserver> icpt;
  if (s.target.present) {
    icpt.emplace(s, world);
    observers.push_back(&*icpt);
  }
  sim::RunResult r;
  if (s.policy.type == "none") {
    sim::ScriptedCommands commands(MakeScript(s));
    r = sim::RunClosedLoop(s.vehicle.params, s.vehicle.px4, cfg, s.MakeInitialState(), &commands,
                           observers, trajectory);
  } else {
    CameraObserver camera(s, world, seed);
    PolicyCommandSource commands(s, world, MakePolicy(s), &camera, seed ^ 0x9e3779b97f4a7c15ULL);
    observers.insert(observers.begin(), &camera);
    r = sim::RunClosedLoop(s.vehicle.params, s.vehicle.px4, cfg, s.MakeInitialState(), &commands,
                           observers, trajectory);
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
                     const InterceptSummary& intercept) {
  EnsureDirectory(dir);
  WriteFileAtomic(dir + "/scenario.resolved.yaml", ResolvedScenarioYaml(s));
  WriteFileAtomic(dir + "/trajectory.csv", TrajectoryCsv(samples));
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
  }
  WriteFileAtomic(dir + "/result.json", j.dump(2) + "\n");
}

}  // namespace isim::scenarios
