// Bounds of the tanh network over boxes (mlp_bounds.hpp): they enclose 10^6 evaluations on
// random boxes, CROWN's linear bounds hold pointwise, and CROWN is tighter than interval
// propagation (the gain is printed and recorded; docs/method.md states it).
#include <cmath>
#include <iostream>
#include <random>

#include <gtest/gtest.h>

#include "certify_fixtures.hpp"

namespace isim::policy::method {
namespace {

using testing::EvalLongDouble;

struct Widths {
  double ibp = 0, crown = 0, best = 0, log_gain = 0;
  long long boxes = 0;
};

// Random boxes in the RoI of the network's inputs (widths log-uniform from 1/1000 of the RoI to
// all of it), `points` evaluations each (the corners included); every bound must enclose them.
void CheckEnclosure(const MlpSpec& net, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, int boxes, int points,
                    unsigned seed, Widths* out) {
  Eigen::VectorXd clo, chi;
  PaperNnClamps(net, &clo, &chi);
  MlpBounder bounder(net, clo, chi);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0, 1);
  const int d = net.input_dim();
  Widths& w = *out;
  for (int b = 0; b < boxes; ++b) {
    Eigen::VectorXd blo(d), bhi(d);
    for (int j = 0; j < d; ++j) {
      const double width = (hi(j) - lo(j)) * std::pow(10.0, -3 * u01(rng));
      blo(j) = lo(j) + (hi(j) - lo(j) - width) * u01(rng);
      bhi(j) = blo(j) + width;
    }
    const OutputBound ibp = bounder.Bound(blo, bhi, MlpBoundMethod::kIbp)[0];
    const OutputBound crown = bounder.Bound(blo, bhi, MlpBoundMethod::kCrown)[0];
    const OutputBound best = bounder.Bound(blo, bhi, MlpBoundMethod::kBoth)[0];
    // (kBoth is not always inside the other two: its tighter intermediate intervals change
    // CROWN's lines, and a line is not optimal for every objective. On average it is tighter.)
    EXPECT_LE(best.best.Width(), ibp.ibp.Width());
    for (int k = 0; k < points; ++k) {
      Eigen::VectorXd x(d), s(d);
      for (int j = 0; j < d; ++j) {
        const double t = k < (1 << d) ? ((k >> j) & 1) : u01(rng);  // corners first
        x(j) = blo(j) + (bhi(j) - blo(j)) * t;
        s(j) = 2 * t - 1;
      }
      const long double y = EvalLongDouble(net, x);
      for (const OutputBound* o : {&ibp, &crown, &best}) {
        const Interval& r = o == &ibp ? o->ibp : o == &crown ? o->crown : o->best;
        ASSERT_LE(static_cast<long double>(r.lo), y) << "box " << b << " point " << k;
        ASSERT_GE(static_cast<long double>(r.hi), y) << "box " << b << " point " << k;
      }
      // CROWN's linear bounds at the point (normalised coordinates), coefficients at their worst.
      long double lin_lo = best.lower.b.lo, lin_hi = best.upper.b.hi;
      for (int j = 0; j < d; ++j) {
        const Interval& a = best.lower.a[static_cast<std::size_t>(j)];
        const Interval& c = best.upper.a[static_cast<std::size_t>(j)];
        lin_lo += std::min(static_cast<long double>(a.lo) * s(j), static_cast<long double>(a.hi) * s(j));
        lin_hi += std::max(static_cast<long double>(c.lo) * s(j), static_cast<long double>(c.hi) * s(j));
      }
      ASSERT_LE(lin_lo, y) << "box " << b << " point " << k;
      ASSERT_GE(lin_hi, y) << "box " << b << " point " << k;
    }
    w.ibp += ibp.ibp.Width();
    w.crown += crown.crown.Width();
    w.best += best.best.Width();
    if (ibp.ibp.Width() > 0 && crown.crown.Width() > 0) w.log_gain += std::log(ibp.ibp.Width() / crown.crown.Width());
    ++w.boxes;
  }
}

TEST(CertifyBounds, NetworkBoundsEncloseAMillionEvaluations) {
  const PolicyFile file = LoadPolicyFile(testing::kShippedPolicy);
  const PaperIbvsConfig cfg = ConfigFromPolicy(file);
  const Problem px = MakePaperIbvsProblem(cfg.problem, Axis::kX);
  const Eigen::VectorXd lo = px.roi_lo.head(3), hi = px.roi_hi.head(3);
  // 1000 boxes x 1000 points: the shipped x and y networks and the huge-weight network.
  Widths wx, wy, wh;
  CheckEnclosure(file.Network("x"), lo, hi, 400, 1000, 21, &wx);
  CheckEnclosure(file.Network("y"), lo, hi, 300, 1000, 22, &wy);
  CheckEnclosure(testing::HugeWeightNetwork(file.Network("x")), lo, hi, 300, 1000, 23, &wh);
  // Boxes reaching past the clamps of v_z and c_z (paper_nn clamps to the RoI): the clamped
  // inputs' terms are bounded by their intervals.
  Widths wc;
  const Eigen::Vector3d wide_lo(-1.5, -5.0, -10.0), wide_hi(1.5, 25.0, 70.0);
  CheckEnclosure(file.Network("x"), wide_lo, wide_hi, 100, 1000, 24, &wc);
  ASSERT_FALSE(HasFatalFailure());
  for (const auto& [name, w] : {std::pair<const char*, Widths>{"x", wx}, {"y", wy}, {"huge weights", wh}}) {
    const double gain = std::exp(w.log_gain / static_cast<double>(w.boxes));
    std::cout << "network " << name << ": mean width IBP " << w.ibp / w.boxes << " m/s, CROWN " << w.crown / w.boxes
              << " m/s, both " << w.best / w.boxes << " m/s; IBP/CROWN width ratio, geometric mean " << gain << "\n";
    RecordProperty(std::string("width_gain_") + name, std::to_string(gain));
  }
  // The gain stated in docs/method.md: CROWN is several times tighter on the shipped networks.
  EXPECT_LT(wx.crown, 0.5 * wx.ibp);
  EXPECT_LT(wy.crown, 0.5 * wy.ibp);
  EXPECT_LE(wx.best, wx.crown);
}

// Weights whose products overflow: bounds stay enclosures (infinite where they must), never NaN.
TEST(CertifyBounds, OverflowGivesInfiniteNotWrongBounds) {
  MlpSpec s;
  s.name = "x";
  s.input_names = {"a"};
  s.output_names = {"u"};
  s.input_offset = Eigen::VectorXd::Zero(1);
  s.input_scale = Eigen::VectorXd::Ones(1);
  s.output_offset = Eigen::VectorXd::Zero(1);
  s.output_scale = Eigen::VectorXd::Ones(1);
  MlpLayer l0{Eigen::MatrixXd::Constant(2, 1, 1e300), Eigen::VectorXd::Zero(2)};
  MlpLayer l1{Eigen::MatrixXd::Constant(2, 2, 1e300), Eigen::VectorXd::Zero(2)};
  MlpLayer l2{Eigen::MatrixXd::Constant(1, 2, 1e300), Eigen::VectorXd::Zero(1)};
  s.layers = {l0, l1, l2};
  MlpBounder b(s, Eigen::VectorXd::Constant(1, -kInf), Eigen::VectorXd::Constant(1, kInf));
  const OutputBound o = b.Bound(Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Constant(1, 1.0))[0];
  EXPECT_FALSE(std::isnan(o.best.lo) || std::isnan(o.best.hi));
  // The output is 2e300 tanh(2e300 tanh(1e300 a)) in [-2e300, 2e300], 0 at a = 0.
  for (double a : {-1.0, -1e-300, 0.0, 1e-300, 1.0}) {
    const double y = 2e300 * std::tanh(2e300 * std::tanh(1e300 * a));
    EXPECT_LE(o.best.lo, y);
    EXPECT_GE(o.best.hi, y);
  }
}

}  // namespace
}  // namespace isim::policy::method
