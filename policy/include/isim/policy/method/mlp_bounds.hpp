// Sound bounds of a tanh network's outputs over a box of its inputs (certification,
// certify.hpp), as the policy flies: inputs clamped (paper_nn clamps v_z and c_z to the trained
// RoI), normalised, through the tanh layers and the linear output layer, de-normalised.
//
// Two bounds, and their intersection:
// - IBP, interval bound propagation: each layer's interval from the previous one's.
// - CROWN (Zhang et al. 2018, "Efficient neural network robustness certification with general
//   activation functions"): every tanh neuron is enclosed between two lines over its
//   pre-activation interval, a_L y + b_L <= tanh(y) <= a_U y + b_U; the output is then bounded
//   by linear functions of the inputs, found by propagating the objective backwards through the
//   lines and the weights. The pre-activation intervals of every layer come from the same
//   backward pass (and IBP: the tighter of the two). Lines: the chord and the tangent at the
//   midpoint on a one-sided interval (tanh is convex below 0, concave above), lines parallel to
//   the chord on an interval around 0; each line's offset is computed rigorously as the minimum
//   (maximum) of tanh(y) - a y over the interval, so any slope gives a valid line.
// The linear bounds are in the box's normalised coordinates s_j = (x_j - mid_j) / rad_j: the
// certifier uses them to keep the output's correlation with the states (affine.hpp).
//
// Soundness under floating point: scalar operations are interval arithmetic with outward
// rounding (interval.hpp); the matrix products of the backward pass are plain floating point,
// their rounding error bounded by gamma_n sum |x_i y_i| (Higham, Accuracy and Stability of
// Numerical Algorithms, 2002, Lemma 3.1 / eq. 3.5: any summation order, with or without FMA) and
// that bound subtracted from the offset, so every coefficient stays an exact double and every
// offset a rigorous bound. Overflow (huge weights) gives infinite bounds, never wrong ones.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "isim/policy/method/interval.hpp"
#include "isim/policy/method/mlp.hpp"

namespace isim::policy::method {

// A linear bound over the box: out >= b + sum_j a_j s_j (lower) or out <= ... (upper), with the
// exact real coefficients inside the intervals. A clamped input whose clamp is active in the box
// gets a_j = 0 (its term is in b).
struct LinearBound {
  std::vector<Interval> a;  // per network input
  Interval b;
};

struct OutputBound {
  Interval ibp, crown;  // the two bounds (an unused one is the whole line)
  Interval best;        // their intersection
  LinearBound lower, upper;  // CROWN's (with kIbp: constants, the IBP interval)
};

enum class MlpBoundMethod { kIbp, kCrown, kBoth };

// Two lines enclosing tanh over [lo, hi]: a_lo y + b_lo <= tanh(y) <= a_hi y + b_hi for every
// real y in [lo, hi] (exactly, for the doubles stored). Infinite ends give constant lines.
struct TanhLines {
  double a_lo = 0, b_lo = -1, a_hi = 0, b_hi = 1;
};
TanhLines TanhRelaxation(double lo, double hi);

class MlpBounder {
 public:
  // clamp_lo, clamp_hi: per network input, the clamp applied before the network (-inf / inf:
  // none). The spec must be valid (ValidateMlpSpec) with tanh hidden layers.
  MlpBounder(MlpSpec spec, Eigen::VectorXd clamp_lo, Eigen::VectorXd clamp_hi);
  ~MlpBounder();
  MlpBounder(MlpBounder&&) noexcept;

  const MlpSpec& spec() const { return spec_; }

  // Bounds over in_lo <= x <= in_hi (physical units, one entry per network input). Holds
  // scratch space: one instance per thread.
  const std::vector<OutputBound>& Bound(const Eigen::VectorXd& in_lo, const Eigen::VectorXd& in_hi,
                                        MlpBoundMethod method = MlpBoundMethod::kBoth);

 private:
  struct Layer;
  void Inputs(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi);
  void Ibp(int i, bool refine);
  void Crown(int i);
  void Relax(int i);
  // Turns the rows of A z_l + K (lower bounds for all x of the box; A: rows x width(l)) into
  // rows of A z_0 + K, through the layers' lines and weights.
  void Backward(int l, Eigen::MatrixXd* A, Eigen::VectorXd* K);
  // Lower values of the rows of A z_0 + K over the box.
  void LowerValues(const Eigen::MatrixXd& A, const Eigen::VectorXd& K, Eigen::VectorXd* low);
  // The linear bound and lower value of row r of A z_0 + K.
  double Concretise(const Eigen::MatrixXd& A, const Eigen::VectorXd& K, int r, LinearBound* lin) const;

  MlpSpec spec_;
  Eigen::VectorXd clamp_lo_, clamp_hi_;
  // Per layer i = 1..H+1 (index i-1; the last is the linear output layer): |W|, bounds, lines.
  std::vector<Layer> layers_;
  // The inputs: z_0 interval (and within z0mid +- z0rad), and for unclamped inputs
  // z_0 = z0c + z0r s exactly.
  std::vector<Interval> z0_, z0c_, z0r_;
  std::vector<char> linear_;
  Eigen::VectorXd z0mag_, z0mid_, z0rad_;
  // Scratch.
  Eigen::MatrixXd A_, B_, Babs_;
  Eigen::VectorXd K_, low_, ym_, ya_, yr_, s_, sa_, pen_, wz_;
  std::vector<OutputBound> out_;
};

}  // namespace isim::policy::method
