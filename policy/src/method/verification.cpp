#include "isim/policy/method/verification.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <thread>

#include "isim/base/errors.hpp"
#include "isim/render/image_kinematics.hpp"

namespace isim::policy::method {

long long StateGrid::size() const {
  long long n = 1;
  for (int c : counts) n *= c;
  return n;
}

double StateGrid::Value(int dim, int index) const {
  const int c = counts[static_cast<std::size_t>(dim)];
  if (c == 1) return lo(dim);
  return lo(dim) + (hi(dim) - lo(dim)) * static_cast<double>(index) / (c - 1);
}

namespace {

// Runs fn(t, begin, end) on `threads` contiguous chunks of [0, n).
template <class Fn>
void ParallelChunks(long long n, int threads, Fn fn) {
  threads = static_cast<int>(std::max<long long>(1, std::min<long long>(threads, n)));
  if (threads == 1) {
    fn(0, 0LL, n);
    return;
  }
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t)
    pool.emplace_back([&, t] { fn(t, n * t / threads, n * (t + 1) / threads); });
  for (auto& th : pool) th.join();
}

}  // namespace

VerifyResult VerifyGrid(const Problem& p, const BatchPolicy& policy, const StateGrid& grid,
                        int threads, bool keep_values) {
  const int n = p.state_dim(), m = p.input_dim();
  ISIM_CHECK(grid.lo.size() == n && grid.hi.size() == n &&
                 static_cast<int>(grid.counts.size()) == n,
             "VerifyGrid: grid '" + grid.name + "' does not match the problem's states");
  for (int c : grid.counts) ISIM_CHECK(c >= 1, "VerifyGrid: counts must be >= 1");
  const std::vector<int> pin = p.PolicyInputs();
  const int k = static_cast<int>(pin.size());
  const long long total = grid.size();

  // 1. The policy on the sub-grid of the states it observes (evaluated once per combination).
  std::vector<long long> qstride(static_cast<std::size_t>(n), 0);
  long long P = 1;
  for (int j = 0; j < k; ++j) {
    qstride[static_cast<std::size_t>(pin[static_cast<std::size_t>(j)])] = P;
    P *= grid.counts[static_cast<std::size_t>(pin[static_cast<std::size_t>(j)])];
  }
  Eigen::MatrixXd U(m, P);
  ParallelChunks(P, threads, [&](int, long long b, long long e) {
    // Cache-sized chunks: Eigen zero-fills each product's destination, and small blocks are
    // reused from the heap instead of being mapped (and faulted in) afresh.
    const long long chunk = 2048;
    for (long long c0 = b; c0 < e; c0 += chunk) {
      const long long c1 = std::min(e, c0 + chunk);
      Eigen::MatrixXd in(k, c1 - c0);
      for (long long q = c0; q < c1; ++q) {
        long long r = q;
        for (int j = 0; j < k; ++j) {
          const int d = pin[static_cast<std::size_t>(j)];
          const int cnt = grid.counts[static_cast<std::size_t>(d)];
          in(j, q - c0) = grid.Value(d, static_cast<int>(r % cnt));
          r /= cnt;
        }
      }
      const Eigen::MatrixXd out = policy(in);
      ISIM_CHECK(out.rows() == m && out.cols() == c1 - c0, "VerifyGrid: policy returned a wrong shape");
      U.middleCols(c0, c1 - c0) = out;
    }
  });

  // 2. sgn D over the whole grid.
  std::vector<std::uint8_t> viol(static_cast<std::size_t>(total), 0);
  VerifyResult res;
  res.name = grid.name;
  res.state_names = p.state_names;
  if (keep_values) {
    res.D.resize(total);
    res.u.resize(m, total);
  }
  struct Acc {
    long long samples = 0, equilibrium = 0, violations = 0;
    double min_D = std::numeric_limits<double>::infinity(), max_D = -std::numeric_limits<double>::infinity();
    std::vector<std::vector<std::pair<long long, long long>>> per_index;
  };
  const int T = static_cast<int>(std::max<long long>(1, std::min<long long>(std::max(1, threads), total)));
  std::vector<Acc> acc(static_cast<std::size_t>(T));
  ParallelChunks(total, T, [&](int t, long long b, long long e) {
    Acc& a = acc[static_cast<std::size_t>(t)];
    a.per_index.resize(static_cast<std::size_t>(n));
    for (int d = 0; d < n; ++d) a.per_index[static_cast<std::size_t>(d)].assign(static_cast<std::size_t>(grid.counts[static_cast<std::size_t>(d)]), {0, 0});
    ProblemWorkspace ws;
    Eigen::VectorXd x(n), u(m);
    std::vector<int> idx(static_cast<std::size_t>(n));
    long long r = b;
    for (int d = 0; d < n; ++d) {
      idx[static_cast<std::size_t>(d)] = static_cast<int>(r % grid.counts[static_cast<std::size_t>(d)]);
      r /= grid.counts[static_cast<std::size_t>(d)];
    }
    for (long long cell = b; cell < e; ++cell) {
      long long q = 0;
      for (int d = 0; d < n; ++d) {
        x(d) = grid.Value(d, idx[static_cast<std::size_t>(d)]);
        q += qstride[static_cast<std::size_t>(d)] * idx[static_cast<std::size_t>(d)];
      }
      u = U.col(q);
      const double D = EvalD(p, x, u, &ws);
      if (keep_values) {
        res.D(cell) = D;
        res.u.col(cell) = u;
      }
      if (p.W(x) > 0) {
        ++a.samples;
        const bool bad = render::ViolatesLyapunov(D);
        if (bad) {
          ++a.violations;
          viol[static_cast<std::size_t>(cell)] = 1;
        }
        if (std::isfinite(D)) {
          a.min_D = std::min(a.min_D, D);
          a.max_D = std::max(a.max_D, D);
        }
        for (int d = 0; d < n; ++d) {
          auto& s = a.per_index[static_cast<std::size_t>(d)][static_cast<std::size_t>(idx[static_cast<std::size_t>(d)])];
          ++s.first;
          s.second += bad;
        }
      } else {
        ++a.equilibrium;
      }
      for (int d = 0; d < n; ++d) {  // next multi-index, first state fastest
        if (++idx[static_cast<std::size_t>(d)] < grid.counts[static_cast<std::size_t>(d)]) break;
        idx[static_cast<std::size_t>(d)] = 0;
      }
    }
  });
  res.min_D = std::numeric_limits<double>::infinity();
  res.max_D = -std::numeric_limits<double>::infinity();
  res.per_index.resize(static_cast<std::size_t>(n));
  for (int d = 0; d < n; ++d) res.per_index[static_cast<std::size_t>(d)].assign(static_cast<std::size_t>(grid.counts[static_cast<std::size_t>(d)]), {0, 0});
  for (const Acc& a : acc) {
    res.samples += a.samples;
    res.equilibrium += a.equilibrium;
    res.violations += a.violations;
    res.min_D = std::min(res.min_D, a.min_D);
    res.max_D = std::max(res.max_D, a.max_D);
    for (int d = 0; d < n; ++d)
      for (std::size_t i = 0; i < a.per_index[static_cast<std::size_t>(d)].size(); ++i) {
        res.per_index[static_cast<std::size_t>(d)][i].first += a.per_index[static_cast<std::size_t>(d)][i].first;
        res.per_index[static_cast<std::size_t>(d)][i].second += a.per_index[static_cast<std::size_t>(d)][i].second;
      }
  }
  res.violation_fraction = res.samples ? static_cast<double>(res.violations) / res.samples : 0.0;

  // 3. Face-connected components of the violating cells (breadth-first search).
  std::vector<long long> stride(static_cast<std::size_t>(n));
  long long s = 1;
  for (int d = 0; d < n; ++d) {
    stride[static_cast<std::size_t>(d)] = s;
    s *= grid.counts[static_cast<std::size_t>(d)];
  }
  // State and policy-table column of a cell.
  auto state_of = [&](long long cell, Eigen::VectorXd* x) {
    long long q = 0;
    for (int d = 0; d < n; ++d) {
      const int i = static_cast<int>(cell / stride[static_cast<std::size_t>(d)] %
                                     grid.counts[static_cast<std::size_t>(d)]);
      (*x)(d) = grid.Value(d, i);
      q += qstride[static_cast<std::size_t>(d)] * i;
    }
    return q;
  };
  Eigen::VectorXd x(n), uc(m);
  ProblemWorkspace ws;
  std::deque<long long> queue;
  for (long long c = 0; c < total; ++c) {
    if (viol[static_cast<std::size_t>(c)] != 1) continue;
    ViolationCluster cl;
    cl.bbox_lo = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
    cl.bbox_hi = -cl.bbox_lo;
    cl.centroid = Eigen::VectorXd::Zero(n);
    cl.max_D = -std::numeric_limits<double>::infinity();
    viol[static_cast<std::size_t>(c)] = 2;
    queue.push_back(c);
    while (!queue.empty()) {
      const long long cur = queue.front();
      queue.pop_front();
      ++cl.cells;
      uc = U.col(state_of(cur, &x));
      const double D = EvalD(p, x, uc, &ws);
      if (std::isfinite(D)) cl.max_D = std::max(cl.max_D, D);
      cl.bbox_lo = cl.bbox_lo.cwiseMin(x);
      cl.bbox_hi = cl.bbox_hi.cwiseMax(x);
      cl.centroid += x;
      for (int d = 0; d < n; ++d) {
        const long long st = stride[static_cast<std::size_t>(d)];
        const long long i = cur / st % grid.counts[static_cast<std::size_t>(d)];
        if (i > 0 && viol[static_cast<std::size_t>(cur - st)] == 1) {
          viol[static_cast<std::size_t>(cur - st)] = 2;
          queue.push_back(cur - st);
        }
        if (i + 1 < grid.counts[static_cast<std::size_t>(d)] && viol[static_cast<std::size_t>(cur + st)] == 1) {
          viol[static_cast<std::size_t>(cur + st)] = 2;
          queue.push_back(cur + st);
        }
      }
    }
    cl.centroid /= static_cast<double>(cl.cells);
    ++res.clusters;
    if (cl.cells > res.largest.cells) res.largest = cl;
    if (res.violation_bbox_lo.size() == 0) {
      res.violation_bbox_lo = cl.bbox_lo;
      res.violation_bbox_hi = cl.bbox_hi;
    } else {
      res.violation_bbox_lo = res.violation_bbox_lo.cwiseMin(cl.bbox_lo);
      res.violation_bbox_hi = res.violation_bbox_hi.cwiseMax(cl.bbox_hi);
    }
  }
  return res;
}

}  // namespace isim::policy::method
