// The moving world against closed forms: the weave is its sinusoid, the random walk has the
// moments of the Gaussian random walk it implements (velocity steps of sigma dt, position its
// sum), the gusts the moments and autocorrelation of a random-phase sum of sinusoids with
// frequencies uniform in their band; the seed decides everything. Statistical tolerances are
// 5 standard errors of the estimate at the sample size used, from the same theory.
#include "isim/sim/environment.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "isim/base/errors.hpp"

namespace isim::sim {
namespace {

constexpr double kTwoPi = 2 * M_PI;
const Eigen::Vector3d kStart_m(40, -4, -12);
// Rounding allowance on positions of up to ~100 m (about 50 ulp).
constexpr double kRound_m = 1e-12;

TargetMotionConfig WeaveConfig() {
  TargetMotionConfig c;
  c.type = "weave";
  c.velocity_ned_mps = {1.0, 0.5, 0.0};
  c.weave_axis_ned = {0, 3, 4};  // not unit: the model normalises it to (0, 0.6, 0.8)
  c.weave_amplitude_m = 2.0;
  c.weave_frequency_hz = 0.3;
  return c;
}

// A random walk whose speed cap is never reached, so its moments are those of the uncapped walk.
TargetMotionConfig FreeWalkConfig() {
  TargetMotionConfig c;
  c.type = "random_walk";
  c.velocity_ned_mps = {1.0, -2.0, 0.5};
  c.random_walk_accel_sigma_mps2 = 1.5;
  c.random_walk_step_s = 0.1;
  c.max_speed_mps = 1e9;
  return c;
}

GustConfig Gusts(double min_frequency_hz, double max_frequency_hz, int components) {
  GustConfig g;
  g.type = "sinusoids";
  g.sigma_mps = {1.5, 1.5, 0.5};
  g.min_frequency_hz = min_frequency_hz;
  g.max_frequency_hz = max_frequency_hz;
  g.components = components;
  return g;
}

// E[w^4] / sigma^4 of one axis of the gust at a fixed time over seeds: a sum of n independent
// terms a sin(phase), phase uniform, a^2 = 2 sigma^2 / n (E sin^2 = 1/2, E sin^4 = 3/8).
double GustFourthMomentOverSigma4(int n) { return 3.0 - 1.5 / n; }

// --- Target motion -------------------------------------------------------------------------

// The default config is a target that stays where it starts, whatever the time and seed.
TEST(TargetMotion, DefaultConfigIsAStaticTarget) {
  for (std::uint64_t seed : {1, 2}) {
    const TargetMotion m(TargetMotionConfig{}, kStart_m, 10.0, seed);
    for (double t_s : {-1.0, 0.0, 0.37, 5.0, 100.0}) {
      EXPECT_EQ(m.Position(t_s), kStart_m) << t_s;
      EXPECT_EQ(m.Velocity(t_s), Eigen::Vector3d::Zero()) << t_s;
    }
  }
}

TEST(TargetMotion, ConstantVelocityTargetMovesOnAStraightLine) {
  TargetMotionConfig c;
  c.type = "constant_velocity";
  c.velocity_ned_mps = {-1.0, 2.0, 0.25};
  const TargetMotion m(c, kStart_m, 10.0, 1);
  for (double t_s = 0; t_s <= 20; t_s += 0.7) {
    EXPECT_LT((m.Position(t_s) - (kStart_m + c.velocity_ned_mps * t_s)).norm(), kRound_m) << t_s;
    EXPECT_EQ(m.Velocity(t_s), c.velocity_ned_mps) << t_s;
  }
}

// p(t) = p0 + v t + u A sin(2 pi f t) with u the unit weave axis; v(t) its derivative.
TEST(TargetMotion, WeaveIsItsAnalyticSinusoid) {
  const TargetMotionConfig c = WeaveConfig();
  const TargetMotion m(c, kStart_m, 10.0, 1);
  const Eigen::Vector3d u(0, 0.6, 0.8);
  const double w_radps = kTwoPi * c.weave_frequency_hz, a_m = c.weave_amplitude_m;
  for (double t_s = 0; t_s <= 10; t_s += 0.01) {
    const Eigen::Vector3d p_m = kStart_m + c.velocity_ned_mps * t_s + u * a_m * std::sin(w_radps * t_s);
    const Eigen::Vector3d v_mps = c.velocity_ned_mps + u * a_m * w_radps * std::cos(w_radps * t_s);
    EXPECT_LT((m.Position(t_s) - p_m).norm(), kRound_m) << t_s;
    EXPECT_LT((m.Velocity(t_s) - v_mps).norm(), 1e-12) << t_s;
  }
  // A quarter period in, the target is a full amplitude off its mean track.
  const double quarter_s = 0.25 / c.weave_frequency_hz;
  EXPECT_NEAR((m.Position(quarter_s) - kStart_m - c.velocity_ned_mps * quarter_s).norm(), a_m, kRound_m);
}

// Central differences of the position: truncation error A w^3 h^2 / 6, rounding ~eps |p| / h.
TEST(TargetMotion, WeaveVelocityIsTheDerivativeOfItsPosition) {
  const TargetMotionConfig c = WeaveConfig();
  const TargetMotion m(c, kStart_m, 10.0, 1);
  const double h_s = 1e-4, w_radps = kTwoPi * c.weave_frequency_hz;
  const double p_max_m = 60, eps = std::numeric_limits<double>::epsilon();
  const double tol_mps = c.weave_amplitude_m * std::pow(w_radps, 3) * h_s * h_s / 6 + 4 * eps * p_max_m / (2 * h_s);
  for (double t_s = 0.05; t_s <= 10; t_s += 0.05) {
    const Eigen::Vector3d fd_mps = (m.Position(t_s + h_s) - m.Position(t_s - h_s)) / (2 * h_s);
    EXPECT_LT((fd_mps - m.Velocity(t_s)).cwiseAbs().maxCoeff(), tol_mps) << t_s;
  }
}

// Without acceleration noise the walk keeps its initial velocity: a straight line.
TEST(TargetMotion, RandomWalkWithoutNoiseIsConstantVelocity) {
  TargetMotionConfig c = FreeWalkConfig();
  c.random_walk_accel_sigma_mps2 = 0;
  const TargetMotion m(c, kStart_m, 20.0, 3);
  for (double t_s = 0; t_s <= 25; t_s += 0.33) {
    // Up to 250 knots summed: rounding of up to 250 times that of one position.
    EXPECT_LT((m.Position(t_s) - (kStart_m + c.velocity_ned_mps * t_s)).norm(), 250 * kRound_m) << t_s;
    EXPECT_EQ(m.Velocity(t_s), c.velocity_ned_mps) << t_s;
  }
}

// Within a step the velocity is constant and the position moves at exactly that velocity.
TEST(TargetMotion, RandomWalkVelocityIsPiecewiseConstantAndItsPositionsDerivative) {
  const TargetMotionConfig c = FreeWalkConfig();
  const double dt_s = c.random_walk_step_s;
  const TargetMotion m(c, kStart_m, 10.0, 4);
  for (int k = 0; k < 100; ++k) {
    const double t0_s = (k + 0.25) * dt_s, t1_s = (k + 0.75) * dt_s;
    EXPECT_EQ(m.Velocity(t0_s), m.Velocity(t1_s)) << k;
    const Eigen::Vector3d fd_mps = (m.Position(t1_s) - m.Position(t0_s)) / (t1_s - t0_s);
    EXPECT_LT((fd_mps - m.Velocity(t0_s)).norm(), 2 * kRound_m / (t1_s - t0_s)) << k;
  }
}

// At every step boundary the velocity jumps but the position does not: from 1 ns before to
// 1 ns after, it moves no more than 2 ns at the larger of the two speeds (plus rounding).
TEST(TargetMotion, RandomWalkPositionIsContinuousAtStepBoundaries) {
  const TargetMotionConfig c = FreeWalkConfig();
  const double dt_s = c.random_walk_step_s, eps_s = 1e-9;
  const TargetMotion m(c, kStart_m, 10.0, 5);
  int jumps = 0;
  for (int k = 1; k <= 100; ++k) {
    const double t_s = k * dt_s;
    const Eigen::Vector3d v0 = m.Velocity(t_s - eps_s), v1 = m.Velocity(t_s + eps_s);
    const double bound_m = 2 * eps_s * std::max(v0.norm(), v1.norm()) + 2 * kRound_m;
    EXPECT_LT((m.Position(t_s + eps_s) - m.Position(t_s - eps_s)).norm(), bound_m) << k;
    jumps += v0 != v1;
  }
  EXPECT_EQ(jumps, 100);  // the test crosses real discontinuities of the velocity
}

// Over seeds, the velocity of step k is v0 + sigma dt (n_0 + ... + n_{k-1}), n_i ~ N(0, I):
// mean v0, variance k (sigma dt)^2 per axis, axes independent. Gaussian, so the sample second
// moment about the true mean has standard error var sqrt(2 / M), the cross moment of two
// axes var / sqrt(M).
TEST(TargetMotion, RandomWalkVelocityVarianceGrowsLinearlyWithSteps) {
  const TargetMotionConfig c = FreeWalkConfig();
  const double dt_s = c.random_walk_step_s, sigma_step_mps = c.random_walk_accel_sigma_mps2 * dt_s;
  const int seeds = 4000;
  const std::vector<int> steps = {1, 10, 60};
  std::vector<Eigen::Vector3d> sum(steps.size(), Eigen::Vector3d::Zero()), sum2 = sum, cross = sum;
  for (int s = 0; s < seeds; ++s) {
    const TargetMotion m(c, kStart_m, 10.0, 1000 + s);
    for (std::size_t i = 0; i < steps.size(); ++i) {
      const Eigen::Vector3d dv = m.Velocity((steps[i] + 0.5) * dt_s) - c.velocity_ned_mps;
      sum[i] += dv;
      sum2[i] += dv.cwiseProduct(dv);
      cross[i] += Eigen::Vector3d(dv.x() * dv.y(), dv.y() * dv.z(), dv.z() * dv.x());
    }
  }
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const double var = steps[i] * sigma_step_mps * sigma_step_mps;
    for (int ax = 0; ax < 3; ++ax) {
      EXPECT_NEAR(sum[i][ax] / seeds, 0.0, 5 * std::sqrt(var / seeds)) << "step " << steps[i] << " axis " << ax;
      EXPECT_NEAR(sum2[i][ax] / seeds, var, 5 * var * std::sqrt(2.0 / seeds)) << "step " << steps[i] << " axis " << ax;
      EXPECT_NEAR(cross[i][ax] / seeds, 0.0, 5 * var / std::sqrt(seeds)) << "step " << steps[i] << " pair " << ax;
    }
  }
}

// The velocity is a Wiener-like process: Cov(v_j, v_k) = min(j, k) (sigma dt)^2, so the
// correlation between steps 10 and 40 is sqrt(10 / 40) = 1/2. For a Gaussian pair the sample
// mean of x y has standard error sqrt((var_x var_y + cov^2) / M).
TEST(TargetMotion, RandomWalkVelocityAutocovarianceIsTheEarlierStepsVariance) {
  const TargetMotionConfig c = FreeWalkConfig();
  const double dt_s = c.random_walk_step_s, s2 = std::pow(c.random_walk_accel_sigma_mps2 * dt_s, 2);
  const int seeds = 4000, j = 10, k = 40;
  Eigen::Vector3d sum_xy = Eigen::Vector3d::Zero();
  for (int s = 0; s < seeds; ++s) {
    const TargetMotion m(c, kStart_m, 10.0, 9000 + s);
    const Eigen::Vector3d x = m.Velocity((j + 0.5) * dt_s) - c.velocity_ned_mps;
    const Eigen::Vector3d y = m.Velocity((k + 0.5) * dt_s) - c.velocity_ned_mps;
    sum_xy += x.cwiseProduct(y);
  }
  const double cov = std::min(j, k) * s2, se = std::sqrt((j * s2 * k * s2 + cov * cov) / seeds);
  for (int ax = 0; ax < 3; ++ax) EXPECT_NEAR(sum_xy[ax] / seeds, cov, 5 * se) << ax;
}

// Along one long walk, the velocity steps divided by sigma dt are independent standard normal
// draws: mean 0 (standard error 1 / sqrt(n)), variance 1 (sqrt(2 / n)), fourth moment 3 (of a
// normal; standard error sqrt((105 - 9) / n)), and no correlation between one step and the
// next or five later (1 / sqrt(n)).
TEST(TargetMotion, RandomWalkVelocityStepsAreIndependentWhiteNoise) {
  const TargetMotionConfig c = FreeWalkConfig();
  const double dt_s = c.random_walk_step_s, sigma_step_mps = c.random_walk_accel_sigma_mps2 * dt_s;
  const int steps = 10000;
  const TargetMotion m(c, kStart_m, steps * dt_s, 11);
  std::vector<double> z;  // the three axes' steps, one axis after the other
  for (int ax = 0; ax < 3; ++ax)
    for (int k = 0; k < steps; ++k)
      z.push_back((m.Velocity((k + 1.5) * dt_s)[ax] - m.Velocity((k + 0.5) * dt_s)[ax]) / sigma_step_mps);
  const double n = z.size();
  double sum = 0, sum2 = 0, sum4 = 0;
  for (double x : z) sum += x, sum2 += x * x, sum4 += x * x * x * x;
  EXPECT_NEAR(sum / n, 0.0, 5 / std::sqrt(n));
  EXPECT_NEAR(sum2 / n, 1.0, 5 * std::sqrt(2 / n));
  EXPECT_NEAR(sum4 / n, 3.0, 5 * std::sqrt(96 / n));
  for (int lag : {1, 5}) {
    double sum_lag = 0;
    int pairs = 0;
    for (int ax = 0; ax < 3; ++ax)
      for (int k = 0; k + lag < steps; ++k, ++pairs) sum_lag += z[ax * steps + k] * z[ax * steps + k + lag];
    EXPECT_NEAR(sum_lag / pairs, 0.0, 5 / std::sqrt(pairs)) << "lag " << lag;
  }
}

// The position at t = (k + s) dt is p0 + v0 t + sigma dt^2 sum_{j<k-1} (k - 1 - j) n_j + s dt (v_k - v0):
// mean p0 + v0 t, variance (sigma dt^2)^2 [(k-1) k (2k-1) / 6 + s k (k-1) + s^2 k] per axis.
TEST(TargetMotion, RandomWalkPositionVarianceIsThatOfTheSummedVelocities) {
  const TargetMotionConfig c = FreeWalkConfig();
  const double dt_s = c.random_walk_step_s;
  const int seeds = 4000, k = 30;
  const double frac = 0.5, t_s = (k + frac) * dt_s;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum2 = sum;
  for (int s = 0; s < seeds; ++s) {
    const TargetMotion m(c, kStart_m, 10.0, 20000 + s);
    const Eigen::Vector3d dp = m.Position(t_s) - (kStart_m + c.velocity_ned_mps * t_s);
    sum += dp;
    sum2 += dp.cwiseProduct(dp);
  }
  const double var = std::pow(c.random_walk_accel_sigma_mps2 * dt_s * dt_s, 2) *
                     ((k - 1.0) * k * (2 * k - 1) / 6 + frac * k * (k - 1) + frac * frac * k);
  for (int ax = 0; ax < 3; ++ax) {
    EXPECT_NEAR(sum[ax] / seeds, 0.0, 5 * std::sqrt(var / seeds)) << ax;
    EXPECT_NEAR(sum2[ax] / seeds, var, 5 * var * std::sqrt(2.0 / seeds)) << ax;
  }
}

// A strong walk with a low cap: the speed reaches the cap and never exceeds it.
TEST(TargetMotion, RandomWalkSpeedNeverExceedsItsCap) {
  TargetMotionConfig c = FreeWalkConfig();
  c.velocity_ned_mps = {1.0, 0.0, 0.0};
  c.random_walk_accel_sigma_mps2 = 5.0;
  c.max_speed_mps = 2.0;
  double fastest_mps = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const TargetMotion m(c, kStart_m, 20.0, seed);
    for (double t_s = 0; t_s <= 25; t_s += 0.05) {
      EXPECT_LE(m.Velocity(t_s).norm(), c.max_speed_mps * (1 + 1e-12)) << "seed " << seed << " t " << t_s;
      fastest_mps = std::max(fastest_mps, m.Velocity(t_s).norm());
    }
  }
  EXPECT_GT(fastest_mps, 0.999 * c.max_speed_mps);
}

// The cap holds from t = 0 too: a walk configured to start faster than its cap starts at the cap.
// A random walk that would start faster than its cap (and fly its first step at that speed) is
// refused, naming the key; one that starts at the cap is not, and stays within it.
TEST(TargetMotion, RandomWalkStartingAboveItsCapIsRefusedAndOneAtItStaysWithin) {
  TargetMotionConfig c = FreeWalkConfig();
  c.velocity_ned_mps = {12.0, 0.0, 0.0};
  c.max_speed_mps = 10.0;
  try {
    const TargetMotion m(c, kStart_m, 5.0, 1);
    ADD_FAILURE() << "accepted a walk starting at 12 m/s with a 10 m/s cap";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.key(), "velocity_ned_mps");
  }
  c.velocity_ned_mps = {6.0, 8.0, 0.0};  // |v| = 10
  const TargetMotion m(c, kStart_m, 5.0, 1);
  for (double t_s = 0; t_s <= 5; t_s += 0.01)
    EXPECT_LE(m.Velocity(t_s).norm(), c.max_speed_mps * (1 + 1e-12)) << t_s;
}

// The walk is generated up to the horizon; after it (from the step that holds the horizon on)
// the last velocity is held and the target moves on a straight line.
TEST(TargetMotion, RandomWalkHoldsItsLastVelocityAfterTheHorizon) {
  const TargetMotionConfig c = FreeWalkConfig();
  const double horizon_s = 3.0, t1_s = horizon_s + 1.5 * c.random_walk_step_s;
  const TargetMotion m(c, kStart_m, horizon_s, 6);
  const Eigen::Vector3d v1 = m.Velocity(t1_s), p1 = m.Position(t1_s);
  for (double t_s = t1_s; t_s <= 30; t_s += 0.37) {
    EXPECT_EQ(m.Velocity(t_s), v1) << t_s;
    EXPECT_LT((m.Position(t_s) - (p1 + v1 * (t_s - t1_s))).norm(), 2 * kRound_m) << t_s;
  }
  EXPECT_NE(m.Velocity(0.5 * horizon_s), v1);  // before the horizon it did walk
}

TEST(TargetMotion, SameSeedGivesTheSameWalkAndAnotherSeedAnother) {
  const TargetMotionConfig c = FreeWalkConfig();
  const TargetMotion a(c, kStart_m, 10.0, 42), b(c, kStart_m, 10.0, 42), other(c, kStart_m, 10.0, 43);
  int differing = 0, samples = 0;
  for (double t_s = 0.05; t_s <= 12; t_s += 0.1, ++samples) {
    EXPECT_EQ(a.Position(t_s), b.Position(t_s)) << t_s;
    EXPECT_EQ(a.Velocity(t_s), b.Velocity(t_s)) << t_s;
    differing += a.Velocity(t_s) != other.Velocity(t_s);
  }
  // Both start at v0; from the second step on, every velocity differs.
  EXPECT_EQ(differing, samples - 1);
}

// --- Wind ----------------------------------------------------------------------------------

// Without gusts, or with gusts of zero strength, the wind is its mean at all times.
TEST(WindModel, WithoutGustsTheWindIsItsMean) {
  const Eigen::Vector3d mean_mps(0, 4, -0.5);
  GustConfig zero = Gusts(0.05, 1.0, 8);
  zero.sigma_mps.setZero();
  for (const GustConfig& g : {GustConfig{}, zero}) {
    const WindModel w(mean_mps, g, 7);
    for (double t_s : {0.0, 0.01, 1.3, 77.0, 1e4}) EXPECT_EQ(w.At(t_s), mean_mps) << g.type << " " << t_s;
  }
}

// Over seeds, the wind at any fixed time has the configured mean and per-axis standard
// deviation, and the axes are uncorrelated. Standard errors: sigma / sqrt(M) for the mean;
// sigma^2 sqrt((E w^4 / sigma^4 - 1) / M) for the second moment; sigma_x sigma_y / sqrt(M) for
// the cross moment of two independent axes.
TEST(WindModel, GustsHaveTheConfiguredMeanAndRmsAtEveryTime) {
  const Eigen::Vector3d mean_mps(0, 4, 0);
  const GustConfig g = Gusts(0.05, 1.0, 8);
  const int seeds = 10000;
  const double k4 = GustFourthMomentOverSigma4(g.components);
  for (double t_s : {0.0, 3.3, 250.0}) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum2 = sum;
    double sum_xy = 0;
    for (int s = 0; s < seeds; ++s) {
      const Eigen::Vector3d d = WindModel(mean_mps, g, 500 + s).At(t_s) - mean_mps;
      sum += d;
      sum2 += d.cwiseProduct(d);
      sum_xy += d.x() * d.y();
    }
    for (int ax = 0; ax < 3; ++ax) {
      const double sigma = g.sigma_mps[ax];
      EXPECT_NEAR(sum[ax] / seeds, 0.0, 5 * sigma / std::sqrt(seeds)) << "t " << t_s << " axis " << ax;
      EXPECT_NEAR(sum2[ax] / seeds, sigma * sigma, 5 * sigma * sigma * std::sqrt((k4 - 1) / seeds))
          << "t " << t_s << " axis " << ax;
    }
    EXPECT_NEAR(sum_xy / seeds, 0.0, 5 * g.sigma_mps.x() * g.sigma_mps.y() / std::sqrt(seeds)) << t_s;
  }
}

// Random phases make the gust stationary with autocorrelation E[cos(2 pi f tau)] over f uniform
// in [f1, f2]: rho(tau) = (sin(2 pi f2 tau) - sin(2 pi f1 tau)) / (2 pi (f2 - f1) tau). The
// sample mean of w(t) w(t + tau) has a variance at most E w^4 (Cauchy-Schwarz). A wide band
// (the default) and a narrow one, whose correlation swings negative at half a period.
TEST(WindModel, GustAutocorrelationIsThatOfItsUniformSpectrum) {
  const int seeds = 20000;
  for (const GustConfig& g : {Gusts(0.05, 1.0, 8), Gusts(0.2, 0.3, 4)}) {
    const double f1 = g.min_frequency_hz, f2 = g.max_frequency_hz;
    const double se = std::sqrt(GustFourthMomentOverSigma4(g.components) / seeds);
    const std::vector<double> lags_s = {0.1, 0.4, 1.0, 2.0};
    const double t_s = 12.5;
    std::vector<Eigen::Vector3d> sum(lags_s.size(), Eigen::Vector3d::Zero());
    for (int s = 0; s < seeds; ++s) {
      const WindModel w(Eigen::Vector3d::Zero(), g, 40000 + s);
      const Eigen::Vector3d w0 = w.At(t_s);
      for (std::size_t i = 0; i < lags_s.size(); ++i) sum[i] += w0.cwiseProduct(w.At(t_s + lags_s[i]));
    }
    for (std::size_t i = 0; i < lags_s.size(); ++i) {
      const double tau_s = lags_s[i];
      const double rho = (std::sin(kTwoPi * f2 * tau_s) - std::sin(kTwoPi * f1 * tau_s)) / (kTwoPi * (f2 - f1) * tau_s);
      for (int ax = 0; ax < 3; ++ax)
        EXPECT_NEAR(sum[i][ax] / seeds / std::pow(g.sigma_mps[ax], 2), rho, 5 * se)
            << "band " << f1 << "-" << f2 << " Hz, tau " << tau_s << " s, axis " << ax;
    }
  }
}

// The gust's rate has mean square sigma^2 E[w^2] = sigma^2 (2 pi)^2 (f1^2 + f1 f2 + f2^2) / 3
// (the spectrum's second moment). Its fourth moment, for the standard error, from the same sum:
// n a^4 (3/8) E[w^4] + 3 n (n-1) (a^2/2)^2 E[w^2]^2, a^2 = 2 sigma^2 / n. Rate by central
// differences (relative error (w h)^2 / 6 < 1e-6).
TEST(WindModel, GustRateRmsIsTheSecondMomentOfItsSpectrum) {
  const GustConfig g = Gusts(0.05, 1.0, 8);
  const double f1 = g.min_frequency_hz, f2 = g.max_frequency_hz, n = g.components;
  const double m2 = std::pow(kTwoPi, 2) * (f2 * f2 * f2 - f1 * f1 * f1) / (3 * (f2 - f1));
  const double m4 = std::pow(kTwoPi, 4) * (std::pow(f2, 5) - std::pow(f1, 5)) / (5 * (f2 - f1));
  const int seeds = 10000;
  const double h_s = 1e-4, t_s = 31.0;
  Eigen::Vector3d sum2 = Eigen::Vector3d::Zero();
  for (int s = 0; s < seeds; ++s) {
    const WindModel w(Eigen::Vector3d::Zero(), g, 70000 + s);
    const Eigen::Vector3d rate = (w.At(t_s + h_s) - w.At(t_s - h_s)) / (2 * h_s);
    sum2 += rate.cwiseProduct(rate);
  }
  for (int ax = 0; ax < 3; ++ax) {
    const double s2 = std::pow(g.sigma_mps[ax], 2), a2 = 2 * s2 / n;
    const double e4 = n * a2 * a2 * 3.0 / 8 * m4 + 3 * n * (n - 1) * a2 * a2 / 4 * m2 * m2;
    const double mean2 = s2 * m2;
    EXPECT_NEAR(sum2[ax] / seeds, mean2, 5 * std::sqrt((e4 - mean2 * mean2) / seeds)) << ax;
  }
}

// One component per axis: a single sinusoid of amplitude sigma sqrt(2), whose frequency lies
// in the band. Over T = 200 s, sampled every 10 ms: |w| never above the amplitude and at
// least amplitude cos(w dt / 2) at the largest sample; mean square within sigma^2 / (w_min T)
// (+ a sample's worth) of sigma^2; sign changes between 2 f1 T - 1 and 2 f2 T + 1.
TEST(WindModel, OneComponentGustIsASinusoidOfRmsSigmaInTheBand) {
  const GustConfig g = Gusts(0.2, 0.3, 1);
  const double f1 = g.min_frequency_hz, f2 = g.max_frequency_hz, span_s = 200, dt_s = 0.01;
  const int samples = static_cast<int>(span_s / dt_s);
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const WindModel w(Eigen::Vector3d::Zero(), g, seed);
    for (int ax = 0; ax < 3; ++ax) {
      const double sigma = g.sigma_mps[ax], amp = sigma * std::sqrt(2.0);
      double peak = 0, sum2 = 0, prev = w.At(0)[ax];
      int crossings = 0;
      for (int i = 0; i < samples; ++i) {
        const double x = w.At(i * dt_s)[ax];
        peak = std::max(peak, std::abs(x));
        sum2 += x * x;
        crossings += (x > 0) != (prev > 0);
        prev = x;
      }
      EXPECT_LE(peak, amp * (1 + 1e-12)) << seed << " " << ax;
      EXPECT_GE(peak, amp * std::cos(kTwoPi * f2 * dt_s / 2)) << seed << " " << ax;
      EXPECT_NEAR(sum2 / samples, sigma * sigma, sigma * sigma * (1 / (kTwoPi * f1 * span_s) + 2 * dt_s / span_s))
          << seed << " " << ax;
      EXPECT_GE(crossings, 2 * f1 * span_s - 1) << seed << " " << ax;
      EXPECT_LE(crossings, 2 * f2 * span_s + 1) << seed << " " << ax;
    }
  }
}

TEST(WindModel, SameSeedGivesTheSameGustsAndAnotherSeedOthers) {
  const Eigen::Vector3d mean_mps(0, 4, 0);
  const GustConfig g = Gusts(0.05, 1.0, 8);
  const WindModel a(mean_mps, g, 42), b(mean_mps, g, 42), other(mean_mps, g, 43);
  for (double t_s = 0; t_s <= 20; t_s += 0.25) {
    EXPECT_EQ(a.At(t_s), b.At(t_s)) << t_s;
    for (int ax = 0; ax < 3; ++ax) EXPECT_NE(a.At(t_s)[ax], other.At(t_s)[ax]) << t_s << " " << ax;
  }
}

}  // namespace
}  // namespace isim::sim
