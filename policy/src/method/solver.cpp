#include "isim/policy/method/solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "isim/base/random.hpp"

namespace isim::policy::method {

const char* ToString(SolveStatus s) {
  switch (s) {
    case SolveStatus::kExact: return "exact";
    case SolveStatus::kInexact: return "inexact";
    case SolveStatus::kInfeasible: return "infeasible";
    case SolveStatus::kEquilibrium: return "equilibrium";
  }
  return "?";
}

bool MeetsCondition(double D, double W, double eta, double tolerance) {
  return D < 0 && std::abs(D + eta * W) <= tolerance * std::max(1.0, eta * W);
}

namespace {

// One search for one state. phi(u) = D(x, u) + eta W(x); the root of phi is the target.
class Search {
 public:
  Search(const Problem& p, const Eigen::VectorXd& x, const SolverConfig& cfg, ProblemWorkspace* ws)
      : p_(p), x_(x), cfg_(cfg), ws_(ws), m_(p.input_dim()) {
    w_ = p.W(x);
    eta_w_ = p.eta * w_;
    tol_ = cfg.tolerance * std::max(1.0, eta_w_);
    g_.resize(m_);
    trial_.resize(m_);
  }

  double w() const { return w_; }
  double eta_w() const { return eta_w_; }
  int evaluations() const { return evals_; }

  // Done: within tolerance and strictly D < 0 (phi < eta W).
  bool Done(double f) const { return std::abs(f) <= tol_ && f < eta_w_; }

  double Phi(const Eigen::VectorXd& u) {
    ++evals_;
    const double f = EvalD(p_, x_, u, ws_) + eta_w_;
    Record(u, f);
    return f;
  }

  // Projected Gauss-Newton from u0. Returns true when Done.
  bool GaussNewton(const Eigen::VectorXd& u0) {
    Eigen::VectorXd u = u0;
    double f = Phi(u);
    for (int it = 0; it < cfg_.max_iterations; ++it) {
      if (Done(f)) return true;
      Gradient(u, &g_);
      // Inputs at a bound whose descent direction -f*g points outward are held fixed.
      for (int i = 0; i < m_; ++i)
        if ((u(i) <= p_.u_lo(i) && f * g_(i) > 0) || (u(i) >= p_.u_hi(i) && f * g_(i) < 0)) g_(i) = 0;
      const double gg = g_.squaredNorm();
      if (!(gg > 0) || !std::isfinite(gg)) return false;  // stationary point of |phi|
      const Eigen::VectorXd step = (-f / gg) * g_;
      double alpha = 1.0;
      bool accepted = false;
      for (int ls = 0; ls < 50; ++ls, alpha *= 0.5) {
        trial_ = (u + alpha * step).cwiseMax(p_.u_lo).cwiseMin(p_.u_hi);
        const double ft = Phi(trial_);
        if (std::abs(ft) <= (1.0 - 1e-4 * alpha) * std::abs(f)) {
          accepted = true;
          u = trial_;
          f = ft;
          break;
        }
      }
      if (!accepted) return false;
    }
    return Done(f);
  }

  // Bisection between the best positive and best negative points seen. True when Done.
  bool Bisect() {
    if (!have_pos_ || !have_neg_) return false;
    const Eigen::VectorXd a = pos_u_, b = neg_u_;  // phi(a) > 0 > phi(b)
    double t_pos = 0.0, t_neg = 1.0;
    Eigen::VectorXd u(m_);
    for (int it = 0; it < cfg_.bisection_iterations; ++it) {
      const double t = 0.5 * (t_pos + t_neg);
      if (t == t_pos || t == t_neg) break;  // no representable midpoint left
      u = a + t * (b - a);
      const double f = Phi(u);
      if (Done(f)) return true;
      if (f > 0) t_pos = t; else t_neg = t;
    }
    return Done(best_f_);
  }

  const Eigen::VectorXd& best_u() const { return best_u_; }
  double best_f() const { return best_f_; }

 private:
  void Record(const Eigen::VectorXd& u, double f) {
    if (!std::isfinite(f)) return;
    // Exact hits and D < 0 rank first; then the smallest |phi|.
    const bool better = !have_best_ || Rank(f) < Rank(best_f_);
    if (better) {
      best_u_ = u;
      best_f_ = f;
      have_best_ = true;
    }
    if (f > 0 && (!have_pos_ || f < pos_f_)) {
      pos_u_ = u;
      pos_f_ = f;
      have_pos_ = true;
    }
    if (f < 0 && (!have_neg_ || f > neg_f_)) {
      neg_u_ = u;
      neg_f_ = f;
      have_neg_ = true;
    }
  }
  // Ordering key for "best point": feasible (D < 0) before infeasible, then |phi|.
  double Rank(double f) const { return (f < eta_w_ ? 0.0 : 1e300) + std::abs(f); }

  void Gradient(const Eigen::VectorXd& u, Eigen::VectorXd* g) {
    if (p_.dDdu) {
      p_.dDdu(x_, u, g);
      return;
    }
    Eigen::VectorXd a = u, b = u;
    for (int i = 0; i < m_; ++i) {
      const double h = cfg_.fd_step * std::max(1.0, std::abs(u(i)));
      a(i) = std::min(u(i) + h, p_.u_hi(i));
      b(i) = std::max(u(i) - h, p_.u_lo(i));
      (*g)(i) = (Phi(a) - Phi(b)) / (a(i) - b(i));
      a(i) = b(i) = u(i);
    }
  }

  const Problem& p_;
  const Eigen::VectorXd& x_;
  const SolverConfig& cfg_;
  ProblemWorkspace* ws_;
  const int m_;
  double w_ = 0, eta_w_ = 0, tol_ = 0;
  int evals_ = 0;
  Eigen::VectorXd g_, trial_;
  bool have_best_ = false, have_pos_ = false, have_neg_ = false;
  Eigen::VectorXd best_u_, pos_u_, neg_u_;
  double best_f_ = 0, pos_f_ = 0, neg_f_ = 0;
};

}  // namespace

SolveResult SolveInput(const Problem& p, const Eigen::VectorXd& x, const SolverConfig& cfg,
                       std::uint64_t stream_seed, ProblemWorkspace* ws) {
  const int m = p.input_dim();
  Search s(p, x, cfg, ws);
  SolveResult r;
  r.W = s.w();
  const Eigen::VectorXd centre = 0.5 * (p.u_lo + p.u_hi);
  auto finish = [&](SolveStatus st, const Eigen::VectorXd& u, double f) {
    r.u = u;
    r.D = f - s.eta_w();
    r.residual = std::abs(f);
    r.status = st;
    r.evaluations = s.evaluations();
    return r;
  };
  if (!(r.W > 0)) {
    const double f = s.Phi(centre);
    return finish(SolveStatus::kEquilibrium, centre, f);
  }
  auto done = [&]() { return finish(SolveStatus::kExact, s.best_u(), s.best_f()); };

  // 1. From the centre of the input box (deterministic, gives a smooth u(x) for regression).
  if (s.GaussNewton(centre)) return done();
  if (s.Bisect()) return done();

  // 2. Other starts: box corners for small input dimensions, then seeded random points.
  std::vector<Eigen::VectorXd> starts;
  if (m <= 3)
    for (int k = 0; k < (1 << m); ++k) {
      Eigen::VectorXd c(m);
      for (int i = 0; i < m; ++i) c(i) = (k >> i & 1) ? p.u_hi(i) : p.u_lo(i);
      starts.push_back(c);
    }
  SplitMix64 rng(stream_seed);
  for (int k = 0; k < cfg.random_starts; ++k) {
    Eigen::VectorXd c(m);
    for (int i = 0; i < m; ++i) c(i) = p.u_lo(i) + Uniform01(&rng) * (p.u_hi(i) - p.u_lo(i));
    starts.push_back(c);
  }
  // Evaluating every start first may already bracket the root.
  std::vector<std::pair<double, std::size_t>> order;
  for (std::size_t k = 0; k < starts.size(); ++k) {
    const double f = s.Phi(starts[k]);
    if (s.Done(f)) return done();
    order.push_back({std::abs(f), k});
  }
  if (s.Bisect()) return done();
  std::sort(order.begin(), order.end());
  for (const auto& [af, k] : order) {
    (void)af;
    if (s.GaussNewton(starts[k])) return done();
    if (s.Bisect()) return done();
  }

  // 3. No root in the box: the best point is the constrained minimiser of |phi|.
  const double f = s.best_f();
  const bool feasible = f < s.eta_w();  // D < 0
  return finish(feasible ? SolveStatus::kInexact : SolveStatus::kInfeasible, s.best_u(), f);
}

}  // namespace isim::policy::method
