#include "isim/flight/intercept.hpp"

#include <cmath>
#include <filesystem>

#include "isim/base/errors.hpp"
#include "isim/base/units.hpp"

namespace isim::flight {

namespace {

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
      *stop = sim::Termination{"policy_error", policy_->name() + " threw: " + e.what()};
      return sp;
    }
    const bool finite = a.v_G_mps.allFinite() && std::isfinite(a.yaw_rate_radps);
    if (!finite) {
      *stop = sim::Termination{"policy_error", policy_->name() + " returned a non-finite action"};
      return sp;
    }
    if (a.v_G_mps.norm() > p.max_speed_mps || std::abs(a.yaw_rate_radps) > p.max_yaw_rate_degps * kDegToRad) {
      *stop = sim::Termination{"policy_error",
                               policy_->name() + " exceeded the limits: |v| = " +
                                   std::to_string(a.v_G_mps.norm()) + " m/s, |yaw rate| = " +
                                   std::to_string(a.yaw_rate_radps / kDegToRad) + " deg/s"};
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
    a.yaw_rate_radps = p.lost.search_yaw_rate_degps * kDegToRad;
  }
  act_ = a;
  const Eigen::Vector3d target_W = world_.target.Position(ctx.t_s);
  trace_.push_back({obs_, a, policy::NedToGimbal(obs_.yaw_rad, target_W - ctx.truth->p_W_m).z(),
                    ctx.truth->p_W_m, target_W});
  // The paper's step: gimbal-frame velocity to NED with the current yaw.
  sp.v_W_mps = policy::GimbalToNed(obs_.yaw_rad, a.v_G_mps);
  sp.yaw_rate_radps = a.yaw_rate_radps;
  return sp;
}

InterceptObserver::InterceptObserver(const Scenario& s, const RunWorld& world)
    : target_(world.target),
      hit_radius_(s.target.radius_m + s.vehicle.params.collision_radius_m),
      collision_(s.vehicle.params.collision_radius_m) {
  collision_.SetTarget(s.target.radius_m);
  // The scene's objects are solid: the shapes the renderer draws (render/scene.hpp).
  const auto& ds = s.scene.distractors;
  for (std::size_t i = 0; i < ds.size(); ++i) {
    const auto& d = ds[i];
    const std::string name = "scene.distractors[" + std::to_string(i) + "] (" + d.kind + ")";
    const Eigen::Vector3d up(0, 0, -1);
    if (d.kind == "pole") {
      collision_.AddCylinder(name, d.base_W_m, d.radius_m, d.height_m);
    } else if (d.kind == "tree") {
      collision_.AddCylinder(name, d.base_W_m, d.radius_m, 0.3 * d.height_m);
      collision_.AddCone(name, d.base_W_m + 0.3 * d.height_m * up, d.canopy_radius_m, 0.7 * d.height_m);
    } else {
      collision_.AddSphere(name, d.base_W_m + (d.height_m - d.radius_m) * up, d.radius_m);
    }
  }
}

std::optional<sim::Termination> InterceptObserver::AfterInterval(double t0, const sim::PlantState& x0,
                                                                 double t1, const sim::PlantState& x1) {
  if (t1 > t0) {
    const Eigen::Vector3d a = (x1.v_W_mps - x0.v_W_mps) / (t1 - t0);
    const Eigen::Vector3d v = 0.5 * (x0.v_W_mps + x1.v_W_mps);
    if (v.norm() >= 0.5) peak_lat_ = std::max(peak_lat_, (a - a.dot(v.normalized()) * v.normalized()).norm());
  }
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
    rel_min_ = r0 + u * d;
    if (t1 > t0) vrel_min_ = d / (t1 - t0);
  }
  // Obstacles: the first position, then every interval swept.
  if (first_interval_) {
    first_interval_ = false;
    if (auto c = collision_.OverlapObstacles(x0.p_W_m))
      return sim::Termination{"collision", "starts inside " + c->object};
  }
  if (auto c = collision_.SweepObstacles(x0.p_W_m, x1.p_W_m))
    return sim::Termination{"collision", "hit " + c->object + " at t=" +
                                             std::to_string(t0 + c->fraction * (t1 - t0)) + " s, " +
                                             std::to_string(((1 - c->fraction) * x0.v_W_mps + c->fraction * x1.v_W_mps).norm()) + " m/s"};
  // Contact with the target (swept only when the analytic closest approach comes near): the
  // balloon is hit and the run ends. The closest approach of the centres is then that of the
  // straight line the vehicle is on (it would pass within the next few cm).
  // For two spheres the analytic closest approach is exact; Bullet's convex cast agrees to its
  // ~1 mm tolerance (tests CollisionWorld.*), either counts.
  if (dist <= hit_radius_ + 0.05)
    hit_ = dist <= hit_radius_ ||
           collision_.SweepTarget(x0.p_W_m, x1.p_W_m, target_.Position(t0), target_.Position(t1)).has_value();
  if (hit_) {
    const Eigen::Vector3d v = x1.v_W_mps - target_.Velocity(t1);  // relative velocity
    const double vv = v.squaredNorm();
    const double s = vv > 0 ? std::max(0.0, -r1.dot(v) / vv) : 0.0;
    const double d_line = (r1 + s * v).norm();
    if (d_line < min_dist_) {
      min_dist_ = d_line;
      t_min_ = t1 + s;
      speed_min_ = x1.v_W_mps.norm();
      rel_min_ = r1 + s * v;
      vrel_min_ = v;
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

}  // namespace isim::flight
