#include "isim/flight/policy_command_source.hpp"

#include <cmath>

#include "isim/base/units.hpp"

namespace isim::flight {

namespace {

double Yaw(const Eigen::Quaterniond& q) { return sim::EulerRPY(q).z(); }
}  // namespace

PolicyCommandSource::PolicyCommandSource(const Scenario& s, const RunWorld& world,
                                         std::unique_ptr<policy::Policy> policy,
                                         CameraObserver* camera, std::uint64_t seed)
    : s_(s), world_(world), policy_(std::move(policy)), camera_(camera), seed_(seed) {}

void PolicyCommandSource::Reset() {
  policy_->Reset(seed_);
  trace_.clear();
  have_valid_ = false;
  t_last_valid_ = -1e9;
  observed_tick_ = -1;
}

bool PolicyCommandSource::PauseBeforeCommand(const sim::TickContext& ctx) {
  if (!pause_for_agent_) return false;
  obs_ = Observe(ctx);
  observed_tick_ = ctx.tick;
  return ctx.t_s >= s_.policy.start_s && obs_.target_valid;
}

double PolicyCommandSource::ForwardSpeed(double t) const {
  const auto& p = s_.policy;
  const double tr = t - p.start_s;
  if (tr < 0) return 0.0;
  if (p.ramp_s <= 0) return p.forward_speed_mps;
  return p.forward_speed_mps * std::min(1.0, tr / p.ramp_s);
}

policy::Observation PolicyCommandSource::Observe(const sim::TickContext& ctx) {
  const sim::PlantState& x = *ctx.truth;
  const render::SensorOutput out = camera_->sensor().Latest(ctx.t_s);
  policy::Observation o;
  o.t_s = ctx.t_s;
  obs_p_W_m_ = x.p_W_m;
  o.target_valid = out.has_frame && out.detected;
  obs_coasted_ = o.target_valid && out.coasted;
  o.target_age_s = out.has_frame ? ctx.t_s - out.capture_time_s : std::numeric_limits<double>::infinity();
  o.p_bar = out.p_bar_g;
  o.p_px = out.p_g_px;
  o.box_size_px = Eigen::Vector2d(out.strapdown.bbox_px[2] - out.strapdown.bbox_px[0],
                                  out.strapdown.bbox_px[3] - out.strapdown.bbox_px[1]);
  o.focal_px = s_.camera.focal_px;
  o.q_WB = x.q_WB.normalized();
  o.yaw_rad = Yaw(o.q_WB);
  o.v_W_mps = x.v_W_mps;
  o.v_G_mps = policy::NedToGimbal(o.yaw_rad, x.v_W_mps);
  o.w_B_radps = x.w_B_radps;
  o.forward_speed_cmd_mps = ForwardSpeed(ctx.t_s);
  // The distance estimate the onboard computer is configured to have.
  const auto& d = s_.policy.distance;
  if (d.source == "fixed") {
    o.c_z_m = d.fixed_m;
    o.c_z_source = policy::DistanceSource::kFixed;
  } else if (d.source == "true") {
    o.c_z_m = policy::NedToGimbal(o.yaw_rad, world_.target.Position(ctx.t_s) - x.p_W_m).z();
    o.c_z_source = policy::DistanceSource::kTrue;
  } else {
    const double w = std::max(o.box_size_px.x(), o.box_size_px.y());
    o.c_z_m = o.target_valid && w > 0 ? o.focal_px * 2.0 * d.target_radius_m / w
                                      : std::numeric_limits<double>::quiet_NaN();
    o.c_z_source = policy::DistanceSource::kBoxSize;
  }
  return o;
}

control::OffboardSetpoint PolicyCommandSource::Command(const sim::TickContext& ctx,
                                                      std::optional<sim::Termination>* stop) {
  if (observed_tick_ != ctx.tick) obs_ = Observe(ctx);  // else observed before the pause
  observed_tick_ = -1;
  const auto& p = s_.policy;
  control::OffboardSetpoint sp;
  sp.v_W_mps.setZero();
  sp.yaw_rate_radps = 0.0;
  if (ctx.t_s < p.start_s) return sp;  // hover before the interception starts

  policy::Action a;
  if (obs_.target_valid) {
    try {
      a = policy_->Act(obs_);
    } catch (const std::exception& e) {
      *stop = sim::Termination{sim::TerminationReason::kPolicyError, policy_->name() + " threw: " + e.what()};
      return sp;
    }
    const bool finite = a.v_G_mps.allFinite() && std::isfinite(a.yaw_rate_radps);
    if (!finite) {
      *stop = sim::Termination{sim::TerminationReason::kPolicyError, policy_->name() + " returned a non-finite action"};
      return sp;
    }
    if (a.v_G_mps.norm() > p.max_speed_mps || std::abs(a.yaw_rate_radps) > p.max_yaw_rate_degps * kDegToRad) {
      *stop = sim::Termination{sim::TerminationReason::kPolicyError,
                               policy_->name() + " exceeded the limits: |v| = " +
                                   std::to_string(a.v_G_mps.norm()) + " m/s, |yaw rate| = " +
                                   std::to_string(a.yaw_rate_radps / kDegToRad) + " deg/s"};
      return sp;
    }
    have_valid_ = true;
    t_last_valid_ = ctx.t_s;
    last_valid_action_ = a;
  } else if (ctx.t_s - std::max(t_last_valid_, p.start_s) > s_.termination.target_lost_s) {
    *stop = sim::Termination{sim::TerminationReason::kTargetLost, "no detection for " +
                                                std::to_string(s_.termination.target_lost_s) + " s"};
    return sp;
  } else if (have_valid_ && ctx.t_s - t_last_valid_ <= p.lost.hold_s) {
    a = last_valid_action_;  // target lost: hold the last command for a while
  } else {
    a.v_G_mps = Eigen::Vector3d(0, 0, p.lost.search_forward_speed_mps);  // then search
    a.yaw_rate_radps = p.lost.search_yaw_rate_degps * kDegToRad;
  }
  act_ = a;
  const Eigen::Vector3d target_W = world_.target.Position(ctx.t_s);
  trace_.push_back({obs_, a, policy::NedToGimbal(obs_.yaw_rad, target_W - ctx.truth->p_W_m).z(),
                    ctx.truth->p_W_m, target_W, obs_coasted_});
  // The paper's step: gimbal-frame velocity to NED with the current yaw.
  sp.v_W_mps = policy::GimbalToNed(obs_.yaw_rad, a.v_G_mps);
  sp.yaw_rate_radps = a.yaw_rate_radps;
  return sp;
}

}  // namespace isim::flight
