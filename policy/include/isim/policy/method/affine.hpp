// Affine forms over a box of states, for sound bounds that keep the correlation between
// quantities (certification, certify.hpp). Affine arithmetic (Stolfi and de Figueiredo) with
// interval coefficients, so that rounding is accounted for: a form stands for
//   q(x) = c + sum_k a_k s_k + r,   s_k = (x_k - mid_k) / rad_k in [-1, 1],   |r| <= e,
// valid for every x of the box, where the exact real c and a_k lie in the stored intervals and
// e is an upper bound. Sums and products enclose the exact ones (a product's quadratic part
// goes into e); Range() encloses q over the box. Unlike interval arithmetic, v - u of two
// correlated forms cancels their common linear part: the tanh network's output against the
// v_z pbar term of the image rate, for example.
#pragma once

#include <algorithm>
#include <array>

#include "isim/policy/method/interval.hpp"

namespace isim::policy::method {

// The most states a form (and so a certified problem) may have.
inline constexpr int kMaxAffineDims = 16;

struct Affine {
  int n = 0;  // states with a coefficient; the others are 0
  Interval c;
  std::array<Interval, kMaxAffineDims> a{};
  double e = 0;  // >= 0

  constexpr Affine() = default;
  Affine(double v) : c(v) {}  // NOLINT: a constant
  Affine(const Interval& v) : c(v) {}  // NOLINT: a constant known to an interval

  // State k of n over [lo, hi]: x_k = mid + rad s_k.
  static Affine Variable(int n, int k, double lo, double hi) {
    Affine f;
    f.n = n;
    f.c = (Interval(lo) + Interval(hi)) * Interval(0.5);
    f.a[static_cast<std::size_t>(k)] = (Interval(hi) - Interval(lo)) * Interval(0.5);
    return f;
  }

  // Upper bound of sum_k |a_k| + e: q lies within c +- Radius().
  double Radius() const {
    double r = e;
    for (int k = 0; k < n; ++k) r = Up(r + a[static_cast<std::size_t>(k)].Mag());
    return r;
  }
  Interval Range() const {
    const double r = Radius();
    return {Down(c.lo - r), Up(c.hi + r)};
  }
};

inline Affine operator-(const Affine& x) {
  Affine y = x;
  y.c = -x.c;
  for (int k = 0; k < x.n; ++k) y.a[static_cast<std::size_t>(k)] = -x.a[static_cast<std::size_t>(k)];
  return y;
}

inline Affine operator+(const Affine& x, const Affine& y) {
  Affine z;
  z.n = std::max(x.n, y.n);
  z.c = x.c + y.c;
  for (int k = 0; k < z.n; ++k)
    z.a[static_cast<std::size_t>(k)] = x.a[static_cast<std::size_t>(k)] + y.a[static_cast<std::size_t>(k)];
  z.e = Up(x.e + y.e);
  return z;
}

inline Affine operator-(const Affine& x, const Affine& y) { return x + (-y); }

// (cx + ax.s + rx)(cy + ay.s + ry) = cx cy + (cx ay + cy ax).s + [cx ry + cy rx + (ax.s + rx)(ay.s + ry)],
// the bracket bounded by |cx| ey + |cy| ex + Radius(x) Radius(y).
inline Affine operator*(const Affine& x, const Affine& y) {
  Affine z;
  z.n = std::max(x.n, y.n);
  z.c = x.c * y.c;
  for (int k = 0; k < z.n; ++k) {
    const auto i = static_cast<std::size_t>(k);
    z.a[i] = x.c * y.a[i] + y.c * x.a[i];
  }
  using interval_detail::Mul;
  const double quad = Up(Mul(x.Radius(), y.Radius()));
  z.e = Up(Up(Up(Mul(x.c.Mag(), y.e)) + Up(Mul(y.c.Mag(), x.e))) + quad);
  return z;
}

inline Affine& operator+=(Affine& x, const Affine& y) { return x = x + y; }

}  // namespace isim::policy::method
