// Almost-Lyapunov verification against violation sets known in closed form.
#include <cmath>

#include <gtest/gtest.h>

#include "isim/policy/method/paper_ibvs.hpp"
#include "isim/policy/method/verification.hpp"

namespace isim::policy::method {
namespace {

// The exact case-study policy (omega_y = 0) plus a constant error e (m/s):
//   u = pbar (v_z + eta c_z) + e  =>  D = -eta pbar^2 - pbar e / c_z,
// so D >= 0 exactly for pbar between -e / (eta c_z) and 0 (pbar != 0).
BatchPolicy OffsetPolicy(double eta, double e) {
  return [eta, e](const Eigen::MatrixXd& in) {
    Eigen::MatrixXd u(1, in.cols());
    for (Eigen::Index j = 0; j < in.cols(); ++j) u(0, j) = in(0, j) * (in(1, j) + eta * in(2, j)) + e;
    return u;
  };
}

TEST(VerifyGrid, ViolationCountMatchesTheClosedFormSet) {
  const PaperIbvsProblemConfig pc;
  const Problem p = MakePaperIbvsProblem(pc, Axis::kX);
  const double e = 0.3;
  const StateGrid g = PaperSliceGrid(pc, Axis::kX, PaperIbvsSlice{15, 0, 0}, 400, 300, "t");
  const VerifyResult r = VerifyGrid(p, OffsetPolicy(pc.eta, e), g, 2);
  long long expect = 0, samples = 0;
  double max_abs_pbar = 0;
  for (int j = 0; j < 300; ++j)
    for (int i = 0; i < 400; ++i) {
      const double pb = g.Value(0, i), cz = g.Value(2, j);
      if (pb == 0) continue;
      ++samples;
      // D >= 0  <=>  -pbar (eta pbar + e / c_z) >= 0  (for pbar != 0).
      if (-pb * (pc.eta * pb + e / cz) >= 0) {
        ++expect;
        max_abs_pbar = std::max(max_abs_pbar, std::abs(pb));
      }
    }
  EXPECT_EQ(r.samples, samples);
  EXPECT_EQ(r.violations, expect);
  EXPECT_GT(expect, 0);
  EXPECT_DOUBLE_EQ(r.violation_fraction, static_cast<double>(expect) / samples);
  // The set hugs pbar = 0 from below, widest at the smallest c_z: one connected region.
  EXPECT_EQ(r.clusters, 1);
  EXPECT_EQ(r.largest.cells, expect);
  EXPECT_LE(r.largest.bbox_hi(0), 0.0);
  EXPECT_DOUBLE_EQ(-r.largest.bbox_lo(0), max_abs_pbar);
  EXPECT_LE(max_abs_pbar, e / (pc.eta * pc.roi.c_z_m[0]));
  EXPECT_DOUBLE_EQ(r.largest.bbox_lo(2), pc.roi.c_z_m[0]);
  EXPECT_GT(r.largest.max_D, 0);
  // Per-slice counts add up to the totals.
  long long sum = 0;
  for (const auto& [n, v] : r.per_index[2]) sum += v;
  EXPECT_EQ(sum, expect);
}

TEST(VerifyGrid, SeparateRegionsAreSeparateClusters) {
  // Two states, D = u |x|^2 (x' = u x); the policy is +1 (violating) on two boxes, -1 elsewhere.
  Problem p;
  p.name = "boxes";
  p.state_names = {"a", "b"};
  p.input_names = {"u"};
  p.roi_lo = Eigen::Vector2d(-1, -1);
  p.roi_hi = Eigen::Vector2d(1, 1);
  p.u_lo = Eigen::VectorXd::Constant(1, -1);
  p.u_hi = Eigen::VectorXd::Constant(1, 1);
  p.f = [](const Eigen::VectorXd& x, const Eigen::VectorXd& u, Eigen::VectorXd* xd) { *xd = u(0) * x; };
  p.V = [](const Eigen::VectorXd& x) { return 0.5 * x.squaredNorm(); };
  p.dVdx = [](const Eigen::VectorXd& x, Eigen::VectorXd* g) { *g = x; };
  p.W = [](const Eigen::VectorXd& x) { return x.squaredNorm(); };
  ValidateProblem(p);
  StateGrid g{"boxes", p.roi_lo, p.roi_hi, {21, 21}};  // step 0.1
  auto in_box = [](double a, double b) {
    const bool big = a >= 0.25 && a <= 0.65 && b >= -0.85 && b <= -0.45;   // 4 x 4 cells
    const bool small = a >= -0.55 && a <= -0.35 && b >= 0.45 && b <= 0.55;  // 2 x 1 cells
    return big || small;
  };
  const BatchPolicy pol = [&](const Eigen::MatrixXd& in) {
    Eigen::MatrixXd u(1, in.cols());
    for (Eigen::Index j = 0; j < in.cols(); ++j) u(0, j) = in_box(in(0, j), in(1, j)) ? 1.0 : -1.0;
    return u;
  };
  for (int threads : {1, 3}) {
    const VerifyResult r = VerifyGrid(p, pol, g, threads);
    EXPECT_EQ(r.equilibrium, 1);
    EXPECT_EQ(r.samples, 21 * 21 - 1);
    EXPECT_EQ(r.violations, 16 + 2);
    EXPECT_EQ(r.clusters, 2);
    EXPECT_EQ(r.largest.cells, 16);
    EXPECT_NEAR(r.largest.bbox_lo(0), 0.3, 1e-12);
    EXPECT_NEAR(r.largest.bbox_hi(0), 0.6, 1e-12);
    EXPECT_NEAR(r.largest.bbox_lo(1), -0.8, 1e-12);
    EXPECT_NEAR(r.largest.centroid(1), -0.65, 1e-12);
    EXPECT_NEAR(r.violation_bbox_lo(0), -0.5, 1e-12);
  }
}

TEST(VerifyGrid, PolicyOnlySeesItsInputsAndOtherStatesStillCount) {
  // Full x-axis RoI grid: the policy gets (pbar, v_z, c_z) only; omega_y changes D.
  const PaperIbvsProblemConfig pc;
  const Problem p = MakePaperIbvsProblem(pc, Axis::kX);
  const StateGrid g = PaperFullGrid(pc, Axis::kX, {10, 3, 4, 3, 1});
  long long calls = 0;
  const BatchPolicy pol = [&](const Eigen::MatrixXd& in) {
    EXPECT_EQ(in.rows(), 3);
    calls += in.cols();
    return OffsetPolicy(pc.eta, 0.0)(in);
  };
  const VerifyResult r = VerifyGrid(p, pol, g, 1);
  EXPECT_EQ(calls, 10 * 3 * 4) << "one policy evaluation per (pbar, v_z, c_z)";
  EXPECT_EQ(r.samples, 10 * 3 * 4 * 3);
  // Exact policy for omega_y = 0: D = -eta pbar^2 - pbar (1 + pbar^2) omega_y, violated for
  // omega_y != 0 when |eta pbar| <= |(1 + pbar^2) omega_y| on the side where pbar omega_y < 0.
  long long expect = 0;
  for (int i3 = 0; i3 < 3; ++i3)
    for (int i0 = 0; i0 < 10; ++i0) {
      const double pb = g.Value(0, i0), w = g.Value(3, i3);
      if (-pc.eta * pb * pb - pb * (1 + pb * pb) * w >= 0) expect += 3 * 4;
    }
  EXPECT_EQ(r.violations, expect);
}

}  // namespace
}  // namespace isim::policy::method
