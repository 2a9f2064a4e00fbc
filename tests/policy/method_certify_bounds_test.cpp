// The sound-bound building blocks of certification: outward-rounded intervals, libm's tanh
// against long double, affine forms, and the linear relaxation of a tanh neuron.
#include <cmath>
#include <iostream>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "isim/policy/method/affine.hpp"
#include "isim/policy/method/interval.hpp"
#include "isim/policy/method/mlp_bounds.hpp"
#include "isim/render/image_kinematics.hpp"

namespace isim::policy::method {
namespace {

// A double of random sign, magnitude 10^[-300, 300], and some special values.
double RandomDouble(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> e(-300, 300), m(1, 10);
  const double v = m(rng) * std::pow(10.0, e(rng));
  return rng() % 2 ? v : -v;
}

bool Encloses(const Interval& r, long double exact) {
  return static_cast<long double>(r.lo) <= exact && exact <= static_cast<long double>(r.hi);
}

TEST(IntervalArithmetic, NextUpAndDownAreNextafter) {
  const double inf = std::numeric_limits<double>::infinity();
  for (double x : {0.0, -0.0, 1.0, -1.0, 1e-310, -1e-310, std::numeric_limits<double>::denorm_min(),
                   -std::numeric_limits<double>::max(), std::numeric_limits<double>::max(), 3.5e200, -inf}) {
    EXPECT_EQ(NextUp(x), std::nextafter(x, inf)) << x;
    EXPECT_EQ(NextDown(x), std::nextafter(x, -inf)) << x;
  }
  EXPECT_EQ(NextUp(inf), inf);
  EXPECT_EQ(Down(std::nan("")), -inf);
  EXPECT_EQ(Up(std::nan("")), inf);
}

// Each operation on random intervals encloses its exact result at the ends and at random inner
// points (long double has 11 more bits: it resolves a double's ulp).
TEST(IntervalArithmetic, OperationsEncloseTheExactResult) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> t(0, 1);
  for (int k = 0; k < 200000; ++k) {
    double a0 = RandomDouble(rng), a1 = k % 3 ? a0 * (1 + t(rng)) : a0;
    double b0 = k % 5 ? RandomDouble(rng) : a0 * 0.999, b1 = b0 + std::abs(b0) * t(rng);
    if (k % 7 == 0) b0 = 0;  // zero ends
    const Interval a(std::min(a0, a1), std::max(a0, a1)), b(std::min(b0, b1), std::max(b0, b1));
    const long double x = a.lo + (static_cast<long double>(a.hi) - a.lo) * t(rng);
    const long double y = b.lo + (static_cast<long double>(b.hi) - b.lo) * t(rng);
    for (long double xx : {static_cast<long double>(a.lo), static_cast<long double>(a.hi), x})
      for (long double yy : {static_cast<long double>(b.lo), static_cast<long double>(b.hi), y}) {
        ASSERT_TRUE(Encloses(a + b, xx + yy)) << a.lo << " " << b.lo;
        ASSERT_TRUE(Encloses(a - b, xx - yy));
        ASSERT_TRUE(Encloses(a * b, xx * yy)) << a.lo << "," << a.hi << " * " << b.lo << "," << b.hi;
        if (yy != 0) {
          ASSERT_TRUE(Encloses(a / b, xx / yy));
        }
        ASSERT_TRUE(Encloses(Sqr(a), xx * xx));
      }
  }
  // Undefined limits give the whole line, never NaN.
  const double inf = std::numeric_limits<double>::infinity();
  const Interval e = Interval(-inf, 1) + Interval(2, inf);
  EXPECT_EQ(e.lo, -inf);
  EXPECT_EQ(e.hi, inf);
  const Interval z = Interval(0.0) * Interval(-inf, inf);
  EXPECT_EQ(z.lo, Down(0.0));
  EXPECT_EQ(z.hi, Up(0.0));
  const Interval q = Interval(1) / Interval(-1, 1);
  EXPECT_EQ(q.lo, -inf);
  EXPECT_EQ(q.hi, inf);
}

// libm's tanh is within its documented 2 ulp of tanhl, and the widened enclosure holds the exact
// value: the assumption the network bounds rest on, checked on this machine.
TEST(IntervalArithmetic, TanhEnclosesLongDoubleReference) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> wide(-25, 25), small(-1e-3, 1e-3);
  double worst_ulps = 0, worst_x = 0;
  for (int k = 0; k < 1000000; ++k) {
    const double x = k % 4 == 0 ? small(rng) : k % 4 == 1 ? RandomDouble(rng) * 1e-290 : wide(rng);
    const long double ref = tanhl(static_cast<long double>(x));
    const double t = std::tanh(x);
    // The ulp of the exact value (glibc's measure): 2^(e - 52) for |ref| in [2^e, 2^(e+1)).
    const double r = static_cast<double>(ref);
    const double ulp = r != 0 && std::isnormal(r) ? std::ldexp(1.0, std::ilogb(r) - 52) : 0.0;
    const double err = ulp > 0 ? static_cast<double>(std::abs(static_cast<long double>(t) - ref) / ulp) : 0.0;
    if (err > worst_ulps) {
      worst_ulps = err;
      worst_x = x;
    }
    ASSERT_TRUE(Encloses(TanhEnclosure(t), ref)) << x;
    ASSERT_TRUE(Encloses(Tanh(Interval(x, x + std::abs(x) * 1e-3)), ref)) << x;
  }
  std::cout << "std::tanh: worst error " << worst_ulps << " ulp (at x = " << worst_x << ")\n";
  EXPECT_LE(worst_ulps, kLibmUlps - 1) << "libm's tanh is close to the widening of the enclosure";
  RecordProperty("tanh_worst_ulps", std::to_string(worst_ulps));
}

// The depth-scaled x rate on affine forms and on intervals over random boxes encloses the rate at
// the corners and random points of the box (long double). On small boxes the affine form's
// excess over the range is far below the intervals': v_z pbar - u cancels (first order), only
// products of widths remain.
TEST(AffineForms, RateFormsEncloseTheRateOverTheBox) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u01(0, 1);
  const double lo[5] = {-1, 0.1, 0.5, -0.2, -150}, hi[5] = {1, 15, 50, 0.2, 150};
  double affine_excess = 0, interval_excess = 0;
  for (int k = 0; k < 20000; ++k) {
    double blo[5], bhi[5];
    const bool small = k % 2 == 0;  // below a hundredth of the RoI, as most of certify's boxes are
    for (int d = 0; d < 5; ++d) {
      const double w = (hi[d] - lo[d]) * std::pow(10.0, small ? -2 - 2 * u01(rng) : -2 * u01(rng));
      blo[d] = lo[d] + (hi[d] - lo[d] - w) * u01(rng);
      bhi[d] = blo[d] + w;
    }
    Affine v[5];
    Interval iv[5];
    for (int d = 0; d < 5; ++d) {
      v[d] = Affine::Variable(5, d, blo[d], bhi[d]);
      iv[d] = Interval(blo[d], bhi[d]);
    }
    // u correlated with the states like the network's command, the exact input with a
    // disturbance (state 4 scaled to +-1.5 m/s): u = pbar (v_z + 2 c_z) + s_4 / 100.
    const Affine u = (v[1] + Affine(2.0) * v[2]) * v[0] + Affine(0.01) * v[4];
    const Interval ui = (iv[1] + Interval(2.0) * iv[2]) * iv[0] + Interval(0.01) * iv[4];
    const Affine ra = render::DepthScaledImageRateX(v[0], u, v[1], v[2], v[3]);
    const Interval ri = render::DepthScaledImageRateX(iv[0], ui, iv[1], iv[2], iv[3]);
    long double seen_lo = 1e300L, seen_hi = -1e300L;
    for (int s = 0; s < 32 + 20; ++s) {
      long double x[5];
      for (int d = 0; d < 5; ++d) {
        const double t = s < 32 ? ((s >> d) & 1) : u01(rng);
        x[d] = blo[d] + (static_cast<long double>(bhi[d]) - blo[d]) * t;
      }
      const long double uu = (x[1] + 2 * x[2]) * x[0] + 0.01L * x[4];
      const long double rate = x[1] * x[0] - uu - x[2] * ((1 + x[0] * x[0]) * x[3]);
      ASSERT_TRUE(Encloses(ra.Range(), rate));
      ASSERT_TRUE(Encloses(ri, rate));
      seen_lo = std::min(seen_lo, rate);
      seen_hi = std::max(seen_hi, rate);
    }
    if (small) {
      affine_excess += static_cast<double>(ra.Range().Width() - (seen_hi - seen_lo));
      interval_excess += static_cast<double>(ri.Width() - (seen_hi - seen_lo));
    }
  }
  EXPECT_LT(affine_excess, 0.2 * interval_excess);
}

// The lines enclose tanh over the interval (tanhl at dense points) and, for narrow intervals,
// are close to it (a relaxation of constants would fail this).
TEST(TanhRelaxation, LinesEncloseTanhAndAreTight) {
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> c(-8, 8), w(-6, 1), u01(0, 1);
  for (int k = 0; k < 20000; ++k) {
    const double lo = k % 10 == 0 ? -c(rng) * 4 : c(rng);
    const double hi = lo + std::pow(10.0, w(rng));
    const TanhLines L = TanhRelaxation(lo, hi);
    long double max_gap = 0;
    for (int s = 0; s <= 200; ++s) {
      const long double y = s == 200 ? hi : lo + (static_cast<long double>(hi) - lo) * (s < 200 ? s / 200.0L : 1);
      const long double t = tanhl(y);
      ASSERT_LE(L.a_lo * y + L.b_lo, t) << "lower line above tanh on [" << lo << ", " << hi << "] at " << (double)y;
      ASSERT_GE(L.a_hi * y + L.b_hi, t) << "upper line below tanh on [" << lo << ", " << hi << "] at " << (double)y;
      max_gap = std::max(max_gap, (L.a_hi * y + L.b_hi) - (L.a_lo * y + L.b_lo));
    }
    if (hi - lo < 0.1) {
      EXPECT_LT(max_gap, 0.25 * (hi - lo) + 1e-12) << lo << " " << hi;
    }
  }
  // Infinite ends: the constant lines -1 and 1.
  const TanhLines inf = TanhRelaxation(-std::numeric_limits<double>::infinity(), 2.0);
  EXPECT_EQ(inf.a_lo, 0.0);
  EXPECT_EQ(inf.b_lo, -1.0);
  EXPECT_EQ(inf.a_hi, 0.0);
  EXPECT_GE(inf.b_hi, std::tanh(2.0));
}

}  // namespace
}  // namespace isim::policy::method
