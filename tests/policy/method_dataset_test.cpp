// Dataset search: every kept point meets the condition, exclusions are counted exactly.
#include <cmath>

#include <gtest/gtest.h>

#include "isim/policy/method/dataset.hpp"
#include "isim/policy/method/paper_ibvs.hpp"
#include "isim/base/errors.hpp"
#include "toy_problems.hpp"

namespace isim::policy::method {
namespace {

// Independent D of the case study (Eq. derived_Lyapunov), from the dataset's columns.
double CaseD(Axis axis, const Eigen::VectorXd& x, double u) {
  if (axis == Axis::kX) return x(0) * (-u / x(2) + x(1) * x(0) / x(2) - (1 + x(0) * x(0)) * x(3));
  return x(0) * (-u / x(2) + x(1) * x(0) / x(2) - x(4) * x(0) * x(3));
}

TEST(SearchDataset, CaseStudyGridPointsMeetConditionAndPbarZeroIsCounted) {
  const PaperIbvsProblemConfig pc;
  for (Axis axis : {Axis::kX, Axis::kY}) {
    const Problem p = MakePaperIbvsProblem(pc, axis);
    DatasetConfig cfg;
    cfg.sampling = "grid";
    cfg.grid = {21, 4, 6, 3, 3};  // 21 pbar values: pbar = 0 is on the grid
    cfg = AxisDatasetConfig(cfg, axis);
    const Dataset d = SearchDataset(p, cfg, 1);
    long long total = 1;
    for (int c : cfg.grid) total *= c;
    EXPECT_EQ(d.sampled, total);
    EXPECT_EQ(d.excluded_equilibrium, total / 21) << "one pbar = 0 state per other combination";
    EXPECT_EQ(d.excluded_infeasible + d.excluded_inexact, 0) << "bounds never bind in the RoI";
    EXPECT_EQ(d.kept + d.excluded(), d.sampled);
    for (Eigen::Index j = 0; j < d.x.cols(); ++j) {
      const Eigen::VectorXd x = d.x.col(j);
      const double D = CaseD(axis, x, d.u(0, j)), W = x(0) * x(0);
      ASSERT_LT(D, 0) << AxisName(axis) << " point " << j;
      ASSERT_LE(std::abs(D + pc.eta * W), cfg.solver.tolerance * std::max(1.0, pc.eta * W))
          << AxisName(axis) << " point " << j;
      EXPECT_NEAR(d.D(j), D, 1e-12 * std::max(1.0, std::abs(D)));
    }
  }
}

TEST(SearchDataset, TightInputBoundsExcludeExactlyTheStatesAHandCountExcludes) {
  // With |v_x| <= 15 m/s the bound binds; classify every grid state by hand from the closed-form
  // input u* and the affine D, and compare with the solver's counts.
  PaperIbvsProblemConfig pc;
  pc.input_bounds.v_x_mps = {-15, 15};
  const Problem p = MakePaperIbvsProblem(pc, Axis::kX);
  DatasetConfig cfg;
  cfg.sampling = "grid";
  cfg.grid = {40, 5, 12, 5};
  long long exact = 0, inexact = 0, infeasible = 0;
  for (int i3 = 0; i3 < 5; ++i3)
    for (int i2 = 0; i2 < 12; ++i2)
      for (int i1 = 0; i1 < 5; ++i1)
        for (int i0 = 0; i0 < 40; ++i0) {
          const double pb = -1 + 2.0 * i0 / 39, vz = 0.1 + 14.9 * i1 / 4, cz = 0.5 + 49.5 * i2 / 11,
                       w = -0.2 + 0.4 * i3 / 4;
          const double ustar = vz * pb + 2 * pb * cz - cz * (1 + pb * pb) * w;
          if (std::abs(ustar) <= 15) {
            ++exact;
            continue;
          }
          const double ub = ustar > 0 ? 15 : -15;
          const double D = pb * (-ub / cz + vz * pb / cz - (1 + pb * pb) * w);
          (D < 0 ? inexact : infeasible)++;
        }
  Dataset d = SearchDataset(p, cfg, 1);
  EXPECT_EQ(d.kept, exact);
  EXPECT_EQ(d.excluded_inexact, inexact);
  EXPECT_EQ(d.excluded_infeasible, infeasible);
  EXPECT_GT(inexact, 0);
  EXPECT_GT(infeasible, 0);
  // "keep": the bound-limited states stay, still with D < 0.
  cfg.inexact = "keep";
  d = SearchDataset(p, cfg, 1);
  EXPECT_EQ(d.kept, exact + inexact);
  EXPECT_EQ(d.kept_inexact, inexact);
  EXPECT_TRUE((d.D.array() < 0).all());
}

TEST(SearchDataset, NonlinearToyDatasetMeetsCondition) {
  const Problem p = testing::TwoInputProblem(0.5);
  DatasetConfig cfg;
  cfg.samples = 2000;
  const Dataset d = SearchDataset(p, cfg, 3, 2);
  EXPECT_EQ(d.kept + d.excluded(), 2000);
  EXPECT_GT(d.kept, 1990);
  for (Eigen::Index j = 0; j < d.x.cols(); ++j) {
    const Eigen::VectorXd x = d.x.col(j), u = d.u.col(j);
    ASSERT_TRUE(MeetsCondition(testing::TwoInputD(x, u), x.squaredNorm(), p.eta, cfg.solver.tolerance));
  }
}

TEST(SearchDataset, SameSeedSameBytesAnyThreadCount) {
  const Problem p = MakePaperIbvsProblem(PaperIbvsProblemConfig{}, Axis::kY);
  DatasetConfig cfg;
  cfg.samples = 3000;
  const std::string a = DatasetToCsv(SearchDataset(p, cfg, 42, 1), p.name);
  const std::string b = DatasetToCsv(SearchDataset(p, cfg, 42, 2), p.name);
  const std::string c = DatasetToCsv(SearchDataset(p, cfg, 43, 2), p.name);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(SearchDataset, CsvRoundTripIsExact) {
  const Problem p = testing::TwoInputProblem(0.5);
  DatasetConfig cfg;
  cfg.samples = 300;
  const Dataset d = SearchDataset(p, cfg, 9);
  const Dataset r = DatasetFromCsv(DatasetToCsv(d, p.name), "mem");
  EXPECT_EQ(r.state_names, p.state_names);
  EXPECT_EQ(r.input_names, p.input_names);
  EXPECT_TRUE((r.x.array() == d.x.array()).all());
  EXPECT_TRUE((r.u.array() == d.u.array()).all());
  EXPECT_TRUE((r.D.array() == d.D.array()).all());
  EXPECT_EQ(r.sampled, d.sampled);
  EXPECT_EQ(r.excluded_infeasible, d.excluded_infeasible);
  EXPECT_THROW(DatasetFromCsv("a,b\n1,2\n", "bad.csv"), InputError);
}

TEST(SearchDataset, LogSpacedStateHasLogUniformDensity) {
  const Problem p = MakePaperIbvsProblem(PaperIbvsProblemConfig{}, Axis::kX);
  DatasetConfig cfg;
  cfg.samples = 20000;
  cfg.log_spaced = {"c_z_m"};
  const Dataset d = SearchDataset(p, cfg, 5);
  // log-uniform on [0.5, 50]: P(c_z < 5) = log(10) / log(100) = 0.5 (uniform would give 0.091).
  const double frac = (d.x.row(2).array() < 5.0).cast<double>().mean();
  EXPECT_NEAR(frac, 0.5, 0.02);
  cfg.log_spaced = {"pbar_x"};  // lo <= 0: no logarithm
  EXPECT_THROW(SearchDataset(p, cfg, 5), InputError);
  cfg.log_spaced = {"no_such_state"};
  EXPECT_THROW(SearchDataset(p, cfg, 5), InputError);
}

}  // namespace
}  // namespace isim::policy::method
