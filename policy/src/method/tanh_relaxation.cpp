// The linear relaxation of one tanh neuron (mlp_bounds.hpp): a slope chosen by CROWN's rules in
// plain floating point, then the offset that makes the line valid, computed rigorously.
#include "tanh_relaxation.hpp"

#include <cmath>

namespace isim::policy::method {

namespace {

// A rigorous lower bound of min over y in [lo, hi] of f(y) = tanh(y) - a y (lo < hi finite),
// with tanh_lo, tanh_hi = std::tanh(lo), std::tanh(hi). tanh is concave on [0, inf): there f's minimum is at an end
// (f(0) = 0). On (-inf, 0] it is convex, so f lies above its tangent at any t:
// f(y) >= f(t) + f'(t) (y - t), f'(t) = 1 - tanh(t)^2 - a; t is where f' = 0 if that is inside
// (the bound is then f's minimum up to rounding), else the end f falls towards. `t_hint`, if
// finite, is that point with `tanh_t` = std::tanh(t_hint) (the tangent's own point).
double MinTanhMinusLinear(double lo, double hi, double tanh_lo, double tanh_hi, double a, double t_hint,
                          double tanh_t) {
  double m = kInf;
  if (hi >= 0) {
    if (lo <= 0) m = 0.0;  // f(0)
    else m = (TanhEnclosure(tanh_lo) - Interval(a) * Interval(lo)).lo;
    m = std::min(m, (TanhEnclosure(tanh_hi) - Interval(a) * Interval(hi)).lo);
  }
  if (lo < 0) {
    const double cl = lo, ch = std::min(hi, 0.0);
    double t = t_hint, tt = tanh_t;
    if (!(t >= cl && t <= ch)) {
      t = a >= 1 ? ch : cl;  // f decreasing (a >= 1) or increasing (a <= 0) on the part
      if (a > 0 && a < 1) t = std::min(std::max(-std::atanh(std::sqrt(1 - a)), cl), ch);
      tt = std::tanh(t);
    }
    const Interval th = TanhEnclosure(tt);
    const Interval f = th - Interval(a) * Interval(t);
    const Interval df = Interval(1.0) - Sqr(th) - Interval(a);
    const double at_lo = (f + df * (Interval(cl) - Interval(t))).lo;
    const double at_hi = (f + df * (Interval(ch) - Interval(t))).lo;
    m = std::min(m, std::min(at_lo, at_hi));
  }
  return m;
}

}  // namespace

TanhLines TanhRelaxationAt(double lo, double hi, double tl, double th) {
  TanhLines L;
  const double mid = 0.5 * lo + 0.5 * hi, tm = std::tanh(mid);
  const double chord = std::min(1.0, std::max(0.0, (th - tl) / (hi - lo)));
  const double tangent = 1 - tm * tm;
  // Lower line: the tangent at the midpoint where tanh is convex (hi <= 0), else parallel to the
  // chord; the upper line mirrors it (tanh is odd).
  L.a_lo = hi <= 0 ? tangent : chord;
  L.a_hi = lo >= 0 ? tangent : chord;
  L.b_lo = MinTanhMinusLinear(lo, hi, tl, th, L.a_lo, hi <= 0 ? mid : kInf, tm);
  // max over [lo, hi] of tanh(y) - a y = -(min over [-hi, -lo] of tanh(s) - a s).
  L.b_hi = -MinTanhMinusLinear(-hi, -lo, -th, -tl, L.a_hi, lo >= 0 ? -mid : kInf, -tm);
  return L;
}

TanhLines TanhRelaxation(double lo, double hi) {
  TanhLines L;
  if (!(lo > -kInf) || !(hi < kInf) || !(hi - lo > 1e-9)) {
    // Unbounded or (nearly) a point: the constant lines tanh(lo), tanh(hi) (tanh is increasing).
    L.b_lo = lo > -kInf ? TanhDown(lo) : -1.0;
    L.b_hi = hi < kInf ? TanhUp(hi) : 1.0;
    return L;
  }
  return TanhRelaxationAt(lo, hi, std::tanh(lo), std::tanh(hi));
}

}  // namespace isim::policy::method
