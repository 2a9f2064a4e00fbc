#include "isim/flight/policy_run.hpp"

#include "isim/flight/run_metrics.hpp"

namespace isim::flight {

std::uint64_t PolicySeed(std::uint64_t run_seed) { return run_seed ^ 0x9e3779b97f4a7c15ULL; }

PolicyRun::PolicyRun(const Scenario& s, std::uint64_t seed, std::unique_ptr<policy::Policy> policy,
                     sim::TrajectorySink* sink)
    : s_(s),
      world_(MakeRunWorld(s, seed)),
      cfg_(s.MakeRunConfig()),
      camera_(s, world_, seed),
      commands_(s, world_, policy ? std::move(policy) : MakePolicy(s), &camera_, PolicySeed(seed)) {
  if (s.wind.gust.type != "none") cfg_.wind_at = [this](double t) { return world_.wind.At(t); };
  observers_.push_back(&camera_);
  if (s.target.present) {
    icpt_.emplace(s, world_);
    observers_.push_back(&*icpt_);
  }
  loop_ = std::make_unique<sim::SteppedClosedLoop>(s.vehicle.params, s.vehicle.px4, cfg_, s.MakeInitialState(),
                                                   &commands_, observers_, sink);
}

void PolicyRun::FillSummary(InterceptSummary* out) const {
  if (!icpt_) return;
  const InterceptObserver& icpt = *icpt_;
  const Eigen::Vector2d impact = ImpactPoint(icpt.offset_at_closest(), icpt.relative_velocity_at_closest());
  out->impact_h_m = impact.x();
  out->impact_v_m = impact.y();
  const TraceFigures f = TraceMetrics(commands_.trace(), s_.policy.start_s, icpt.time_to_closest_s());
  out->image_error_at_closest = f.image_error_at_closest;
  out->convergence_time_s = f.convergence_time_s;
  out->steady_image_error = f.steady_image_error;
  out->lyapunov_violation_fraction = f.lyapunov_violation_fraction;
  out->detection_dropouts = 0;
  long last_frame = -1;
  for (const auto& o : camera_.track())
    if (o.has_frame && o.frame_index != last_frame && o.capture_time_s >= s_.policy.start_s) {
      last_frame = o.frame_index;
      out->detection_dropouts += !o.detected;
    }
  out->measured = true;
  out->miss_distance_m = icpt.miss_distance_m();
  out->time_to_closest_s = icpt.time_to_closest_s();
  out->speed_at_closest_mps = icpt.speed_at_closest_mps();
  out->hit = icpt.hit();
  out->hit_radius_m = icpt.hit_radius_m();
  out->peak_lateral_accel_mps2 = icpt.peak_lateral_accel_mps2();
}

}  // namespace isim::flight
