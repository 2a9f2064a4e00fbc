// Soundness of the certificate: no counterexample inside a safe box, no satisfying state inside
// a violating box, on the shipped network and three deliberately bad ones; the counterexamples
// come from verify's dense full-RoI grid and from projected gradient ascent on D. On the
// shipped network verify's estimate lies between the certified fractions.
#include <cmath>
#include <iostream>

#include <gtest/gtest.h>

#include "certify_fixtures.hpp"

namespace isim::policy::method {
namespace {

using namespace testing;

struct GridCheck {
  long long points = 0, violations = 0;
  long long violations_in_safe = 0, satisfied_in_violating = 0;
  long long in_violating = 0, outside_safe = 0;  // points in some violating leaf / in no safe leaf
};

// Every point of the grid (W > 0) against the leaves holding it. The network is evaluated once
// per combination of the states it observes, as verify does.
GridCheck CheckGrid(const CertifyResult& r, const Problem& p, const MlpSpec& net, const StateGrid& g) {
  MlpEvaluator eval(net);
  const std::vector<int> pin = p.PolicyInputs();
  std::vector<long long> stride(static_cast<std::size_t>(p.state_dim()), 0);
  long long table_size = 1;
  for (int d : pin) {
    stride[static_cast<std::size_t>(d)] = table_size;
    table_size *= g.counts[static_cast<std::size_t>(d)];
  }
  std::vector<double> table(static_cast<std::size_t>(table_size));
  for (long long q = 0; q < table_size; ++q) {
    double in[8];
    for (std::size_t j = 0; j < pin.size(); ++j) {
      const int d = pin[j];
      in[j] = g.Value(d, static_cast<int>(q / stride[static_cast<std::size_t>(d)] % g.counts[static_cast<std::size_t>(d)]));
    }
    table[static_cast<std::size_t>(q)] = eval.Eval1(in);
  }
  ProblemWorkspace ws;
  Eigen::VectorXd u(1);
  GridCheck c;
  const int n = p.state_dim();
  std::vector<int> idx(static_cast<std::size_t>(n), 0), leaves;
  int last = -1;
  Eigen::VectorXd x(n);
  for (long long cell = 0; cell < g.size(); ++cell) {
    long long q = 0;
    for (int d = 0; d < n; ++d) {
      x(d) = g.Value(d, idx[static_cast<std::size_t>(d)]);
      q += stride[static_cast<std::size_t>(d)] * idx[static_cast<std::size_t>(d)];
    }
    for (int d = 0; d < n; ++d) {
      if (++idx[static_cast<std::size_t>(d)] < g.counts[static_cast<std::size_t>(d)]) break;
      idx[static_cast<std::size_t>(d)] = 0;
    }
    if (!(p.W(x) > 0)) continue;
    ++c.points;
    u(0) = table[static_cast<std::size_t>(q)];
    const bool bad = render::ViolatesLyapunov(EvalD(p, x, u, &ws));
    c.violations += bad;
    // Consecutive grid points mostly fall in the same leaf: reuse it when x is strictly inside.
    bool inside = last >= 0;
    for (int d = 0; d < n && inside; ++d) inside = r.lo(last)[d] < x(d) && x(d) < r.hi(last)[d];
    if (!inside) {
      leaves = LeavesContaining(r, x);
      last = leaves.size() == 1 ? leaves[0] : -1;
    }
    bool safe = false, violating = false;
    for (int leaf : leaves) {
      safe = safe || r.nodes[static_cast<std::size_t>(leaf)].status == BoxStatus::kSafe;
      violating = violating || r.nodes[static_cast<std::size_t>(leaf)].status == BoxStatus::kViolating;
    }
    c.violations_in_safe += bad && safe;
    c.satisfied_in_violating += !bad && violating;
    c.in_violating += violating;
    c.outside_safe += !safe;
  }
  return c;
}

PaperCertifyOptions Depth(int depth) {
  PaperCertifyOptions o;
  o.certify.max_depth = depth;
  o.certify.jobs = 2;
  return o;
}

// Grid and adversarial counterexamples against the certificate of one axis' network.
GridCheck CheckNetwork(const PaperIbvsConfig& cfg, Axis axis, const MlpSpec& net, const CertifyResult& r) {
  const Problem p = MakePaperIbvsProblem(cfg.problem, axis);
  const StateGrid g = PaperFullGrid(cfg.problem, axis, cfg.verify.full_roi_resolution);
  const GridCheck c = CheckGrid(r, p, net, g);
  EXPECT_EQ(c.violations_in_safe, 0) << "verify's grid found a violation inside a safe box";
  EXPECT_EQ(c.satisfied_in_violating, 0) << "a grid point with D < 0 lies inside a violating box";
  const std::vector<Eigen::VectorXd> adv = AdversarialViolations(p, net, r.epsilon, 200, 60, 31);
  EXPECT_EQ(InSafeBoxes(r, adv), 0) << "gradient ascent found a violation inside a safe box";
  std::cout << AxisName(axis) << " network '" << net.name << "': " << c.violations << " grid violations of "
            << c.points << ", " << adv.size() << " adversarial; certified safe " << r.SafeFraction() << ", violating "
            << r.ViolatingFraction() << ", undecided " << r.UndecidedFraction() << "\n";
  return c;
}

class ShippedNetwork : public ::testing::TestWithParam<Axis> {};

TEST_P(ShippedNetwork, AgreesWithVerify) {
  const Axis axis = GetParam();
  const PolicyFile file = LoadPolicyFile(kShippedPolicy);
  const PaperIbvsConfig cfg = ConfigFromPolicy(file);
  const CertifyResult r = CertifyPaperAxis(file, cfg, axis, Depth(16));
  const MlpSpec& net = file.Network(AxisName(axis));
  const GridCheck c = CheckNetwork(cfg, axis, net, r);
  EXPECT_GT(c.violations, 0);
  // Exactly: a grid point in a violating box violates, one in no safe box may.
  EXPECT_LE(c.in_violating, c.violations);
  EXPECT_LE(c.violations, c.outside_safe);
  // As the issue states it, with verify's own full-RoI estimate (a grid estimate of a volume).
  const Problem p = MakePaperIbvsProblem(cfg.problem, axis);
  const VerifyResult v =
      VerifyGrid(p, NetworkBatchPolicy(net), PaperFullGrid(cfg.problem, axis, cfg.verify.full_roi_resolution), 2);
  EXPECT_EQ(v.violations, c.violations);
  EXPECT_LE(r.ViolatingFraction(), v.violation_fraction);
  EXPECT_LE(v.violation_fraction, r.ViolatingFraction() + r.UndecidedFraction());
}

INSTANTIATE_TEST_SUITE_P(CertifySoundness, ShippedNetwork, ::testing::Values(Axis::kX, Axis::kY),
                         [](const auto& info) { return std::string(AxisName(info.param)); });

// The shipped policy file with its x network replaced by a bad one, and that network's
// certificate at depth 14.
struct BadNetwork {
  explicit BadNetwork(MlpSpec (*make)(const MlpSpec&))
      : file(LoadPolicyFile(kShippedPolicy)), cfg(ConfigFromPolicy(file)), net(make(file.Network("x"))) {
    file.networks["x"] = net;
    r = CertifyPaperAxis(file, cfg, Axis::kX, Depth(14));
  }
  GridCheck Check() const { return CheckNetwork(cfg, Axis::kX, net, r); }
  PolicyFile file;
  PaperIbvsConfig cfg;
  MlpSpec net;
  CertifyResult r;
};

TEST(CertifySoundness, LargeViolatingRegionIsProvenViolating) {
  const BadNetwork b(LargeRegionNetwork);
  const GridCheck c = b.Check();
  EXPECT_GT(c.violations, c.points / 20);
  EXPECT_GT(b.r.ViolatingFraction(), 0.05);
}

TEST(CertifySoundness, ThinSliverMissedByVerifyIsNeverSafe) {
  const BadNetwork b(SliverNetwork);
  b.Check();
  const PaperIbvsConfig& cfg = b.cfg;
  const MlpSpec& net = b.net;
  const CertifyResult& r = b.r;
  const Problem p = MakePaperIbvsProblem(cfg.problem, Axis::kX);
  // verify's grid has no point in the sliver: its violations are the shipped network's.
  const StateGrid g = PaperFullGrid(cfg.problem, Axis::kX, cfg.verify.full_roi_resolution);
  for (const auto& x : GridViolations(p, net, g)) ASSERT_FALSE(x(0) > kSliverLo - 0.002 && x(0) < kSliverHi + 0.002);
  // Inside it every state violates, and none is in a safe box.
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> u01(0, 1);
  AxisD D(p, net);
  std::vector<Eigen::VectorXd> inside;
  for (int k = 0; k < 20000; ++k) {
    Eigen::VectorXd x = p.roi_lo + (p.roi_hi - p.roi_lo).cwiseProduct(Eigen::Vector4d(u01(rng), u01(rng), u01(rng), u01(rng)));
    x(0) = kSliverLo + 0.0005 + (kSliverHi - kSliverLo - 0.001) * u01(rng);
    ASSERT_GE(D(x), 0) << "the sliver network does not violate at pbar_x " << x(0);
    inside.push_back(x);
  }
  EXPECT_EQ(InSafeBoxes(r, inside), 0);
  // The certificate leaves at least the sliver's volume (0.3 % of the RoI) not safe.
  EXPECT_GE(r.violating_volume + r.undecided_volume, (kSliverHi - kSliverLo - 0.001) / 2);
}

TEST(CertifySoundness, HugeWeightsStaySound) {
  const BadNetwork b(HugeWeightNetwork);
  EXPECT_GT(b.Check().violations, 0);
  EXPECT_NEAR(b.r.SafeFraction() + b.r.ViolatingFraction() + b.r.UndecidedFraction(), 1.0, 1e-12);
}

}  // namespace
}  // namespace isim::policy::method
