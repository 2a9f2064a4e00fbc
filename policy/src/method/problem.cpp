#include "isim/policy/method/problem.hpp"

#include <cmath>
#include <sstream>

#include "isim/base/format.hpp"
#include "isim/base/random.hpp"
#include "isim/base/errors.hpp"

namespace isim::policy::method {

std::vector<int> Problem::PolicyInputs() const {
  if (!policy_inputs.empty()) return policy_inputs;
  std::vector<int> all(state_names.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  return all;
}

std::vector<std::string> Problem::PolicyInputNames() const {
  std::vector<std::string> names;
  for (int i : PolicyInputs()) names.push_back(state_names.at(static_cast<std::size_t>(i)));
  return names;
}

double EvalD(const Problem& p, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
             ProblemWorkspace* ws) {
  if (ws->xdot.size() != x.size()) ws->xdot.resize(x.size());
  if (ws->grad.size() != x.size()) ws->grad.resize(x.size());
  p.f(x, u, &ws->xdot);
  p.dVdx(x, &ws->grad);
  return ws->grad.dot(ws->xdot);
}

namespace {

std::string Describe(const Eigen::VectorXd& x) {
  std::ostringstream os;
  os << "(";
  for (Eigen::Index i = 0; i < x.size(); ++i) os << (i ? ", " : "") << x(i);
  os << ")";
  return os.str();
}

}  // namespace

void ValidateProblem(const Problem& p, const std::string& key) {
  auto bad = [&](const std::string& sub, const std::string& msg) {
    throw InputError("key '" + (sub.empty() ? key : key + "." + sub) + "': " + msg);
  };
  const int n = p.state_dim(), m = p.input_dim();
  if (n == 0) bad("", "problem has no states");
  if (m == 0) bad("", "problem has no inputs");
  if (p.roi_lo.size() != n || p.roi_hi.size() != n) bad("roi", "needs one range per state");
  if (p.u_lo.size() != m || p.u_hi.size() != m) bad("input_bounds", "needs one range per input");
  for (int i = 0; i < n; ++i)
    if (!(p.roi_lo(i) < p.roi_hi(i)) || !std::isfinite(p.roi_lo(i)) || !std::isfinite(p.roi_hi(i)))
      bad("roi." + p.state_names[i], "empty or non-finite range [" + FormatDouble(p.roi_lo(i)) +
                                         ", " + FormatDouble(p.roi_hi(i)) + "] (need lo < hi)");
  for (int i = 0; i < m; ++i)
    if (!(p.u_lo(i) < p.u_hi(i)) || !std::isfinite(p.u_lo(i)) || !std::isfinite(p.u_hi(i)))
      bad("input_bounds." + p.input_names[i],
          "empty or non-finite range [" + FormatDouble(p.u_lo(i)) + ", " +
              FormatDouble(p.u_hi(i)) + "] (need lo < hi)");
  if (!(p.eta > 0) || !std::isfinite(p.eta))
    bad("eta", "must be a finite number > 0, got " + FormatDouble(p.eta));
  if (!p.f || !p.V || !p.dVdx || !p.W) bad("", "f, V, dV/dx and W must all be set");
  for (int i : p.PolicyInputs())
    if (i < 0 || i >= n) bad("policy_inputs", "index " + std::to_string(i) + " is not a state");
  for (int i : p.certify.equilibrium_states)
    if (i < 0 || i >= n) bad("certify.equilibrium_states", "index " + std::to_string(i) + " is not a state");

  // Probe V, W and dV/dx: the 3^n points {lo, mid, hi} (n <= 8) plus seeded random points.
  std::vector<Eigen::VectorXd> probes;
  if (n <= 8) {
    int total = 1;
    for (int i = 0; i < n; ++i) total *= 3;
    for (int k = 0; k < total; ++k) {
      Eigen::VectorXd x(n);
      int r = k;
      for (int i = 0; i < n; ++i, r /= 3)
        x(i) = p.roi_lo(i) + 0.5 * (r % 3) * (p.roi_hi(i) - p.roi_lo(i));
      probes.push_back(x);
    }
  }
  SplitMix64 rng(0x5eed);
  for (int k = 0; k < 64; ++k) {
    Eigen::VectorXd x(n);
    for (int i = 0; i < n; ++i) x(i) = p.roi_lo(i) + Uniform01(&rng) * (p.roi_hi(i) - p.roi_lo(i));
    probes.push_back(x);
  }
  Eigen::VectorXd g(n);
  for (const auto& x : probes) {
    const double v = p.V(x), w = p.W(x);
    if (!std::isfinite(v) || v < 0) bad("V", "V(x) must be finite and >= 0; V" + Describe(x) + " = " + FormatDouble(v));
    if (!std::isfinite(w) || w < 0 || (v > 0 && !(w > 0)))
      bad("W", "W(x) must be positive wherever V(x) > 0 (W(0) = 0); W" + Describe(x) + " = " +
                   FormatDouble(w));
    p.dVdx(x, &g);
    for (int i = 0; i < n; ++i) {
      const double h = 1e-6 * std::max(1.0, std::abs(x(i)));
      Eigen::VectorXd a = x, b = x;
      a(i) += h;
      b(i) -= h;
      const double fd = (p.V(a) - p.V(b)) / (2 * h);
      ISIM_CHECK(std::abs(fd - g(i)) <= 1e-4 * std::max(1.0, std::abs(fd)),
                 "problem '" + p.name + "': dV/dx[" + std::to_string(i) + "] disagrees with " +
                     "finite differences of V at " + Describe(x));
    }
  }
}

}  // namespace isim::policy::method
