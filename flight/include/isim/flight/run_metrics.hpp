// The per-run interception figures computed from a run's records (pure functions, tested on
// synthetic traces): the impact point in the target plane and the image/convergence figures of
// the policy trace.
#pragma once

#include <Eigen/Core>

#include "isim/flight/policy_trace.hpp"

namespace isim::flight {

// Convergence is judged while the target is at least this deep: closer in, p̄ = offset / depth
// grows for any finite miss, however good the run.
constexpr double kConvergenceMinDepth_m = 3.0;
constexpr double kConvergedImageError = 0.05;  // |p̄|

// The closest-approach offset (vehicle - target, NED) in the plane normal to the relative
// velocity there: x = right of the approach (horizontal), y = down within the plane, metres.
// NaN when the offset is not normal to the relative velocity (within 1 %), i.e. the run ended
// before passing the target (lost, collision, time-out): there is no impact point then.
Eigen::Vector2d ImpactPoint(const Eigen::Vector3d& offset_W_m, const Eigen::Vector3d& rel_velocity_W_mps);

struct TraceFigures {
  double image_error_at_closest;       // |p̄| of the last detection at or before t_cpa
  double convergence_time_s;           // from start_s: |p̄| enters and stays < 0.05 (depth >= 3 m)
  double steady_image_error;           // mean |p̄| over that stay
  double lyapunov_violation_fraction;  // ticks with D_x + D_y >= 0 (true depth; render::ViolatesLyapunov), of ticks with a detection
};

// Over the ticks with a detection up to the closest approach at t_cpa; NaN where undefined.
TraceFigures TraceMetrics(const PolicyTrace& trace, double start_s, double t_cpa);


}  // namespace isim::flight
