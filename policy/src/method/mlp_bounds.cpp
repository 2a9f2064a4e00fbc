// IBP and CROWN bounds of a tanh MLP over an input box (mlp_bounds.hpp).
//
// The vector operations run in plain floating point with rigorous error bounds: for a dot
// product of n terms computed in any order (with or without FMA), |fl(x.y) - x.y| <= gamma_n
// sum |x_i y_i| with gamma_n = n u / (1 - n u) (Higham 2002, Lemma 3.1), plus at most n 2^-1075
// for underflow. DotError turns the floating-point sum of |x_i y_i| into such a bound, SumUpper
// bounds an exact sum of non-negative terms from its floating-point value, and every result is
// then rounded outwards once (Down / Up).
#include "isim/policy/method/mlp_bounds.hpp"

#include <cmath>

#include "isim/base/errors.hpp"
#include "tanh_relaxation.hpp"

namespace isim::policy::method {

namespace {

constexpr double kTiny = 0x1p-999;  // more than every underflow in a sum of < 2^20 terms

// Upper bound of |fl(x . y) - x . y| for n terms whose |x_i y_i| summed in floating point gave
// abs_sum. gamma_n / (1 - gamma_n) <= 2 n u covers the dot product and the rounding of abs_sum;
// the extra 2u covers the rounding of this expression itself.
double DotError(double abs_sum, int n) { return (2.0 * n + 2.0) * kUnitRoundoff * abs_sum + kTiny; }

// Upper bound of the exact sum of n non-negative terms whose floating-point sum is s.
double SumUpper(double s, int n) { return s * (1.0 + (2.0 * n + 2.0) * kUnitRoundoff) + kTiny; }

}  // namespace

struct MlpBounder::Layer {
  Eigen::MatrixXd abs_weight;  // |W| of the layer into this one
  Eigen::VectorXd abs_bias;
  Eigen::VectorXd lo, hi;      // pre-activation bounds
  Eigen::VectorXd ymag, zmag;  // upper bounds of |y|, |tanh y|
  Eigen::VectorXd zmid, zrad;  // tanh(y) within zmid +- zrad
  std::vector<Interval> z;     // tanh(y) enclosures
  Eigen::VectorXd a_lo, b_lo, a_hi, b_hi;  // the lines a_lo y + b_lo <= tanh y <= a_hi y + b_hi
};

MlpBounder::MlpBounder(MlpSpec spec, Eigen::VectorXd clamp_lo, Eigen::VectorXd clamp_hi)
    : spec_(std::move(spec)), clamp_lo_(std::move(clamp_lo)), clamp_hi_(std::move(clamp_hi)) {
  ValidateMlpSpec(spec_, "MlpBounder");
  ISIM_CHECK(clamp_lo_.size() == spec_.input_dim() && clamp_hi_.size() == spec_.input_dim(),
             "MlpBounder: one clamp range per input");
  // Layers 1..H are the hidden ones; one more entry for the output layer's |W|.
  const std::size_t H = spec_.layers.size() - 1;
  layers_.resize(H + 1);
  for (std::size_t i = 0; i <= H; ++i) {
    Layer& L = layers_[i];
    L.abs_weight = spec_.layers[i].weight.cwiseAbs();
    L.abs_bias = spec_.layers[i].bias.cwiseAbs();
    const auto n = spec_.layers[i].bias.size();
    for (Eigen::VectorXd* v : {&L.lo, &L.hi, &L.ymag, &L.zmag, &L.zmid, &L.zrad, &L.a_lo, &L.b_lo, &L.a_hi, &L.b_hi})
      v->resize(n);
    L.z.resize(static_cast<std::size_t>(n));
  }
  const auto d = static_cast<std::size_t>(spec_.input_dim());
  z0_.resize(d);
  z0c_.resize(d);
  z0r_.resize(d);
  linear_.resize(d);
  z0mag_.resize(spec_.input_dim());
  z0mid_.resize(spec_.input_dim());
  z0rad_.resize(spec_.input_dim());
  out_.resize(static_cast<std::size_t>(spec_.output_dim()));
}

MlpBounder::~MlpBounder() = default;
MlpBounder::MlpBounder(MlpBounder&&) noexcept = default;

namespace {

// [lo, hi] within mid +- rad (rad rounded up).
void MidRad(const Interval& v, double* mid, double* rad) {
  *mid = v.Mid();
  *rad = std::max(Up(v.hi - *mid), Up(*mid - v.lo));
  if (!(*rad < kInf)) *mid = 0;
}

}  // namespace

void MlpBounder::Inputs(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  ISIM_CHECK(lo.size() == spec_.input_dim() && hi.size() == spec_.input_dim(), "MlpBounder: wrong box size");
  for (Eigen::Index j = 0; j < lo.size(); ++j) {
    const auto i = static_cast<std::size_t>(j);
    const double cl = clamp_lo_(j), ch = clamp_hi_(j);
    // The clamp is monotone: the clamped box is the clamp of the ends (exact).
    const double l = std::min(std::max(lo(j), cl), ch), h = std::min(std::max(hi(j), cl), ch);
    const Interval off(spec_.input_offset(j)), scale(spec_.input_scale(j));
    z0_[i] = (Interval(l, h) - off) / scale;
    z0mag_(j) = z0_[i].Mag();
    MidRad(z0_[i], &z0mid_(j), &z0rad_(j));
    linear_[i] = lo(j) >= cl && hi(j) <= ch;
    if (linear_[i]) {
      // x = mid + rad s exactly, so z0 = (mid - off) / scale + (rad / scale) s.
      z0c_[i] = ((Interval(lo(j)) + Interval(hi(j))) * Interval(0.5) - off) / scale;
      z0r_[i] = ((Interval(hi(j)) - Interval(lo(j))) * Interval(0.5)) / scale;
    }
  }
}

// Interval of W z + b for z within mid +- rad: W mid + b +- |W| rad, with the rounding bounded.
void MlpBounder::Ibp(int i, bool refine) {
  const MlpLayer& W = spec_.layers[static_cast<std::size_t>(i - 1)];
  Layer& L = layers_[static_cast<std::size_t>(i - 1)];
  const Eigen::VectorXd& mid = i == 1 ? z0mid_ : layers_[static_cast<std::size_t>(i - 2)].zmid;
  const Eigen::VectorXd& rad = i == 1 ? z0rad_ : layers_[static_cast<std::size_t>(i - 2)].zrad;
  const int n = static_cast<int>(W.weight.cols()) + 1;
  ym_.noalias() = W.weight * mid;
  ym_ += W.bias;
  ya_.noalias() = L.abs_weight * mid.cwiseAbs();
  ya_ += L.abs_bias;
  yr_.noalias() = L.abs_weight * rad;
  for (Eigen::Index r = 0; r < W.weight.rows(); ++r) {
    const double w = Up(DotError(ya_(r), n) + SumUpper(yr_(r), n));
    double lo = Down(ym_(r) - w), hi = Up(ym_(r) + w);
    if (!(w < kInf)) {
      lo = -kInf;
      hi = kInf;
    }
    L.lo(r) = refine ? std::max(L.lo(r), lo) : lo;
    L.hi(r) = refine ? std::min(L.hi(r), hi) : hi;
  }
}

// Layer i's pre-activation interval by CROWN: lower bounds of y_i and of -y_i.
void MlpBounder::Crown(int i) {
  const MlpLayer& W = spec_.layers[static_cast<std::size_t>(i - 1)];
  Layer& L = layers_[static_cast<std::size_t>(i - 1)];
  const Eigen::Index n = W.weight.rows();
  A_.resize(2 * n, W.weight.cols());
  A_.topRows(n) = W.weight;
  A_.bottomRows(n) = -W.weight;
  K_.resize(2 * n);
  K_.head(n) = W.bias;
  K_.tail(n) = -W.bias;
  Backward(i - 1, &A_, &K_);
  LowerValues(A_, K_, &low_);
  for (Eigen::Index r = 0; r < n; ++r) {
    L.lo(r) = low_(r);
    L.hi(r) = -low_(r + n);
  }
}

// Enclosures and lines of layer i from its pre-activation interval.
void MlpBounder::Relax(int i) {
  Layer& L = layers_[static_cast<std::size_t>(i - 1)];
  for (Eigen::Index r = 0; r < L.lo.size(); ++r) {
    const auto k = static_cast<std::size_t>(r);
    double lo = L.lo(r), hi = L.hi(r);
    ISIM_CHECK(!(lo > hi), "MlpBounder: empty pre-activation interval (unsound bounds)");
    if (lo != lo) lo = L.lo(r) = -kInf;
    if (hi != hi) hi = L.hi(r) = kInf;
    const bool finite = lo > -kInf && hi < kInf;
    const double tl = lo > -kInf ? std::tanh(lo) : -1.0, th = hi < kInf ? std::tanh(hi) : 1.0;
    L.z[k] = {lo > -kInf ? TanhEnclosure(tl).lo : -1.0, hi < kInf ? TanhEnclosure(th).hi : 1.0};
    MidRad(L.z[k], &L.zmid(r), &L.zrad(r));
    L.zmag(r) = L.z[k].Mag();
    L.ymag(r) = std::max(std::abs(lo), std::abs(hi));
    // Unbounded or (nearly) a point: constant lines.
    const TanhLines t = finite && hi - lo > 1e-9 ? TanhRelaxationAt(lo, hi, tl, th) : TanhLines{0.0, L.z[k].lo, 0.0, L.z[k].hi};
    L.a_lo(r) = t.a_lo;
    L.b_lo(r) = t.b_lo;
    L.a_hi(r) = t.a_hi;
    L.b_hi(r) = t.b_hi;
  }
}

void MlpBounder::Backward(int l, Eigen::MatrixXd* A, Eigen::VectorXd* K) {
  const Eigen::Index R = A->rows();
  for (int j = l; j >= 1; --j) {
    const Layer& L = layers_[static_cast<std::size_t>(j - 1)];
    const Eigen::Index n = A->cols();
    const int nn = static_cast<int>(n);
    // 1. Through tanh: a z >= a (alpha y + beta) with the lower line for a >= 0, the upper for
    // a < 0. The sum of a beta is a dot product; B = fl(a alpha) is off by at most u|B| (+
    // underflow), charged over |y| <= ymag.
    B_.resize(R, n);
    s_.resize(R);
    sa_.resize(R);
    pen_.resize(R);
    for (Eigen::Index r = 0; r < R; ++r) {  // sums in registers
      double s = 0, sa = 0, pen = 0;
      for (Eigen::Index c = 0; c < n; ++c) {
        const double a = (*A)(r, c);
        const bool pos = a >= 0;
        const double b = a * (pos ? L.a_lo(c) : L.a_hi(c)), ab = a * (pos ? L.b_lo(c) : L.b_hi(c));
        B_(r, c) = b;
        s += ab;
        sa += std::abs(ab);
        pen += b != 0 ? (2 * kUnitRoundoff * std::abs(b) + 0x1p-1074) * L.ymag(c) : 0.0;
      }
      s_(r) = s;
      sa_(r) = sa;
      pen_(r) = pen;
    }
    for (Eigen::Index r = 0; r < R; ++r) {
      const double k = Down((*K)(r) + Down(s_(r) - DotError(sa_(r), nn)));
      (*K)(r) = Down(k - SumUpper(pen_(r), nn));
    }
    // 2. Through the weights: y_j = W z_{j-1} + bias, so B y = (B W) z + B bias. The product in
    // floating point; its error bound times |z| is charged to the offset.
    const MlpLayer& W = spec_.layers[static_cast<std::size_t>(j - 1)];
    const Eigen::VectorXd& zmag = j == 1 ? z0mag_ : layers_[static_cast<std::size_t>(j - 2)].zmag;
    Babs_ = B_.cwiseAbs();
    A->noalias() = B_ * W.weight;
    s_.noalias() = B_ * W.bias;
    sa_.noalias() = Babs_ * L.abs_bias;
    // The error of (B W)_rk is at most DotError of sum_c |B_rc| |W_ck|; charged over |z_k| <=
    // zmag_k that sums to (2n+2) u sum_c |B_rc| (|W| zmag)_c + kTiny sum_k zmag_k: a product with
    // a vector, not a second matrix product.
    wz_.noalias() = L.abs_weight * zmag;
    pen_.noalias() = Babs_ * wz_;
    const int m = static_cast<int>(A->cols());
    const double zsum = SumUpper(zmag.sum(), m);
    for (Eigen::Index r = 0; r < R; ++r) {
      const double pen = Up(Up((2.0 * nn + 2.0) * kUnitRoundoff * SumUpper(pen_(r), nn + m)) + kTiny * zsum);
      double k = Down((*K)(r) + Down(s_(r) - DotError(sa_(r), nn)));
      k = Down(k - pen);
      // Overflow (huge weights): the row says nothing, which is sound.
      if (!(k > -kInf) || !A->row(r).allFinite()) {
        k = -kInf;
        A->row(r).setZero();
      }
      (*K)(r) = k;
    }
  }
}

// Lower values of every row of A z_0 + K over the box: K + A mid - |A| rad, rounding bounded.
void MlpBounder::LowerValues(const Eigen::MatrixXd& A, const Eigen::VectorXd& K, Eigen::VectorXd* low) {
  const int n = static_cast<int>(A.cols());
  ym_.noalias() = A * z0mid_;
  ya_.noalias() = A.cwiseAbs() * z0mid_.cwiseAbs();
  yr_.noalias() = A.cwiseAbs() * z0rad_;
  low->resize(A.rows());
  for (Eigen::Index r = 0; r < A.rows(); ++r) {
    const double w = Up(DotError(ya_(r), n) + SumUpper(yr_(r), n));
    const double v = Down(K(r) + Down(ym_(r) - w));
    (*low)(r) = v == v ? v : -kInf;
  }
}

double MlpBounder::Concretise(const Eigen::MatrixXd& A, const Eigen::VectorXd& K, int r, LinearBound* lin) const {
  const Eigen::Index d = A.cols();
  lin->a.assign(static_cast<std::size_t>(d), Interval(0.0));
  if (!(K(r) > -kInf)) {
    lin->b = Interval(-kInf);
    return -kInf;
  }
  Interval b(K(r));
  double rad = 0;
  for (Eigen::Index j = 0; j < d; ++j) {
    const auto i = static_cast<std::size_t>(j);
    const Interval a(A(r, j));
    if (linear_[i]) {
      b += a * z0c_[i];
      lin->a[i] = a * z0r_[i];
      rad = Up(rad + lin->a[i].Mag());
    } else {
      b += Interval((a * z0_[i]).lo);
    }
  }
  lin->b = b;
  const double v = Down(b.lo - rad);
  return v == v ? v : -kInf;
}

const std::vector<OutputBound>& MlpBounder::Bound(const Eigen::VectorXd& in_lo, const Eigen::VectorXd& in_hi,
                                                  MlpBoundMethod method) {
  Inputs(in_lo, in_hi);
  const bool ibp = method != MlpBoundMethod::kCrown, crown = method != MlpBoundMethod::kIbp;
  const int H = static_cast<int>(spec_.layers.size()) - 1;
  for (int i = 1; i <= H; ++i) {
    if (crown) Crown(i);
    if (ibp) Ibp(i, crown);
    Relax(i);
  }
  // The linear output layer, as layer H + 1 without tanh.
  const MlpLayer& Wout = spec_.layers.back();
  if (ibp) Ibp(H + 1, false);
  const Layer& Lout = layers_.back();
  for (Eigen::Index o = 0; o < Wout.weight.rows(); ++o) {
    OutputBound& ob = out_[static_cast<std::size_t>(o)];
    const Interval off(spec_.output_offset(o)), scale(spec_.output_scale(o));
    ob.ibp = ibp ? off + scale * Interval(Lout.lo(o), Lout.hi(o)) : Interval::Entire();
    ob.crown = Interval::Entire();
    if (crown) {
      A_.resize(2, Wout.weight.cols());
      A_.row(0) = Wout.weight.row(o);
      A_.row(1) = -Wout.weight.row(o);
      K_.resize(2);
      K_ << Wout.bias(o), -Wout.bias(o);
      Backward(H, &A_, &K_);
      LinearBound lo, neg;
      const double l = Concretise(A_, K_, 0, &lo), nh = Concretise(A_, K_, 1, &neg);
      // out >= lo.b + lo.a s and -out >= neg.b + neg.a s; in physical units (scale > 0).
      ob.lower.b = off + scale * lo.b;
      ob.upper.b = off - scale * neg.b;
      ob.lower.a.resize(lo.a.size());
      ob.upper.a.resize(lo.a.size());
      for (std::size_t j = 0; j < lo.a.size(); ++j) {
        ob.lower.a[j] = scale * lo.a[j];
        ob.upper.a[j] = -(scale * neg.a[j]);
      }
      ob.crown = Interval((off + scale * Interval(l)).lo, (off - scale * Interval(nh)).hi);
    }
    ob.best = Intersect(ob.ibp, ob.crown);
    ISIM_CHECK(!IsEmpty(ob.best), "MlpBounder: IBP and CROWN bounds do not overlap (unsound bounds)");
    if (!crown) {
      ob.lower = {std::vector<Interval>(static_cast<std::size_t>(spec_.input_dim()), Interval(0.0)), Interval(ob.best.lo)};
      ob.upper = {std::vector<Interval>(static_cast<std::size_t>(spec_.input_dim()), Interval(0.0)), Interval(ob.best.hi)};
    }
  }
  return out_;
}

}  // namespace isim::policy::method
