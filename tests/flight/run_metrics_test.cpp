// The per-run figures on synthetic records with known answers: the impact point's frame and
// signs, and convergence / Lyapunov figures of a policy trace.
#include "isim/flight/run_metrics.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace isim::flight {
namespace {

TEST(ImpactPoint, RightAndBelowArePositive) {
  // Flying north: a vehicle east of the balloon passed to its right, one below it underneath.
  const Eigen::Vector3d north(15, 0, 0);
  Eigen::Vector2d p = ImpactPoint({0, 0.2, 0}, north);
  EXPECT_NEAR(p.x(), 0.2, 1e-12);
  EXPECT_NEAR(p.y(), 0.0, 1e-12);
  p = ImpactPoint({0, 0, 0.1}, north);
  EXPECT_NEAR(p.x(), 0.0, 1e-12);
  EXPECT_NEAR(p.y(), 0.1, 1e-12);
  // Flying east, a vehicle north of the balloon is on its left.
  p = ImpactPoint({0.3, 0, 0}, {0, 15, 0});
  EXPECT_NEAR(p.x(), -0.3, 1e-12);
  // Climbing at 45 deg towards north: "down within the plane" tilts forward.
  const Eigen::Vector3d climb(10, 0, -10);
  p = ImpactPoint(Eigen::Vector3d(1, 0, 1) * 0.1 / std::sqrt(2.0), climb);
  EXPECT_NEAR(p.x(), 0.0, 1e-12);
  EXPECT_NEAR(p.y(), 0.1, 1e-12);
  // The radial impact offset is the offset's length.
  p = ImpactPoint({0, 0.12, -0.05}, north);
  EXPECT_NEAR(p.norm(), 0.13, 1e-12);
}

TEST(ImpactPoint, NoneWhenTheRunStoppedShort) {
  // 15 m short, straight at the balloon: the offset is along the approach, not a pass.
  const Eigen::Vector2d p = ImpactPoint({-15, 0.1, 0}, {15, 0, 0});
  EXPECT_TRUE(std::isnan(p.x()) && std::isnan(p.y()));
}

// 30 Hz ticks from t = 1 s: p̄_x = 0.1 exp(-(t - 1)), depth 40 - 15 (t - 1) m, closest approach
// at t = 1 + 40/15 s. Every 7th tick has no detection (and a wild p̄ that must be ignored).
PolicyTrace Synthetic(double spike_at_s = -1) {
  PolicyTrace tr;
  for (int i = 0; i <= 90; ++i) {
    PolicyTraceEntry e;
    e.obs.t_s = 1.0 + i / 30.0;
    const double tau = e.obs.t_s - 1.0;
    e.obs.target_valid = i % 7 != 3;
    e.obs.p_bar = e.obs.target_valid ? Eigen::Vector2d(0.1 * std::exp(-tau), 0.0) : Eigen::Vector2d(0.9, 0.9);
    if (std::abs(e.obs.t_s - spike_at_s) < 1e-9) e.obs.p_bar.x() = 0.08;
    e.c_z_true_m = 40.0 - 15.0 * tau;
    if (e.c_z_true_m < 3.0) e.obs.p_bar.x() = 0.3;  // close in: large, but not judged
    e.act.v_G_mps = Eigen::Vector3d(i % 4 == 0 ? -1.0 : 1.0, 0.0, 0.0);  // D = -p_x v_x / c_z
    tr.push_back(e);
  }
  return tr;
}

TEST(TraceMetrics, ConvergenceEntersAndStays) {
  const double t_cpa = 1.0 + 40.0 / 15.0;
  const TraceFigures f = TraceMetrics(Synthetic(), 1.0, t_cpa);
  // |p̄| < 0.05 from tau > ln 2 = 0.693 s: the first tick after it is tau = 21/30 s.
  EXPECT_NEAR(f.convergence_time_s, 21.0 / 30.0, 1e-12);
  // Steady error: the mean of 0.1 exp(-tau) over the detected ticks from there while c_z >= 3 m.
  double sum = 0;
  int k = 0;
  for (int i = 21; i <= 90; ++i)
    if (i % 7 != 3 && 40.0 - 15.0 * i / 30.0 >= 3.0) sum += 0.1 * std::exp(-i / 30.0), ++k;
  EXPECT_NEAR(f.steady_image_error, sum / k, 1e-12);
  // The last detection before the closest approach (t = 3.667 s, tick 80, has none: tick 79)
  // is a close-in one.
  EXPECT_NEAR(f.image_error_at_closest, 0.3, 1e-12);
  // D > 0 exactly on the ticks with v_x = -1 (every 4th), over the detected ticks with a
  // positive depth (tick 80 is at c_z = 0).
  int pos = 0, n = 0;
  for (int i = 0; i <= 79; ++i)
    if (i % 7 != 3) pos += i % 4 == 0, ++n;
  EXPECT_NEAR(f.lyapunov_violation_fraction, static_cast<double>(pos) / n, 1e-12);
}

TEST(TraceMetrics, ASpikeRestartsConvergence) {
  const double spike = 1.0 + 30.0 / 30.0;  // tick 30, tau = 1 s
  const TraceFigures f = TraceMetrics(Synthetic(spike), 1.0, 1.0 + 40.0 / 15.0);
  EXPECT_NEAR(f.convergence_time_s, 32.0 / 30.0, 1e-12);  // tick 31 has no detection
}

TEST(TraceMetrics, NeverConverged) {
  PolicyTrace tr = Synthetic();
  for (auto& e : tr) e.obs.p_bar.x() = 0.2;
  const TraceFigures f = TraceMetrics(tr, 1.0, 3.0);
  EXPECT_TRUE(std::isnan(f.convergence_time_s));
  EXPECT_TRUE(std::isnan(f.steady_image_error));
}

}  // namespace
}  // namespace isim::flight
