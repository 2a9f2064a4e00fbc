// The branch and bound (certify.hpp) on policies whose answer is known in closed form, its
// refusals, and its bookkeeping (excluded set, fractions, regions, independence of --jobs).
#include <cmath>

#include <gtest/gtest.h>

#include "certify_fixtures.hpp"
#include "isim/base/errors.hpp"

namespace isim::policy::method {
namespace {

// u = k pbar_y c_z on the y axis: D_y = pbar_y^2 (v_z / c_z - k - pbar_x omega_y), so the sign
// of D is that of g = v_z / c_z - k - pbar_x omega_y everywhere off pbar_y = 0.
PolicyBoundFactory ProportionalPolicy(double k) {
  return [k]() -> PolicyBound {
    return [k](const StateBox& box, std::vector<InputEnclosure>* u) {
      u->resize(1);
      InputEnclosure& e = (*u)[0];
      e.form = Affine(k) * box.Variable(0) * box.Variable(2);
      e.range = Intersect(e.form.Range(), Interval(k) * box.Range(0) * box.Range(2));
      e.lower = e.upper = e.form;
      e.lower.c = e.form.c - Interval(e.form.e);
      e.upper.c = e.form.c + Interval(e.form.e);
      e.lower.e = e.upper.e = 0;
    };
  };
}

// g's extremes over a box of the y problem (states pbar_y, v_z, c_z, omega_y, pbar_x).
long double GMax(const CertifyResult& r, int node, double k) {
  const double *lo = r.lo(node), *hi = r.hi(node);
  long double min_pw = 1e300L;
  for (double px : {lo[4], hi[4]})
    for (double w : {lo[3], hi[3]}) min_pw = std::min(min_pw, static_cast<long double>(px) * w);
  return static_cast<long double>(hi[1]) / lo[2] - k - min_pw;
}
long double GMin(const CertifyResult& r, int node, double k) {
  const double *lo = r.lo(node), *hi = r.hi(node);
  long double max_pw = -1e300L;
  for (double px : {lo[4], hi[4]})
    for (double w : {lo[3], hi[3]}) max_pw = std::max(max_pw, static_cast<long double>(px) * w);
  return static_cast<long double>(lo[1]) / hi[2] - k - max_pw;
}

// The exact volume fraction of {g >= 0}: for a = k + pbar_x omega_y the (c_z, v_z) area with
// v_z >= a c_z is closed form; averaged over pbar_x, omega_y by a fine midpoint rule.
double ViolatingFraction(double k) {
  const int N = 2000;
  double sum = 0;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) {
      const double px = -1 + 2 * (i + 0.5) / N, w = -0.2 + 0.4 * (j + 0.5) / N, a = k + px * w;
      // v in [0.1, 15], c in [0.5, 50]; a c >= 0.5 a > 0.1 here, so v runs from a c to 15.
      const double c1 = std::min(50.0, 15.0 / a);
      if (c1 > 0.5) sum += 15 * (c1 - 0.5) - 0.5 * a * (c1 * c1 - 0.25);
    }
  return sum / (static_cast<double>(N) * N) / (14.9 * 49.5);
}

Problem YProblem() { return MakePaperIbvsProblem(PaperIbvsProblemConfig{}, Axis::kY); }

CertifyOptions Options(int depth) {
  CertifyOptions o;
  o.max_depth = depth;
  o.jobs = 2;
  return o;
}

TEST(Certify, ProportionalPolicyIsCertifiedAsItsClosedFormSays) {
  const Problem p = YProblem();
  const double k = 2.0;
  const CertifyResult r = Certify(p, ProportionalPolicy(k), Options(22));
  long long safe = 0, violating = 0;
  for (std::size_t i = 0; i < r.nodes.size(); ++i) {
    const CertifyNode& nd = r.nodes[i];
    if (nd.child >= 0) continue;
    if (nd.status == BoxStatus::kSafe) {
      ++safe;
      ASSERT_LT(GMax(r, static_cast<int>(i), k), 0) << "a safe box holds states with D >= 0";
    } else if (nd.status == BoxStatus::kViolating) {
      ++violating;
      ASSERT_GE(GMin(r, static_cast<int>(i), k), 0) << "a violating box holds states with D < 0";
    }
  }
  EXPECT_GT(safe, 0);
  EXPECT_GT(violating, 0);
  const double truth = ViolatingFraction(k);
  EXPECT_GT(truth, 0.05);
  EXPECT_LE(r.ViolatingFraction(), truth + 1e-6);
  EXPECT_GE(r.ViolatingFraction() + r.UndecidedFraction(), truth - 1e-6);
  EXPECT_LT(r.UndecidedFraction(), 0.02);
  EXPECT_NEAR(r.SafeFraction() + r.ViolatingFraction() + r.UndecidedFraction(), 1.0, 1e-12);
  // The excluded strip |pbar_y| < epsilon is epsilon of the RoI (pbar_y spans [-1, 1]).
  EXPECT_NEAR(r.excluded_volume, r.epsilon, 1e-15);
  EXPECT_NEAR(r.safe_volume + r.violating_volume + r.undecided_volume + r.excluded_volume, 1.0, 1e-12);
  // {g >= 0} does not depend on pbar_y: one region on each side of the excluded strip, from
  // its edge to |pbar_y| = 1.
  EXPECT_GE(r.regions, 2);
  EXPECT_EQ(r.nonsafe.min_distance, r.epsilon);
  EXPECT_EQ(r.nonsafe.max_distance, 1.0);
  EXPECT_EQ(r.violating.bbox_lo(0), -1.0);
  EXPECT_EQ(r.violating.bbox_hi(0), 1.0);
}

TEST(Certify, AllSafeAndAllViolatingPoliciesAreExact) {
  const Problem p = YProblem();
  // k = 40: g <= 15 / 0.5 - 40 + 0.2 < 0 everywhere; k = -1: g >= 0.1 / 50 + 1 - 0.2 > 0.
  const CertifyResult safe = Certify(p, ProportionalPolicy(40.0), Options(20));
  EXPECT_EQ(safe.SafeFraction(), 1.0);
  EXPECT_EQ(safe.nonsafe.boxes, 0);
  const CertifyResult bad = Certify(p, ProportionalPolicy(-1.0), Options(20));
  EXPECT_EQ(bad.ViolatingFraction(), 1.0);
  EXPECT_EQ(bad.regions, 2);  // one per side of the excluded strip
}

TEST(Certify, RefusesAProblemWithoutBoundingAndEpsilonOutsideTheRoi) {
  Problem p = YProblem();
  CertifyOptions o = Options(4);
  o.epsilon = 1.5;
  try {
    Certify(p, ProportionalPolicy(2), o);
    ADD_FAILURE() << "accepted epsilon 1.5";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("outside the RoI"), std::string::npos) << e.what();
  }
  o.epsilon = 0;
  EXPECT_THROW(Certify(p, ProportionalPolicy(2), o), InputError);
  p.certify.bound = nullptr;
  try {
    Certify(p, ProportionalPolicy(2), Options(4));
    ADD_FAILURE() << "certified a problem without a bounding of D";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("supplies no bounding of D"), std::string::npos) << e.what();
  }
}

TEST(Certify, ResultDoesNotDependOnJobs) {
  const PolicyFile file = LoadPolicyFile(testing::kShippedPolicy);
  const PaperIbvsConfig cfg = ConfigFromPolicy(file);
  PaperCertifyOptions o;
  o.certify.max_depth = 12;
  o.certify.jobs = 1;
  const CertifyResult a = CertifyPaperAxis(file, cfg, Axis::kY, o);
  o.certify.jobs = 3;
  const CertifyResult b = CertifyPaperAxis(file, cfg, Axis::kY, o);
  ASSERT_EQ(a.nodes.size(), b.nodes.size());
  EXPECT_EQ(a.boxes, b.boxes);
  for (std::size_t i = 0; i < a.nodes.size(); ++i) {
    ASSERT_EQ(a.nodes[i].child, b.nodes[i].child);
    ASSERT_EQ(a.nodes[i].split_dim, b.nodes[i].split_dim);
    ASSERT_EQ(a.nodes[i].status, b.nodes[i].status);
  }
  EXPECT_EQ(a.safe_volume, b.safe_volume);
  EXPECT_EQ(a.undecided_volume, b.undecided_volume);
  EXPECT_GT(a.SafeFraction(), 0.5);
}

TEST(Certify, TimeLimitLeavesTheRestUndecided) {
  CertifyOptions o = Options(30);
  o.time_limit_s = 1e-9;
  const CertifyResult r = Certify(YProblem(), ProportionalPolicy(2), o);
  EXPECT_TRUE(r.time_limit_reached);
  EXPECT_EQ(r.UndecidedFraction(), 1.0);
  EXPECT_EQ(r.boxes_evaluated, 0);
}

}  // namespace
}  // namespace isim::policy::method
