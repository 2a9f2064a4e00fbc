#include "isim/scenarios/intercept.hpp"

#include <cmath>
#include <filesystem>

#include "isim/sim/errors.hpp"

namespace isim::scenarios {

namespace {
constexpr double kDeg = M_PI / 180.0;

double Yaw(const Eigen::Quaterniond& q) { return sim::EulerRPY(q).z(); }
}  // namespace

std::unique_ptr<policy::Policy> MakePolicy(const Scenario& s) {
  const auto& p = s.policy;
  const std::string base = std::filesystem::path(s.source_path).parent_path().string();
  if (p.type == "paper_nn") return policy::MakePaperNnPolicy(p.paper_nn, base);
  if (p.type == "ibvs") return policy::MakeIbvsPolicy(p.ibvs);
  if (p.type == "pn") return policy::MakePnPolicy(p.pn);
  if (p.type == "pursuit") return policy::MakePursuitPolicy(p.pursuit);
  if (p.type == "plugin") return policy::MakePluginPolicy(p.plugin, base);
  if (p.type == "torchscript") return policy::MakeTorchScriptPolicy(p.torchscript, base);
  throw InputError(s.source_path + ": key 'policy.type': '" + p.type + "' is not a policy");
}

PolicyCommandSource::PolicyCommandSource(const Scenario& s, const RunWorld& world,
                                         std::unique_ptr<policy::Policy> policy,
                                         CameraObserver* camera, std::uint64_t seed)
    : s_(s), world_(world), policy_(std::move(policy)), camera_(camera), seed_(seed) {}

void PolicyCommandSource::Reset() {
  policy_->Reset(seed_);
  have_valid_ = false;
  t_last_valid_ = -1e9;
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
  o.target_valid = out.has_frame && out.detected;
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
  obs_ = Observe(ctx);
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
      *stop = sim::Termination{"policy_error", policy_->name() + " threw: " + e.what()};
      return sp;
    }
    const bool finite = a.v_G_mps.allFinite() && std::isfinite(a.yaw_rate_radps);
    if (!finite) {
      *stop = sim::Termination{"policy_error", policy_->name() + " returned a non-finite action"};
      return sp;
    }
    if (a.v_G_mps.norm() > p.max_speed_mps || std::abs(a.yaw_rate_radps) > p.max_yaw_rate_degps * kDeg) {
      *stop = sim::Termination{"policy_error",
                               policy_->name() + " exceeded the limits: |v| = " +
                                   std::to_string(a.v_G_mps.norm()) + " m/s, |yaw rate| = " +
                                   std::to_string(a.yaw_rate_radps / kDeg) + " deg/s"};
      return sp;
    }
    have_valid_ = true;
    t_last_valid_ = ctx.t_s;
    last_valid_action_ = a;
  } else if (ctx.t_s - std::max(t_last_valid_, p.start_s) > s_.termination.target_lost_s) {
    *stop = sim::Termination{"target_lost", "no detection for " +
                                                std::to_string(s_.termination.target_lost_s) + " s"};
    return sp;
  } else if (have_valid_ && ctx.t_s - t_last_valid_ <= p.lost.hold_s) {
    a = last_valid_action_;  // target lost: hold the last command for a while
  } else {
    a.v_G_mps = Eigen::Vector3d(0, 0, p.lost.search_forward_speed_mps);  // then search
    a.yaw_rate_radps = p.lost.search_yaw_rate_degps * kDeg;
  }
  act_ = a;
  // The paper's step: gimbal-frame velocity to NED with the current yaw.
  sp.v_W_mps = policy::GimbalToNed(obs_.yaw_rad, a.v_G_mps);
  sp.yaw_rate_radps = a.yaw_rate_radps;
  return sp;
}

InterceptObserver::InterceptObserver(const Scenario& s, const RunWorld& world)
    : target_(world.target),
      hit_radius_(s.target.radius_m + s.vehicle.params.collision_radius_m) {}

std::optional<sim::Termination> InterceptObserver::AfterInterval(double t0, const sim::PlantState& x0,
                                                                 double t1, const sim::PlantState& x1) {
  // Closest approach of the relative motion, linear over the interval.
  const Eigen::Vector3d r0 = x0.p_W_m - target_.Position(t0), r1 = x1.p_W_m - target_.Position(t1);
  const Eigen::Vector3d d = r1 - r0;
  const double dd = d.squaredNorm();
  const double u = dd > 0 ? std::clamp(-r0.dot(d) / dd, 0.0, 1.0) : 0.0;
  const double dist = (r0 + u * d).norm();
  if (dist < min_dist_) {
    min_dist_ = dist;
    t_min_ = t0 + u * (t1 - t0);
    speed_min_ = ((1 - u) * x0.v_W_mps + u * x1.v_W_mps).norm();
  }
  // Contact: the balloon is hit and the run ends. The closest approach of the centres is then
  // that of the straight line the vehicle is on (it would pass within the next few cm).
  if (min_dist_ <= hit_radius_) {
    const Eigen::Vector3d v = x1.v_W_mps - target_.Velocity(t1);  // relative velocity
    const double vv = v.squaredNorm();
    const double s = vv > 0 ? std::max(0.0, -r1.dot(v) / vv) : 0.0;
    const double d_line = (r1 + s * v).norm();
    if (d_line < min_dist_) {
      min_dist_ = d_line;
      t_min_ = t1 + s;
      speed_min_ = x1.v_W_mps.norm();
    }
    return sim::Termination{"hit", "contact at t=" + std::to_string(t1) + " s; closest approach " +
                                       std::to_string(min_dist_) + " m, " + std::to_string(speed_min_) + " m/s"};
  }
  // Passed: moving away from the target and 1 m beyond the closest approach.
  const Eigen::Vector3d rv = x1.v_W_mps - target_.Velocity(t1);
  if (r1.dot(rv) > 0 && std::isfinite(min_dist_) && t1 > t_min_ && r1.norm() > min_dist_ + 1.0) {
    const std::string msg = "closest approach " + std::to_string(min_dist_) + " m at t=" +
                            std::to_string(t_min_) + " s, " + std::to_string(speed_min_) + " m/s";
    return sim::Termination{"target_passed", msg};
  }
  return std::nullopt;
}

}  // namespace isim::scenarios
