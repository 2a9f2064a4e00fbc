// Fixtures for the certification tests: the shipped policy, three deliberately bad networks
// built from its x network, an independent long-double evaluation of a network, and the
// counterexample searches (verify's dense grid, projected gradient ascent on D).
#pragma once

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "isim/policy/method/certify.hpp"
#include "isim/policy/method/paper_ibvs.hpp"
#include "isim/policy/method/paper_ibvs_certify.hpp"
#include "isim/policy/method/policy_file.hpp"
#include "isim/render/image_kinematics.hpp"

namespace isim::policy::method::testing {

inline const std::string kShippedPolicy = std::string(ISIM_POLICY_DIR) + "/networks/paper_ibvs.json";

// The network's output in long double (tanhl), inputs clamped as paper_nn clamps them: the
// reference the bounds must enclose.
inline long double EvalLongDouble(const MlpSpec& s, const Eigen::VectorXd& x) {
  Eigen::VectorXd lo, hi;
  PaperNnClamps(s, &lo, &hi);
  std::vector<long double> z(static_cast<std::size_t>(s.input_dim()));
  for (int j = 0; j < s.input_dim(); ++j)
    z[static_cast<std::size_t>(j)] = (static_cast<long double>(std::min(std::max(x(j), lo(j)), hi(j))) - s.input_offset(j)) /
                                     static_cast<long double>(s.input_scale(j));
  for (std::size_t l = 0; l < s.layers.size(); ++l) {
    const MlpLayer& L = s.layers[l];
    std::vector<long double> y(static_cast<std::size_t>(L.bias.size()));
    for (Eigen::Index r = 0; r < L.weight.rows(); ++r) {
      long double acc = L.bias(r);
      for (Eigen::Index c = 0; c < L.weight.cols(); ++c) acc += static_cast<long double>(L.weight(r, c)) * z[static_cast<std::size_t>(c)];
      y[static_cast<std::size_t>(r)] = l + 1 < s.layers.size() ? tanhl(acc) : acc;
    }
    z.swap(y);
  }
  return s.output_offset(0) + static_cast<long double>(s.output_scale(0)) * z[0];
}

// A copy of `net` with extra hidden neurons (appended to each hidden layer, zero weights to and
// from the existing ones), for the bad networks below.
inline MlpSpec Widen(const MlpSpec& net, const std::vector<int>& extra) {
  MlpSpec s = net;
  std::vector<int> added(s.layers.size(), 0);
  for (std::size_t l = 0; l + 1 < s.layers.size(); ++l) added[l] = extra[l];
  int prev_extra = 0;
  for (std::size_t l = 0; l < s.layers.size(); ++l) {
    MlpLayer& L = s.layers[l];
    const Eigen::Index rows = L.weight.rows() + added[l], cols = L.weight.cols() + prev_extra;
    Eigen::MatrixXd W = Eigen::MatrixXd::Zero(rows, cols);
    W.topLeftCorner(L.weight.rows(), L.weight.cols()) = L.weight;
    Eigen::VectorXd b = Eigen::VectorXd::Zero(rows);
    b.head(L.bias.size()) = L.bias;
    L.weight = W;
    L.bias = b;
    prev_extra = added[l];
  }
  return s;
}

// Bad network 1, a large violating region: the output shifted down by 40 m/s, so for pbar > 0
// the command is too small wherever pbar (v_z + eta c_z) < 40 (D_x >= 0 there).
inline MlpSpec LargeRegionNetwork(const MlpSpec& x) {
  MlpSpec s = x;
  s.output_offset(0) -= 40.0;
  return s;
}

// Bad network 2, a thin violating sliver: 100 m/s subtracted for pbar_x in [a, b] = [0.5005,
// 0.5045] (steps of slope 4000 per unit pbar), a sliver between the pbar points of verify's
// full-RoI grid (-1 + 2i/99: 0.4949 and 0.5152). Inside it D_x > 0 for every other state.
inline constexpr double kSliverLo = 0.5005, kSliverHi = 0.5045;
inline MlpSpec SliverNetwork(const MlpSpec& x) {
  MlpSpec s = Widen(x, {2, 1, 1});
  const double k = 4000.0, g = 10.0, H = 100.0;
  const Eigen::Index r1 = x.layers[0].weight.rows(), r2 = x.layers[1].weight.rows(), r3 = x.layers[2].weight.rows();
  // pbar enters as (pbar - offset) / scale.
  const double off = x.input_offset(0), sc = x.input_scale(0);
  s.layers[0].weight(r1, 0) = k * sc;
  s.layers[0].bias(r1) = k * (off - kSliverLo);
  s.layers[0].weight(r1 + 1, 0) = k * sc;
  s.layers[0].bias(r1 + 1) = k * (off - kSliverHi);
  // t_a - t_b is about 2 inside the sliver and 0 outside: layer 2 turns it into +-1, layer 3 keeps it.
  s.layers[1].weight(r2, r1) = g;
  s.layers[1].weight(r2, r1 + 1) = -g;
  s.layers[1].bias(r2) = -g;
  s.layers[2].weight(r3, r2) = g;
  // The output gains -H (z + 1) / 2: -H inside, about 0 outside.
  const double w = H / (2.0 * x.output_scale(0));
  s.layers[3].weight(0, r3) = -w;
  s.layers[3].bias(0) -= w;
  return s;
}

// Bad network 3, huge weights: the first layer's weights and biases times 1000 (every neuron a
// near-step), and a chain of two neurons with weights 1e155 (its products overflow in the
// bounds' backward pass) that adds 3 sign(pbar_x) m/s to the output.
inline MlpSpec HugeWeightNetwork(const MlpSpec& x) {
  MlpSpec s = Widen(x, {1, 1, 1});
  const Eigen::Index r1 = x.layers[0].weight.rows(), r2 = x.layers[1].weight.rows(), r3 = x.layers[2].weight.rows();
  s.layers[0].weight.topRows(r1) *= 1000.0;
  s.layers[0].bias.head(r1) *= 1000.0;
  s.layers[0].weight(r1, 0) = 1e155;
  s.layers[1].weight(r2, r1) = 1e155;
  s.layers[2].weight(r3, r2) = 1.0;
  s.layers[3].weight(0, r3) = 3.0 / std::tanh(1.0) / x.output_scale(0);
  return s;
}

// D(x, pi(x)) of one axis, the network evaluated as verify evaluates it.
class AxisD {
 public:
  AxisD(const Problem& p, const MlpSpec& net) : p_(p), eval_(net), pin_(p.PolicyInputs()) {}
  double operator()(const Eigen::VectorXd& x) {
    double in[8];
    for (std::size_t j = 0; j < pin_.size(); ++j) in[j] = x(pin_[j]);
    u_(0) = eval_.Eval1(in);
    return EvalD(p_, x, u_, &ws_);
  }

 private:
  const Problem& p_;
  MlpEvaluator eval_;
  std::vector<int> pin_;
  Eigen::VectorXd u_ = Eigen::VectorXd::Zero(1);
  ProblemWorkspace ws_;
};

// Projected gradient ascent on D over the RoI outside |x_0| < epsilon from `starts` seeded
// random states (central differences, steps relative to the RoI): every visited state with
// D >= 0.
inline std::vector<Eigen::VectorXd> AdversarialViolations(const Problem& p, const MlpSpec& net, double epsilon,
                                                          int starts, int steps, unsigned seed) {
  AxisD D(p, net);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0, 1);
  const int n = p.state_dim();
  const Eigen::VectorXd range = p.roi_hi - p.roi_lo;
  auto project = [&](Eigen::VectorXd* x) {
    *x = x->cwiseMax(p.roi_lo).cwiseMin(p.roi_hi);
    if (std::abs((*x)(0)) < epsilon) (*x)(0) = (*x)(0) < 0 ? -epsilon : epsilon;
  };
  std::vector<Eigen::VectorXd> found;
  for (int s = 0; s < starts; ++s) {
    Eigen::VectorXd x(n);
    for (int d = 0; d < n; ++d) x(d) = p.roi_lo(d) + u01(rng) * range(d);
    // Start near the equilibrium half of the time: the violations of these networks are there.
    if (s % 2 == 0) x(0) *= 0.1;
    project(&x);
    double step = 0.02;
    for (int k = 0; k < steps; ++k) {
      const double here = D(x);
      if (!(here < 0)) found.push_back(x);
      Eigen::VectorXd g(n);
      for (int d = 0; d < n; ++d) {
        const double h = 1e-6 * range(d);
        Eigen::VectorXd a = x, b = x;
        a(d) += h;
        b(d) -= h;
        g(d) = (D(a) - D(b)) / (2 * h) * range(d);  // per unit of normalised state
      }
      const double gn = g.norm();
      if (!(gn > 0) || !std::isfinite(gn)) break;
      Eigen::VectorXd next = x + step * (g / gn).cwiseProduct(range);
      project(&next);
      if (D(next) >= here) {
        x = next;
      } else {
        step *= 0.5;
      }
    }
  }
  return found;
}

// The states of a grid's violating points (D >= 0 where W > 0), by direct evaluation.
inline std::vector<Eigen::VectorXd> GridViolations(const Problem& p, const MlpSpec& net, const StateGrid& g) {
  AxisD D(p, net);
  const int n = p.state_dim();
  std::vector<Eigen::VectorXd> out;
  std::vector<int> idx(static_cast<std::size_t>(n), 0);
  Eigen::VectorXd x(n);
  for (long long cell = 0; cell < g.size(); ++cell) {
    for (int d = 0; d < n; ++d) x(d) = g.Value(d, idx[static_cast<std::size_t>(d)]);
    if (p.W(x) > 0 && render::ViolatesLyapunov(D(x))) out.push_back(x);
    for (int d = 0; d < n; ++d) {
      if (++idx[static_cast<std::size_t>(d)] < g.counts[static_cast<std::size_t>(d)]) break;
      idx[static_cast<std::size_t>(d)] = 0;
    }
  }
  return out;
}

// How many of `points` lie in a safe leaf of r (must be none).
inline long long InSafeBoxes(const CertifyResult& r, const std::vector<Eigen::VectorXd>& points) {
  long long bad = 0;
  for (const auto& x : points)
    for (int leaf : LeavesContaining(r, x))
      if (r.nodes[static_cast<std::size_t>(leaf)].status == BoxStatus::kSafe) {
        ++bad;
        break;
      }
  return bad;
}

}  // namespace isim::policy::method::testing
