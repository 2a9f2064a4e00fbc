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

EnvCore::EnvCore(const std::string& scenario_path) : EnvCore(scenarios::LoadScenarioFile(scenario_path)) {}

EnvCore::EnvCore(const scenarios::ScenarioFile& file) : file_(file), seed_(file.campaign.seed) {
  const auto& s = file_.scenario;
  if (!s.policy.present())
    throw InputError(s.source_path + ": key 'policy.type': the RL environment needs a policy scenario "
                     "(its policy section sets the start, the forward speed and the distance estimate)");
  if (!s.target.present)
    throw InputError(s.source_path + ": key 'target.present': the RL environment needs a target");
}

std::vector<double> EnvCore::observation_low() const {
  const auto& o = rl().observation;
  std::vector<double> v{-kInf, -kInf, 0.0, 0.0};
  if (o.box_size) v.insert(v.end(), {0.0, 0.0});
  if (o.detection_age) v.push_back(0.0);
  if (o.body_rates) v.insert(v.end(), {-kInf, -kInf, -kInf});
  return v;
}

std::vector<double> EnvCore::observation_high() const {
  const auto& o = rl().observation;
  const auto& s = file_.scenario;
  std::vector<double> v{kInf, kInf, s.policy.forward_speed_mps, kInf};
  if (o.box_size) v.insert(v.end(), {static_cast<double>(s.camera.width_px), static_cast<double>(s.camera.height_px)});
  if (o.detection_age) v.push_back(kInf);
  if (o.body_rates) v.insert(v.end(), {kInf, kInf, kInf});
  return v;
}

std::vector<double> EnvCore::action_high() const {
  const auto& a = rl().action;
  std::vector<double> v{a.max_lateral_mps, a.max_lateral_mps};
  if (a.mode == "lateral_yaw") v.push_back(a.max_yaw_rate_degps * kDegToRad);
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
  const double vx = std::clamp(action[0], -ra.max_lateral_mps, ra.max_lateral_mps);
  const double vy = std::clamp(action[1], -ra.max_lateral_mps, ra.max_lateral_mps);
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
  const double wmax = ra.max_yaw_rate_degps * kDegToRad;
  a.yaw_rate_radps = ra.mode == "lateral_yaw" ? std::clamp(action[2], -wmax, wmax)
                                              : policy::YawLaw(ra.yaw_gain_radps_per_px, o);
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
  return v;
}

void EnvCore::Observe(double* obs) const {
  const auto& ro = rl().observation;
  const int n = observation_size();
  if (!run_) {
    std::fill(obs, obs + n, 0.0);
    return;
  }
  const policy::Observation& o = run_->observation();
  int i = 0;
  obs[i++] = o.p_bar.x();
  obs[i++] = o.p_bar.y();
  obs[i++] = o.forward_speed_cmd_mps;
  obs[i++] = o.c_z_m;
  if (ro.box_size) {
    obs[i++] = o.box_size_px.x();
    obs[i++] = o.box_size_px.y();
  }
  if (ro.detection_age) obs[i++] = std::isfinite(o.target_age_s) ? o.target_age_s : 0.0;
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
  info.episode = episode_;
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
  info.episode = episode_;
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
