#include "isim/policy/method/dataset.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <thread>

#include "isim/base/format.hpp"
#include "isim/base/random.hpp"
#include "isim/base/errors.hpp"

namespace isim::policy::method {

void ValidateDatasetConfig(const DatasetConfig& cfg, const Problem& p, const std::string& key) {
  if (cfg.sampling == "grid") {
    if (static_cast<int>(cfg.grid.size()) != p.state_dim())
      throw InputError("key '" + key + ".grid': needs one count per state (" +
                       std::to_string(p.state_dim()) + "), got " + std::to_string(cfg.grid.size()));
    double total = 1;
    for (int c : cfg.grid) total *= c;
    if (total > 1e8) throw InputError("key '" + key + ".grid': more than 1e8 grid points");
  }
  for (const auto& name : cfg.log_spaced) {
    const auto it = std::find(p.state_names.begin(), p.state_names.end(), name);
    if (it == p.state_names.end())
      throw InputError("key '" + key + ".log_spaced': '" + name + "' is not a state of " + p.name);
    if (!(p.roi_lo(it - p.state_names.begin()) > 0))
      throw InputError("key '" + key + ".log_spaced': '" + name + "' needs a RoI with lo > 0");
  }
}

namespace {

// Maps t in [0, 1] to state i's RoI range, linearly or logarithmically.
double FromUnit(const Problem& p, const std::vector<bool>& log_dim, int i, double t) {
  const double lo = p.roi_lo(i), hi = p.roi_hi(i);
  if (log_dim[static_cast<std::size_t>(i)]) return std::min(hi, lo * std::pow(hi / lo, t));
  return lo + (hi - lo) * t;
}

// Point k of a grid with `counts` per state over the RoI (endpoints included; a count of 1 is
// the midpoint). The first state varies fastest.
Eigen::VectorXd GridPoint(const Problem& p, const std::vector<bool>& log_dim,
                          const std::vector<int>& counts, long long k) {
  Eigen::VectorXd x(p.state_dim());
  for (int i = 0; i < p.state_dim(); ++i) {
    const int c = counts[static_cast<std::size_t>(i)];
    const long long idx = k % c;
    k /= c;
    x(i) = FromUnit(p, log_dim, i, c == 1 ? 0.5 : static_cast<double>(idx) / (c - 1));
  }
  return x;
}

}  // namespace

Dataset SearchDataset(const Problem& p, const DatasetConfig& cfg, std::uint64_t seed, int threads,
                      const ProgressFn& progress) {
  ValidateDatasetConfig(cfg, p, "dataset");
  const int n = p.state_dim(), m = p.input_dim();
  long long total = cfg.samples;
  if (cfg.sampling == "grid") {
    total = 1;
    for (int c : cfg.grid) total *= c;
  }
  // 1. The states, in a fixed order.
  std::vector<bool> log_dim(static_cast<std::size_t>(n), false);
  for (const auto& name : cfg.log_spaced)
    log_dim[static_cast<std::size_t>(std::find(p.state_names.begin(), p.state_names.end(), name) -
                                     p.state_names.begin())] = true;
  Eigen::MatrixXd states(n, total);
  if (cfg.sampling == "grid") {
    for (long long k = 0; k < total; ++k) states.col(k) = GridPoint(p, log_dim, cfg.grid, k);
  } else {
    std::mt19937_64 rng(DeriveSeed(seed, 1));
    for (long long k = 0; k < total; ++k)
      for (int i = 0; i < n; ++i) states(i, k) = FromUnit(p, log_dim, i, Uniform01(&rng));
  }
  // 2. Solve each state; state k's random starts come from its own stream (thread-independent).
  const std::uint64_t solver_seed = DeriveSeed(seed, 2);
  std::vector<SolveResult> results(static_cast<std::size_t>(total));
  threads = std::max(1, threads);
  const long long block = 8192;
  for (long long b0 = 0; b0 < total; b0 += block) {
    const long long b1 = std::min(total, b0 + block);
    auto work = [&](int t) {
      ProblemWorkspace ws;
      Eigen::VectorXd x(n);
      for (long long k = b0 + t; k < b1; k += threads) {
        x = states.col(k);
        results[static_cast<std::size_t>(k)] =
            SolveInput(p, x, cfg.solver, DeriveSeed(solver_seed, static_cast<std::uint64_t>(k)), &ws);
      }
    };
    if (threads == 1) {
      work(0);
    } else {
      std::vector<std::thread> pool;
      for (int t = 0; t < threads; ++t) pool.emplace_back(work, t);
      for (auto& th : pool) th.join();
    }
    if (progress) progress(b1, total);
  }
  // 3. Keep the valid points, in sampling order.
  Dataset d;
  d.state_names = p.state_names;
  d.input_names = p.input_names;
  d.eta = p.eta;
  d.tolerance = cfg.solver.tolerance;
  d.sampled = total;
  std::vector<long long> keep;
  for (long long k = 0; k < total; ++k) {
    const SolveResult& r = results[static_cast<std::size_t>(k)];
    d.evaluations += r.evaluations;
    switch (r.status) {
      case SolveStatus::kExact: keep.push_back(k); break;
      case SolveStatus::kInexact:
        if (cfg.inexact == "keep") {
          keep.push_back(k);
          ++d.kept_inexact;
        } else {
          ++d.excluded_inexact;
        }
        break;
      case SolveStatus::kInfeasible: ++d.excluded_infeasible; break;
      case SolveStatus::kEquilibrium: ++d.excluded_equilibrium; break;
    }
  }
  const Eigen::Index N = static_cast<Eigen::Index>(keep.size());
  d.kept = N;
  d.x.resize(n, N);
  d.u.resize(m, N);
  d.D.resize(N);
  d.W.resize(N);
  d.residual.resize(N);
  for (Eigen::Index j = 0; j < N; ++j) {
    const long long k = keep[static_cast<std::size_t>(j)];
    const SolveResult& r = results[static_cast<std::size_t>(k)];
    d.x.col(j) = states.col(k);
    d.u.col(j) = r.u;
    d.D(j) = r.D;
    d.W(j) = r.W;
    d.residual(j) = r.residual;
  }
  return d;
}

std::string DatasetToCsv(const Dataset& d, const std::string& problem_name) {
  std::ostringstream os;
  os << "# interceptsim dataset (Eq. searchingdatacondition)\n";
  os << "# problem=" << problem_name << " eta=" << FormatDouble(d.eta)
     << " tolerance=" << FormatDouble(d.tolerance) << " state_dim=" << d.x.rows()
     << " input_dim=" << d.u.rows() << "\n";
  os << "# sampled=" << d.sampled << " kept=" << d.kept << " kept_inexact=" << d.kept_inexact
     << " excluded_infeasible=" << d.excluded_infeasible
     << " excluded_inexact=" << d.excluded_inexact
     << " excluded_equilibrium=" << d.excluded_equilibrium << "\n";
  for (const auto& s : d.state_names) os << s << ",";
  for (const auto& s : d.input_names) os << s << ",";
  os << "D,W,residual\n";
  std::string line;
  for (Eigen::Index j = 0; j < d.x.cols(); ++j) {
    line.clear();
    for (Eigen::Index i = 0; i < d.x.rows(); ++i) line += FormatDouble(d.x(i, j)) + ",";
    for (Eigen::Index i = 0; i < d.u.rows(); ++i) line += FormatDouble(d.u(i, j)) + ",";
    line += FormatDouble(d.D(j)) + "," + FormatDouble(d.W(j)) + "," + FormatDouble(d.residual(j));
    os << line << "\n";
  }
  return os.str();
}

Dataset DatasetFromCsv(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  std::string line;
  Dataset d;
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  int lineno = 0, state_dim = -1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    if (line[0] == '#') {
      std::istringstream ls(line.substr(1));
      std::string tok;
      while (ls >> tok) {
        const auto eq = tok.find('=');
        if (eq == std::string::npos) continue;
        const std::string k = tok.substr(0, eq), v = tok.substr(eq + 1);
        if (k == "eta") d.eta = std::stod(v);
        else if (k == "tolerance") d.tolerance = std::stod(v);
        else if (k == "sampled") d.sampled = std::stoll(v);
        else if (k == "kept") d.kept = std::stoll(v);
        else if (k == "kept_inexact") d.kept_inexact = std::stoll(v);
        else if (k == "excluded_infeasible") d.excluded_infeasible = std::stoll(v);
        else if (k == "excluded_inexact") d.excluded_inexact = std::stoll(v);
        else if (k == "excluded_equilibrium") d.excluded_equilibrium = std::stoll(v);
        else if (k == "state_dim") state_dim = std::stoi(v);
      }
      continue;
    }
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream cs(line);
    while (std::getline(cs, cell, ',')) cells.push_back(cell);
    if (header.empty()) {
      header = cells;
      continue;
    }
    if (cells.size() != header.size())
      throw InputError(source + ":" + std::to_string(lineno) + ": expected " +
                       std::to_string(header.size()) + " columns");
    std::vector<double> row;
    for (const auto& c : cells) {
      char* end = nullptr;
      const double v = std::strtod(c.c_str(), &end);
      if (end == c.c_str() || *end != '\0')
        throw InputError(source + ":" + std::to_string(lineno) + ": not a number: '" + c + "'");
      row.push_back(v);
    }
    rows.push_back(std::move(row));
  }
  if (header.size() < 4 || header[header.size() - 3] != "D")
    throw InputError(source + ": not a dataset CSV (header must end with D,W,residual)");
  const std::size_t cols = header.size() - 3;
  if (state_dim < 1 || static_cast<std::size_t>(state_dim) >= cols)
    throw InputError(source + ": dataset header lacks a valid state_dim");
  const std::size_t n_state = static_cast<std::size_t>(state_dim);
  d.state_names.assign(header.begin(), header.begin() + static_cast<long>(n_state));
  d.input_names.assign(header.begin() + static_cast<long>(n_state), header.begin() + static_cast<long>(cols));
  const Eigen::Index N = static_cast<Eigen::Index>(rows.size());
  d.x.resize(static_cast<Eigen::Index>(n_state), N);
  d.u.resize(static_cast<Eigen::Index>(cols - n_state), N);
  d.D.resize(N);
  d.W.resize(N);
  d.residual.resize(N);
  for (Eigen::Index j = 0; j < N; ++j) {
    const auto& r = rows[static_cast<std::size_t>(j)];
    for (std::size_t i = 0; i < n_state; ++i) d.x(static_cast<Eigen::Index>(i), j) = r[i];
    for (std::size_t i = n_state; i < cols; ++i) d.u(static_cast<Eigen::Index>(i - n_state), j) = r[i];
    d.D(j) = r[cols];
    d.W(j) = r[cols + 1];
    d.residual(j) = r[cols + 2];
  }
  return d;
}

}  // namespace isim::policy::method
