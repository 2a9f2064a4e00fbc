// The input search of Eq. searchingdatacondition on problems with known answers.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "isim/policy/method/paper_ibvs.hpp"
#include "isim/policy/method/solver.hpp"
#include "isim/base/errors.hpp"
#include "toy_problems.hpp"

namespace isim::policy::method {
namespace {

using testing::CosProblem;
using testing::SinhProblem;
using testing::TwoInputD;
using testing::TwoInputProblem;

TEST(SolveInput, CaseStudyAffineInputMatchesClosedForm) {
  // D_x = pbar (-u/c_z + v_z pbar/c_z - (1 + pbar^2) w) = -eta pbar^2 solved by hand:
  // u* = v_z pbar + eta pbar c_z - c_z (1 + pbar^2) w.
  const PaperIbvsProblemConfig cfg;
  const Problem p = MakePaperIbvsProblem(cfg, Axis::kX);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> pb(-1, 1), vz(0.1, 15), cz(0.5, 50), w(-0.2, 0.2);
  ProblemWorkspace ws;
  SolverConfig sc;
  for (int k = 0; k < 500; ++k) {
    Eigen::VectorXd x(4);
    x << pb(rng), vz(rng), cz(rng), w(rng);
    const SolveResult r = SolveInput(p, x, sc, k, &ws);
    const double expect = x(1) * x(0) + 2.0 * x(0) * x(2) - x(2) * (1 + x(0) * x(0)) * x(3);
    ASSERT_EQ(r.status, SolveStatus::kExact) << k;
    EXPECT_NEAR(r.u(0), expect, 1e-6 * std::max(1.0, std::abs(expect))) << k;
    EXPECT_TRUE(MeetsCondition(r.D, r.W, p.eta, sc.tolerance));
  }
}

TEST(SolveInput, NonlinearToyMatchesAsinhAndClassifiesBoundLimitedStates) {
  const double eta = 1.0, u_max = 2.0;
  const Problem p = SinhProblem(eta, u_max, 5.0);
  ProblemWorkspace ws;
  SolverConfig sc;
  for (int k = 0; k <= 100; ++k) {
    Eigen::VectorXd x = Eigen::VectorXd::Constant(1, -5.0 + 0.1 * k);
    const double xv = x(0);
    const SolveResult r = SolveInput(p, x, sc, k, &ws);
    if (std::abs(xv) < 1e-12) {
      EXPECT_EQ(r.status, SolveStatus::kEquilibrium);
    } else if (std::abs((1 + eta) * xv) <= std::sinh(u_max)) {
      ASSERT_EQ(r.status, SolveStatus::kExact) << "x = " << xv;
      EXPECT_NEAR(r.u(0), std::asinh((1 + eta) * xv), 1e-7) << "x = " << xv;
      const double D = xv * (xv - std::sinh(r.u(0)));  // independent D
      EXPECT_LT(D, 0);
      EXPECT_LE(std::abs(D + eta * xv * xv), sc.tolerance * std::max(1.0, eta * xv * xv));
    } else if (std::abs(xv) < std::sinh(u_max)) {
      // The bound binds; the best the box allows still has D < 0.
      ASSERT_EQ(r.status, SolveStatus::kInexact) << "x = " << xv;
      EXPECT_NEAR(r.u(0), xv > 0 ? u_max : -u_max, 1e-9);
      EXPECT_LT(r.D, 0);
    } else {
      EXPECT_EQ(r.status, SolveStatus::kInfeasible) << "x = " << xv;
    }
  }
}

TEST(SolveInput, NonMonotoneToyLeavesStationaryCentre) {
  // Centre u = pi: dD/du = 0 there, so the bracketing fallback has to find cos u = -eta.
  const Problem p = CosProblem(0.5);
  ProblemWorkspace ws;
  SolverConfig sc;
  for (double xv : {-2.0, -0.7, 0.01, 0.3, 1.9}) {
    const Eigen::VectorXd x = Eigen::VectorXd::Constant(1, xv);
    const SolveResult r = SolveInput(p, x, sc, 3, &ws);
    ASSERT_EQ(r.status, SolveStatus::kExact) << xv;
    EXPECT_NEAR(std::cos(r.u(0)), -0.5, 1e-8 / std::min(1.0, xv * xv)) << xv;
    EXPECT_GE(r.u(0), 0);
    EXPECT_LE(r.u(0), 2 * M_PI);
  }
  // eta = 1.5: cos u = -1.5 has no solution; the minimiser of |D + eta W| is u = pi, D = -x^2.
  const Problem q = CosProblem(1.5);
  const SolveResult r = SolveInput(q, Eigen::VectorXd::Constant(1, 0.8), sc, 4, &ws);
  EXPECT_EQ(r.status, SolveStatus::kInexact);
  EXPECT_NEAR(r.D, -0.64, 1e-9);
}

TEST(SolveInput, TwoCoupledNonlinearInputsSolvedToTolerance) {
  const Problem p = TwoInputProblem(1.0);
  ProblemWorkspace ws;
  SolverConfig sc;
  int exact = 0, total = 0;
  for (int i = 0; i <= 20; ++i)
    for (int j = 0; j <= 20; ++j) {
      Eigen::VectorXd x(2);
      x << -1 + 0.1 * i, -1 + 0.1 * j;
      if (x.norm() < 1e-12) continue;
      const SolveResult r = SolveInput(p, x, sc, static_cast<std::uint64_t>(i * 21 + j), &ws);
      ++total;
      ASSERT_TRUE((r.u.array() >= p.u_lo.array()).all() && (r.u.array() <= p.u_hi.array()).all());
      if (r.status != SolveStatus::kExact) continue;
      ++exact;
      const double D = TwoInputD(x, r.u), W = x.squaredNorm();
      EXPECT_TRUE(MeetsCondition(D, W, p.eta, sc.tolerance))
          << "x = (" << x(0) << ", " << x(1) << "): D = " << D << ", W = " << W;
    }
  // u1^3 spans [-8, 8]: D + eta W has a root for every state of this RoI.
  EXPECT_EQ(exact, total);
}

TEST(SolveInput, InfeasibleWhenNoInputMakesDNegative) {
  // x' = x + u^2: for x > 0 every u gives D = x^2 + x u^2 > 0.
  Problem p = SinhProblem(1.0, 1.0, 1.0);
  p.f = [](const Eigen::VectorXd& x, const Eigen::VectorXd& u, Eigen::VectorXd* xd) {
    (*xd)(0) = x(0) + u(0) * u(0);
  };
  ProblemWorkspace ws;
  SolverConfig sc;
  EXPECT_EQ(SolveInput(p, Eigen::VectorXd::Constant(1, 0.5), sc, 1, &ws).status,
            SolveStatus::kInfeasible);
  // For x = -0.5, D = 0.25 - 0.5 u^2 = -0.25 needs u^2 = 1: at the bound, exact.
  const SolveResult r = SolveInput(p, Eigen::VectorXd::Constant(1, -0.5), sc, 1, &ws);
  EXPECT_EQ(r.status, SolveStatus::kExact);
  EXPECT_NEAR(std::abs(r.u(0)), 1.0, 1e-9);
}

TEST(ValidateProblem, RejectsBadProblems) {
  Problem p = SinhProblem(1.0, 2.0, 5.0);
  EXPECT_NO_THROW(ValidateProblem(p));
  Problem q = p;
  q.eta = 0;
  EXPECT_THROW(ValidateProblem(q), InputError);
  q = p;
  q.roi_hi(0) = q.roi_lo(0);
  EXPECT_THROW(ValidateProblem(q), InputError);
  q = p;
  q.W = [](const Eigen::VectorXd& x) { return -x(0) * x(0); };
  EXPECT_THROW(ValidateProblem(q), InputError);
  q = p;
  q.W = [](const Eigen::VectorXd&) { return 0.0; };  // zero where V > 0
  EXPECT_THROW(ValidateProblem(q), InputError);
  q = p;
  q.dVdx = [](const Eigen::VectorXd& x, Eigen::VectorXd* g) { (*g)(0) = 2 * x(0); };
  EXPECT_THROW(ValidateProblem(q), InvariantError);  // a bug in the problem's code
}

}  // namespace
}  // namespace isim::policy::method
