#include "env_core.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "isim/base/errors.hpp"
#include "isim/base/random.hpp"
#include "isim/base/units.hpp"
#include "isim/policy/builtin.hpp"
#include "isim/render/image_kinematics.hpp"

namespace isim::python {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

EnvCore::EnvCore(const std::string& scenario_path, std::optional<bool> action_normalized)
    : EnvCore(scenarios::LoadScenarioFile(scenario_path), action_normalized) {}

EnvCore::EnvCore(const scenarios::ScenarioFile& file, std::optional<bool> action_normalized)
    : file_(file), seed_(file.campaign.seed) {
  const auto& s = file_.scenario;
  if (!s.policy.present())
    throw InputError(s.source_path + ": key 'policy.type': the RL environment needs a policy scenario "
                     "(its policy section sets the start, the forward speed and the distance estimate)");
  if (!s.target.present)
    throw InputError(s.source_path + ": key 'target.present': the RL environment needs a target");
  if (action_normalized) file_.scenario.rl.action.normalized = *action_normalized;
}

// The observation's bounds (rl_config.hpp has the derivations): finite where the loop bounds
// the value, infinite where nothing does.
std::vector<double> EnvCore::observation_low() const {
  const auto& o = rl().observation;
  const auto& d = file_.scenario.policy.distance;
  const double cz_low = d.source == "fixed" ? d.fixed_m : d.source == "true" ? -kInf : 0.0;
  std::vector<double> v{-kInf, -kInf, 0.0, cz_low};
  if (o.box_size) v.insert(v.end(), {0.0, 0.0});
  if (o.detection_age) v.push_back(0.0);
  if (o.body_rates) v.insert(v.end(), {-kInf, -kInf, -kInf});
  return v;
}

double EnvCore::c_z_high() const {
  const auto& s = file_.scenario;
  const auto& d = s.policy.distance;
  if (d.source == "fixed") return d.fixed_m;
  if (d.source == "true") return kInf;
  // box_size: c_z = f·2r/max(w, h). The oracle reports a target only when its image's minor
  // diameter is >= min_diameter_px, and a box's width is >= that diameter (its pixel noise
  // moves both corners alike), so max(w, h) >= min_diameter_px; 1e-9 covers the rounding of
  // the box's corner differences. A rendered image's detector gives no such minimum.
  if (s.sensor.source == "oracle" && s.sensor.oracle.min_diameter_px > 0)
    return s.camera.focal_px * 2.0 * d.target_radius_m / s.sensor.oracle.min_diameter_px * (1.0 + 1e-9);
  return kInf;
}

std::vector<double> EnvCore::observation_high() const {
  const auto& o = rl().observation;
  const auto& s = file_.scenario;
  std::vector<double> v{kInf, kInf, s.policy.forward_speed_mps, c_z_high()};
  if (o.box_size) v.insert(v.end(), {static_cast<double>(s.camera.width_px), static_cast<double>(s.camera.height_px)});
  if (o.detection_age) v.push_back(s.duration_s);
  if (o.body_rates) v.insert(v.end(), {kInf, kInf, kInf});
  return v;
}

std::vector<double> EnvCore::action_scale() const {
  const auto& a = rl().action;
  std::vector<double> v{a.max_lateral_mps, a.max_lateral_mps};
  if (a.mode == "lateral_yaw") v.push_back(a.max_yaw_rate_degps * kDegToRad);
  return v;
}

std::vector<double> EnvCore::action_high() const {
  std::vector<double> v = action_scale();
  if (rl().action.normalized) std::fill(v.begin(), v.end(), 1.0);
  return v;
}

std::vector<double> EnvCore::action_low() const {
  std::vector<double> v = action_high();
  for (double& x : v) x = -x;
  return v;
}

policy::Action EnvCore::MapAction(const double* action) const {
  const auto& ra = rl().action;
  const int n = ra.size();
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(action[i]))
      throw std::invalid_argument("action[" + std::to_string(i) + "] is " + std::to_string(action[i]) +
                                  ": actions must be finite");
  const policy::Observation& o = run_->observation();
  const double wmax = ra.max_yaw_rate_degps * kDegToRad;
  // The one place an agent action becomes the physical command: clipped to the action space,
  // then (normalised) scaled linearly to the physical half-ranges.
  double vx, vy;
  if (ra.normalized) {
    vx = std::clamp(action[0], -1.0, 1.0) * ra.max_lateral_mps;
    vy = std::clamp(action[1], -1.0, 1.0) * ra.max_lateral_mps;
  } else {
    vx = std::clamp(action[0], -ra.max_lateral_mps, ra.max_lateral_mps);
    vy = std::clamp(action[1], -ra.max_lateral_mps, ra.max_lateral_mps);
  }
  policy::Action a;
  a.v_G_mps = Eigen::Vector3d(vx, vy, o.forward_speed_cmd_mps);
  // Within the scenario's speed limit (policy.max_speed_mps): the lateral part is scaled down.
  const double vmax = file_.scenario.policy.max_speed_mps, vz = o.forward_speed_cmd_mps;
  const double lat = std::hypot(vx, vy);
  if (a.v_G_mps.norm() > vmax && vmax > vz && lat > 0) {
    const double k = std::sqrt(vmax * vmax - vz * vz) / lat;
    a.v_G_mps.x() *= k;
    a.v_G_mps.y() *= k;
  }
  if (ra.mode == "lateral_yaw")
    a.yaw_rate_radps = ra.normalized ? std::clamp(action[2], -1.0, 1.0) * wmax : std::clamp(action[2], -wmax, wmax);
  else
    a.yaw_rate_radps = policy::YawLaw(ra.yaw_gain_radps_per_px, o);
  return a;
}

std::vector<double> EnvCore::ScenarioPolicyAction() {
  if (!run_ || done_ || run_->ended()) throw std::logic_error("policy_action() needs a running episode");
  if (!scenario_policy_) {
    scenario_policy_ = flight::MakePolicy(episode_scenario_);
    scenario_policy_->Reset(flight::PolicySeed(run_seed_));
  }
  const policy::Action a = scenario_policy_->Act(run_->observation());
  std::vector<double> v{a.v_G_mps.x(), a.v_G_mps.y()};
  if (rl().action.mode == "lateral_yaw") v.push_back(a.yaw_rate_radps);
  if (rl().action.normalized) {
    const std::vector<double> scale = action_scale();
    for (std::size_t k = 0; k < v.size(); ++k) v[k] /= scale[k];
  }
  return v;
}

void EnvCore::ScenarioPolicyActionOrZeros(double* out) {
  const int A = action_size();
  if (!run_ || done_ || run_->ended()) {
    std::fill(out, out + A, 0.0);
    return;
  }
  const std::vector<double> a = ScenarioPolicyAction();
  std::copy(a.begin(), a.end(), out);
}

void EnvCore::Observe(double* obs) const {
  const auto& ro = rl().observation;
  const int n = observation_size();
  if (!run_) {  // the run could not start: zeros, moved into the bounds (c_z fixed: its value)
    const std::vector<double> lo = observation_low(), hi = observation_high();
    for (int k = 0; k < n; ++k) obs[k] = std::clamp(0.0, lo[k], hi[k]);
    return;
  }
  const policy::Observation& o = run_->observation();
  const auto& cam = file_.scenario.camera;
  int i = 0;
  obs[i++] = o.p_bar.x();
  obs[i++] = o.p_bar.y();
  obs[i++] = o.forward_speed_cmd_mps;
  // box_size without a detection (only in an episode's last observation, after the target was
  // lost) has no estimate: 0, as the detection age of no frame is.
  obs[i++] = std::isnan(o.c_z_m) ? 0.0 : o.c_z_m;
  if (ro.box_size) {  // as much of the box as an image shows: the oracle's can be larger up close
    obs[i++] = std::clamp(o.box_size_px.x(), 0.0, static_cast<double>(cam.width_px));
    obs[i++] = std::clamp(o.box_size_px.y(), 0.0, static_cast<double>(cam.height_px));
  }
  // No frame yet: 0. A frame captured at this tick: the tick's clock (k·dt) and the camera's
  // (capture + 1/rate, summed) differ by rounding, by ~1e-16 s either way: not below 0.
  if (ro.detection_age) obs[i++] = std::isfinite(o.target_age_s) ? std::max(0.0, o.target_age_s) : 0.0;
  if (ro.body_rates)
    for (int k = 0; k < 3; ++k) obs[i++] = o.w_B_radps[k];
}

StepInfo EnvCore::Reset(std::optional<std::uint64_t> seed, double* obs) {
  if (seed) {
    seed_ = *seed;
    episode_ = -1;
  }
  ++episode_;
  const scenarios::CampaignSpec& base_c = file_.campaign;
  const int total = base_c.total_runs();
  const int pass = episode_ / total;
  scenarios::CampaignSpec c = base_c;
  c.seed = pass == 0 ? seed_ : DeriveSeed(seed_, static_cast<std::uint64_t>(pass));
  const scenarios::RunSpec spec = scenarios::PlanRun(c, episode_ % total);
  run_index_ = spec.index;
  run_seed_ = spec.seed;
  cell_ = spec.cell;
  run_.reset();
  scenario_policy_.reset();
  done_ = false;
  StepInfo info;
  info.episode_index = episode_;
  info.run_index = run_index_;
  info.run_seed = run_seed_;
  info.cell = cell_;
  try {
    episode_scenario_ = scenarios::ScenarioForRun(file_.scenario, c, spec);
    run_ = std::make_unique<flight::AgentRun>(episode_scenario_, run_seed_);
  } catch (const std::exception& e) {
    // As a campaign records it: the episode is over before it began (the first step says so).
    run_.reset();
    info.termination = sim::TerminationReason::kRunError;
    info.message = e.what();
  }
  Observe(obs);
  if (run_) {
    info.t_s = run_->observation().t_s;
    const double so_far = run_->closest_approach_m();  // the hover before the first agent tick
    if (std::isfinite(so_far)) info.miss_distance_m = so_far;
    if (run_->ended()) FillEnd(&info);
  }
  return info;
}

void EnvCore::FillEnd(StepInfo* info) const {
  if (!run_) {
    info->termination = sim::TerminationReason::kRunError;
    info->truncated = true;
    return;
  }
  const sim::RunResult& r = run_->result();
  const flight::InterceptSummary s = run_->Summary();
  info->termination = r.termination;
  info->message = r.message;
  info->t_s = r.t_end_s;
  info->miss_distance_m = s.miss_distance_m;
  info->hit = s.hit;
  info->terminated = !sim::IsTruncation(r.termination);
  info->truncated = !info->terminated;
  const auto& rw = rl().reward;
  if (info->terminated) info->reward += (s.hit ? rw.hit_bonus : 0.0) - rw.miss_penalty_per_m * s.miss_distance_m;
}

StepInfo EnvCore::Step(const double* action, double* obs) {
  if (done_ || episode_ < 0) throw std::logic_error("step() on an episode that has ended: call reset() first");
  StepInfo info;
  info.episode_index = episode_;
  info.run_index = run_index_;
  info.run_seed = run_seed_;
  info.cell = cell_;
  if (!run_ || run_->ended()) {  // over before the first agent tick (see Reset)
    done_ = true;
    info.termination = sim::TerminationReason::kRunError;
    FillEnd(&info);
    if (!run_) info.message = "the episode's run could not start (see reset()'s info)";
    Observe(obs);
    return info;
  }
  const auto& rw = rl().reward;
  const policy::Observation o = run_->observation();
  const policy::Action a = MapAction(action);
  if (rw.lyapunov_penalty > 0) {
    const double D = render::LyapunovDerivative(o.p_bar, a.v_G_mps, a.yaw_rate_radps, run_->true_depth_m());
    if (D + rw.lyapunov_eta * rw.lyapunov_w_gain * o.p_bar.squaredNorm() > 0) info.reward -= rw.lyapunov_penalty;
  }
  run_->Act(a);
  Observe(obs);
  if (run_->ended()) {
    done_ = true;
    FillEnd(&info);
  } else {
    info.t_s = run_->observation().t_s;
    info.reward -= rw.image_error_weight * run_->observation().p_bar.squaredNorm();
    info.miss_distance_m = run_->closest_approach_m();
  }
  return info;
}

}  // namespace isim::python
