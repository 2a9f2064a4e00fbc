#include "isim/flight/run_metrics.hpp"

#include "isim/render/image_kinematics.hpp"

#include <cmath>

namespace isim::flight {

Eigen::Vector2d ImpactPoint(const Eigen::Vector3d& offset_W_m, const Eigen::Vector3d& rel_velocity_W_mps) {
  const double nan = std::nan("");
  if (rel_velocity_W_mps.norm() < 1e-9) return {nan, nan};
  const Eigen::Vector3d n = rel_velocity_W_mps.normalized();
  if (std::abs(offset_W_m.dot(n)) > 0.01 * offset_W_m.norm() + 1e-9) return {nan, nan};
  Eigen::Vector3d e_h = Eigen::Vector3d::UnitZ().cross(n);  // NED: down x forward = right
  e_h = e_h.norm() > 1e-9 ? e_h.normalized() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d e_v = n.cross(e_h);                 // forward x right = down
  return {offset_W_m.dot(e_h), offset_W_m.dot(e_v)};
}

TraceFigures TraceMetrics(const PolicyTrace& tr, double start_s, double t_cpa) {
  const double nan = std::nan("");
  TraceFigures f{nan, nan, nan, nan};
  double conv_t = nan;
  int d_pos = 0, d_n = 0;
  for (const auto& e : tr) {
    if (e.obs.t_s > t_cpa) break;
    if (!e.obs.target_valid) continue;
    const double err = e.obs.p_bar.norm();
    f.image_error_at_closest = err;
    if (e.c_z_true_m >= kConvergenceMinDepth_m) {
      if (err >= kConvergedImageError) conv_t = nan;
      else if (std::isnan(conv_t)) conv_t = e.obs.t_s;
    }
    if (e.c_z_true_m > 0) {
      d_pos += render::ViolatesLyapunov(
          render::LyapunovDerivative(e.obs.p_bar, e.act.v_G_mps, e.act.yaw_rate_radps, e.c_z_true_m));
      ++d_n;
    }
  }
  if (!std::isnan(conv_t)) {
    f.convergence_time_s = conv_t - start_s;
    double sum = 0;
    int k = 0;
    for (const auto& e : tr)
      if (e.obs.target_valid && e.obs.t_s >= conv_t && e.obs.t_s <= t_cpa && e.c_z_true_m >= kConvergenceMinDepth_m)
        sum += e.obs.p_bar.norm(), ++k;
    f.steady_image_error = k ? sum / k : nan;
  }
  if (d_n) f.lyapunov_violation_fraction = static_cast<double>(d_pos) / d_n;
  return f;
}

}  // namespace isim::flight
