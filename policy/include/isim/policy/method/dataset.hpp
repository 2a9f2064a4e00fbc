// Dataset search (Eq. searchingdatacondition): states x_j sampled in the RoI (uniform grid or
// seeded uniform random), u_j from SolveInput, states without a valid u excluded and counted.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "isim/policy/method/problem.hpp"
#include "isim/policy/method/solver.hpp"
#include "isim/base/serialize.hpp"

namespace isim::policy::method {

struct DatasetConfig {
  std::string sampling = "random";  // "random": `samples` uniform points; "grid": `grid` counts
  int samples = 40000;              // random sampling: number of states
  std::vector<int> grid;            // grid sampling: points per state (endpoints included)
  // States sampled with logarithmic density (log-uniform random, geometric grid); need lo > 0.
  // E.g. c_z_m: the D margin eta W is reached with |u| ~ c_z, so errors matter most at small c_z.
  std::vector<std::string> log_spaced;
  // States whose best u leaves |D + eta W| above tolerance (input bounds binding):
  // "exclude" (every kept point meets the condition) or "keep" (the paper's min, D < 0 only).
  std::string inexact = "exclude";
  SolverConfig solver;

  template <class Archive>
  void Serialize(Archive* a) {
    a->VisitChoice("sampling", &sampling, {"random", "grid"});
    a->Visit("samples", &samples, Bounds::Closed(1, 1e9));
    a->Visit("grid", &grid, Bounds::Closed(1, 1e6));
    a->Visit("log_spaced", &log_spaced);
    a->VisitChoice("inexact", &inexact, {"exclude", "keep"});
    a->Visit("solver", &solver);
  }
};

struct Dataset {
  std::vector<std::string> state_names, input_names;
  Eigen::MatrixXd x;  // state_dim x N, one column per kept point
  Eigen::MatrixXd u;  // input_dim x N
  Eigen::VectorXd D, W;
  Eigen::VectorXd residual;  // |D + eta W|
  double eta = 0, tolerance = 0;
  // Counts over all sampled states.
  long long sampled = 0, kept = 0, kept_inexact = 0;
  long long excluded_infeasible = 0, excluded_inexact = 0, excluded_equilibrium = 0;
  long long evaluations = 0;  // D evaluations spent by the solver

  long long excluded() const { return excluded_infeasible + excluded_inexact + excluded_equilibrium; }
  long long size() const { return static_cast<long long>(x.cols()); }
};

// Checks a config against a problem (grid size matches state_dim, ...). InputError naming `key`.
void ValidateDatasetConfig(const DatasetConfig& cfg, const Problem& p, const std::string& key);

// Progress callback: (states done, states total).
using ProgressFn = std::function<void(long long, long long)>;

// Samples and solves. Deterministic for (problem, cfg, seed) whatever `threads` is.
Dataset SearchDataset(const Problem& p, const DatasetConfig& cfg, std::uint64_t seed,
                      int threads = 1, const ProgressFn& progress = nullptr);

// CSV: '#' header lines (problem, eta, tolerance, counts), then a column header
// "<state names>,<input names>,D,W,residual" and one row per point (shortest exact round trip).
std::string DatasetToCsv(const Dataset& d, const std::string& problem_name);
Dataset DatasetFromCsv(const std::string& text, const std::string& source);

}  // namespace isim::policy::method
