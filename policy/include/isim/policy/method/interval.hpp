// Interval arithmetic with outward rounding, for sound bounds (certification, certify.hpp).
//
// An Interval [lo, hi] encloses a real number. Every operation computes its endpoints in
// round-to-nearest and then moves each one ulp outwards (NextDown / NextUp, the bit-level
// std::nextafter): IEEE 754 +, -, *, / and sqrt are correctly rounded, so the exact result lies
// within one ulp of the computed one and the enclosure holds whatever the rounding error. tanh
// comes from libm, which is not correctly rounded: TanhEnclosure widens by kLibmUlps = 4 ulps
// (glibc's manual lists 2 ulp for tanh; the test IntervalArithmetic.TanhEnclosesLongDoubleReference
// measures std::tanh against tanhl at 10^6 points, 2.03 ulp at worst on the project's machine,
// and requires at most 3).
// Infinite endpoints are allowed; an operation whose result would be undefined (inf - inf,
// 0 * inf as a limit, division by an interval holding 0) returns the whole real line, never NaN.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace isim::policy::method {

inline constexpr double kInf = std::numeric_limits<double>::infinity();
// The unit roundoff of double, 2^-53.
inline constexpr double kUnitRoundoff = 1.1102230246251565e-16;
// How many ulps libm's tanh may be off (glibc: 2); the enclosure widens by this many.
inline constexpr int kLibmUlps = 4;

// The next double above x (x for +inf and NaN); the bit-level std::nextafter(x, +inf).
inline double NextUp(double x) {
  if (!(x < kInf)) return x;
  if (x == 0) return std::numeric_limits<double>::denorm_min();
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  b = x > 0 ? b + 1 : b - 1;
  std::memcpy(&x, &b, sizeof b);
  return x;
}
// The next double below x (x for -inf and NaN).
inline double NextDown(double x) { return -NextUp(-x); }

// A rounded lower / upper endpoint: one ulp outwards; NaN (an undefined limit) becomes -inf / +inf.
inline double Down(double x) { return x == x ? NextDown(x) : -kInf; }
inline double Up(double x) { return x == x ? NextUp(x) : kInf; }

struct Interval {
  double lo = 0, hi = 0;

  constexpr Interval() = default;
  constexpr Interval(double v) : lo(v), hi(v) {}  // NOLINT: a double is the point interval
  constexpr Interval(double l, double h) : lo(l), hi(h) {}
  static constexpr Interval Entire() { return {-kInf, kInf}; }

  double Mid() const { return 0.5 * lo + 0.5 * hi; }
  double Width() const { return hi - lo; }
  // Upper bound of |x| over the interval.
  double Mag() const { return std::max(std::abs(lo), std::abs(hi)); }
};

inline Interval operator-(const Interval& a) { return {-a.hi, -a.lo}; }
inline Interval operator+(const Interval& a, const Interval& b) { return {Down(a.lo + b.lo), Up(a.hi + b.hi)}; }
inline Interval operator-(const Interval& a, const Interval& b) { return {Down(a.lo - b.hi), Up(a.hi - b.lo)}; }

namespace interval_detail {
// a * b with 0 * inf = 0 (the endpoints are limits of finite numbers; 0 times any of them is 0).
inline double Mul(double a, double b) { return (a == 0 || b == 0) ? 0.0 : a * b; }
}  // namespace interval_detail

inline Interval operator*(const Interval& a, const Interval& b) {
  using interval_detail::Mul;
  const double p1 = Mul(a.lo, b.lo), p2 = Mul(a.lo, b.hi), p3 = Mul(a.hi, b.lo), p4 = Mul(a.hi, b.hi);
  return {Down(std::min(std::min(p1, p2), std::min(p3, p4))), Up(std::max(std::max(p1, p2), std::max(p3, p4)))};
}

// Division; the whole line when b holds 0.
inline Interval operator/(const Interval& a, const Interval& b) {
  if (!(b.lo > 0 || b.hi < 0)) return Interval::Entire();
  const double q1 = a.lo / b.lo, q2 = a.lo / b.hi, q3 = a.hi / b.lo, q4 = a.hi / b.hi;
  if (q1 != q1 || q2 != q2 || q3 != q3 || q4 != q4) return Interval::Entire();  // inf / inf
  return {Down(std::min(std::min(q1, q2), std::min(q3, q4))), Up(std::max(std::max(q1, q2), std::max(q3, q4)))};
}

inline Interval& operator+=(Interval& a, const Interval& b) { return a = a + b; }

// x^2, tighter than x * x when x holds 0.
inline Interval Sqr(const Interval& a) {
  const double l = interval_detail::Mul(a.lo, a.lo), h = interval_detail::Mul(a.hi, a.hi);
  if (a.lo >= 0) return {Down(l), Up(h)};
  if (a.hi <= 0) return {Down(h), Up(l)};
  return {0.0, Up(std::max(l, h))};
}

// The common part of two intervals (empty when lo > hi: check with IsEmpty).
inline Interval Intersect(const Interval& a, const Interval& b) { return {std::max(a.lo, b.lo), std::min(a.hi, b.hi)}; }
inline bool IsEmpty(const Interval& a) { return !(a.lo <= a.hi); }

// The exact tanh(x) enclosed, given t = std::tanh(x) as libm returned it (|tanh| < 1).
inline Interval TanhEnclosure(double t) {
  if (t != t) return {-1.0, 1.0};
  double lo = t, hi = t;
  for (int i = 0; i < kLibmUlps; ++i) {
    lo = NextDown(lo);
    hi = NextUp(hi);
  }
  return {std::max(lo, -1.0), std::min(hi, 1.0)};
}
// Rigorous bounds of tanh(x) for one double x: tanh is odd and increasing.
inline double TanhDown(double x) { return x != x ? -1.0 : TanhEnclosure(std::tanh(x)).lo; }
inline double TanhUp(double x) { return x != x ? 1.0 : TanhEnclosure(std::tanh(x)).hi; }
inline Interval Tanh(const Interval& a) {
  if (a.lo == a.hi) return TanhEnclosure(std::tanh(a.lo));
  return {TanhDown(a.lo), TanhUp(a.hi)};
}

}  // namespace isim::policy::method
