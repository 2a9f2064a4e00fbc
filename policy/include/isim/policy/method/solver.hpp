// The input search of Eq. searchingdatacondition for one state x:
//   minimise |D(x, u) + eta W(x)|  subject to  D(x, u) < 0  and  u_lo <= u <= u_hi.
//
// General numerical method (D may be nonlinear and non-monotone in u, any input dimension):
//  1. projected Gauss-Newton on phi(u) = D(x, u) + eta W(x) (minimum-norm step on the free
//     inputs, backtracking line search, bounds enforced by projection), from the box centre,
//     then from the box corners (input_dim <= 3) and seeded random starts;
//  2. whenever two evaluated points bracket phi = 0 (opposite signs), bisection on the segment
//     joining them (phi is continuous, the box convex) reaches the root to tolerance;
//  3. if no root exists in the box, the best point found is the constrained minimiser of |phi|:
//     kept as "inexact" when D < 0 there, "infeasible" when no start found D < 0.
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "isim/policy/method/problem.hpp"
#include "isim/base/serialize.hpp"

namespace isim::policy::method {

struct SolverConfig {
  double tolerance = 1e-9;   // exact when |D + eta W| <= tolerance * max(1, eta W)
  int max_iterations = 40;   // Gauss-Newton iterations per start
  int random_starts = 6;     // seeded random starts after the centre and corners
  int bisection_iterations = 200;
  double fd_step = 1e-6;     // relative finite-difference step for dD/du when not analytic

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("tolerance", &tolerance, Bounds::Positive());
    a->Visit("max_iterations", &max_iterations, Bounds::Closed(1, 10000));
    a->Visit("random_starts", &random_starts, Bounds::Closed(0, 10000));
    a->Visit("bisection_iterations", &bisection_iterations, Bounds::Closed(1, 10000));
    a->Visit("fd_step", &fd_step, Bounds::Open(0.0, 1.0));
  }
};

enum class SolveStatus {
  kExact,       // D < 0 and |D + eta W| within tolerance
  kInexact,     // D < 0, but the bounds keep |D + eta W| above tolerance (best in the box)
  kInfeasible,  // no u in the box with D < 0 was found
  kEquilibrium  // W(x) = 0: D < 0 with D -> -eta W = 0 has no minimiser
};

const char* ToString(SolveStatus s);

struct SolveResult {
  Eigen::VectorXd u;
  double D = 0, W = 0;
  double residual = 0;  // |D + eta W|
  SolveStatus status = SolveStatus::kInfeasible;
  int evaluations = 0;  // D evaluations spent
};

// Solves for one state. `stream_seed` seeds the random starts (only drawn when needed), so the
// result for a state does not depend on which thread or in which order states are solved.
SolveResult SolveInput(const Problem& p, const Eigen::VectorXd& x, const SolverConfig& cfg,
                       std::uint64_t stream_seed, ProblemWorkspace* ws);

// True when a result meets the dataset condition: D < 0, |D + eta W| <= tol * max(1, eta W).
bool MeetsCondition(double D, double W, double eta, double tolerance);

}  // namespace isim::policy::method
