#include "isim/flight/intercept_observer.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "isim/render/scene.hpp"

namespace isim::flight {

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
    } else if (d.kind == "box") {
      collision_.AddBox(name, d.base_W_m + (d.height_m - 0.5 * d.size_m.z()) * up, d.size_m);
    } else if (d.kind == "wire") {
      const std::vector<Eigen::Vector3d> p = render::WirePoints(d);
      for (std::size_t k = 0; k + 1 < p.size(); ++k) collision_.AddCapsule(name, p[k], p[k + 1], d.radius_m);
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
      return sim::Termination{sim::TerminationReason::kCollision, "starts inside " + c->object};
  }
  if (auto c = collision_.SweepObstacles(x0.p_W_m, x1.p_W_m))
    return sim::Termination{sim::TerminationReason::kCollision, "hit " + c->object + " at t=" +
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
    return sim::Termination{sim::TerminationReason::kHit, "contact at t=" + std::to_string(t1) + " s; closest approach " +
                                       std::to_string(min_dist_) + " m, " + std::to_string(speed_min_) + " m/s"};
  }
  // Passed: moving away from the target and 1 m beyond the closest approach.
  const Eigen::Vector3d rv = x1.v_W_mps - target_.Velocity(t1);
  if (r1.dot(rv) > 0 && std::isfinite(min_dist_) && t1 > t_min_ && r1.norm() > min_dist_ + 1.0) {
    const std::string msg = "closest approach " + std::to_string(min_dist_) + " m at t=" +
                            std::to_string(t_min_) + " s, " + std::to_string(speed_min_) + " m/s";
    return sim::Termination{sim::TerminationReason::kTargetPassed, msg};
  }
  return std::nullopt;
}

}  // namespace isim::flight
