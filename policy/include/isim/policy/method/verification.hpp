// Almost-Lyapunov verification (Liu et al. 2020, as used in the paper): resample the RoI on a
// dense grid, evaluate sgn D(x, c(x)) with the trained policy c, and report where D >= 0 — how
// much of the grid, and the largest connected violating region (size and where it lies).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "isim/policy/method/problem.hpp"

namespace isim::policy::method {

// A policy as the verifier sees it: policy inputs (k x B, the states Problem::PolicyInputs()
// selects, in that order) -> problem inputs (m x B). Must be safe to call from several threads.
using BatchPolicy = std::function<Eigen::MatrixXd(const Eigen::MatrixXd&)>;

// A box grid over the state: counts[i] points from lo[i] to hi[i] (endpoints included).
// A state with counts[i] == 1 is fixed at lo[i] (lo[i] == hi[i]).
struct StateGrid {
  std::string name;
  Eigen::VectorXd lo, hi;
  std::vector<int> counts;

  long long size() const;
  double Value(int dim, int index) const;
};

// A set of face-connected violating grid cells.
struct ViolationCluster {
  long long cells = 0;
  Eigen::VectorXd bbox_lo, bbox_hi;  // state coordinates of the cells' extent
  Eigen::VectorXd centroid;          // mean state of the cells
  double max_D = 0;                  // largest D in the cluster
};

struct VerifyResult {
  std::string name;
  std::vector<std::string> state_names;
  long long samples = 0;      // grid points with W > 0 (the ones checked)
  long long equilibrium = 0;  // grid points with W = 0 (D = 0 there by construction; skipped)
  long long violations = 0;   // points with D >= 0 (or non-finite D)
  double violation_fraction = 0;
  double min_D = 0, max_D = 0;
  Eigen::VectorXd violation_bbox_lo, violation_bbox_hi;  // extent of all violations (if any)
  int clusters = 0;
  ViolationCluster largest;
  // Per state, per grid index: {samples, violations} (the hyper-slab slices of the grid).
  std::vector<std::vector<std::pair<long long, long long>>> per_index;
  // Optional: D, u (row-major per point, grid order, first state fastest).
  Eigen::VectorXd D;
  Eigen::MatrixXd u;  // m x size()
};

// Verifies `policy` on `grid`. keep_values stores D and u per point (for maps: keep grids small).
VerifyResult VerifyGrid(const Problem& p, const BatchPolicy& policy, const StateGrid& grid,
                        int threads = 1, bool keep_values = false);

}  // namespace isim::policy::method
