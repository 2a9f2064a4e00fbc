// The branch and bound of certify.hpp.
#include "isim/policy/method/certify.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <thread>

#include "isim/base/errors.hpp"
#include "isim/base/format.hpp"

namespace isim::policy::method {

const char* BoxStatusName(BoxStatus s) {
  switch (s) {
    case BoxStatus::kSafe: return "safe";
    case BoxStatus::kViolating: return "violating";
    case BoxStatus::kUndecided: return "undecided";
    case BoxStatus::kExcluded: return "excluded";
  }
  return "?";
}

double CertifyResult::Volume(int node) const {
  double v = 1;
  for (int d = 0; d < dim(); ++d) v *= (hi(node)[d] - lo(node)[d]) / (roi_hi(d) - roi_lo(d));
  return v;
}

double CertifyResult::SafeFraction() const {
  const double t = safe_volume + violating_volume + undecided_volume;
  return t > 0 ? safe_volume / t : 0.0;
}
double CertifyResult::ViolatingFraction() const {
  const double t = safe_volume + violating_volume + undecided_volume;
  return t > 0 ? violating_volume / t : 0.0;
}
double CertifyResult::UndecidedFraction() const {
  const double t = safe_volume + violating_volume + undecided_volume;
  return t > 0 ? undecided_volume / t : 0.0;
}

PolicyBoundFactory MlpPolicyBound(const Problem& p, const MlpSpec& net, const Eigen::VectorXd& clamp_lo,
                                  const Eigen::VectorXd& clamp_hi, MlpBoundMethod method) {
  const std::vector<int> pin = p.PolicyInputs();
  ISIM_CHECK(static_cast<int>(pin.size()) == net.input_dim() && net.output_dim() == p.input_dim(),
             "MlpPolicyBound: network '" + net.name + "' does not fit problem " + p.name);
  auto spec = std::make_shared<const MlpSpec>(net);
  const int n = p.state_dim();
  return [spec, clamp_lo, clamp_hi, method, pin, n]() -> PolicyBound {
    auto bounder = std::make_shared<MlpBounder>(*spec, clamp_lo, clamp_hi);
    auto in_lo = std::make_shared<Eigen::VectorXd>(pin.size());
    auto in_hi = std::make_shared<Eigen::VectorXd>(pin.size());
    return [bounder, in_lo, in_hi, method, pin, n](const StateBox& box, std::vector<InputEnclosure>* u) {
      for (std::size_t j = 0; j < pin.size(); ++j) {
        (*in_lo)(static_cast<Eigen::Index>(j)) = box.lo(pin[j]);
        (*in_hi)(static_cast<Eigen::Index>(j)) = box.hi(pin[j]);
      }
      const std::vector<OutputBound>& ob = bounder->Bound(*in_lo, *in_hi, method);
      u->resize(ob.size());
      for (std::size_t o = 0; o < ob.size(); ++o) {
        InputEnclosure& e = (*u)[o];
        e.range = ob[o].best;
        // The linear bounds in the states' coordinates, and u = (lower + upper) / 2 +-
        // (upper - lower) / 2 over the box.
        const LinearBound &L = ob[o].lower, &U = ob[o].upper;
        Affine f, lo, hi;
        f.n = lo.n = hi.n = n;
        lo.c = L.b;
        hi.c = U.b;
        f.c = (L.b + U.b) * Interval(0.5);
        double gap = (U.b - L.b).hi;
        for (std::size_t j = 0; j < pin.size(); ++j) {
          const auto k = static_cast<std::size_t>(pin[j]);
          lo.a[k] = L.a[j];
          hi.a[k] = U.a[j];
          f.a[k] = (L.a[j] + U.a[j]) * Interval(0.5);
          gap = Up(gap + (U.a[j] - L.a[j]).Mag());
        }
        f.e = Up(gap * 0.5);
        if (!(f.Radius() < kInf) || !(f.c.lo > -kInf) || !(f.c.hi < kInf)) {
          // No finite linear bound (IBP only, or overflow): constants from the interval.
          f = Affine(e.range);
          lo = Affine(e.range.lo);
          hi = Affine(e.range.hi);
          f.n = lo.n = hi.n = n;
        }
        e.form = f;
        e.lower = lo;
        e.upper = hi;
      }
    };
  };
}

namespace {

using Clock = std::chrono::steady_clock;

// One state's cuts at -epsilon and epsilon: the pieces [lo, -eps], [-eps, eps], [eps, hi] that
// are not empty, and whether each is the middle one.
std::vector<std::pair<std::pair<double, double>, bool>> Pieces(double lo, double hi, double eps) {
  const double a = std::min(std::max(-eps, lo), hi), b = std::min(std::max(eps, lo), hi);
  std::vector<std::pair<std::pair<double, double>, bool>> out;
  if (a > lo) out.push_back({{lo, a}, false});
  if (b > a) out.push_back({{a, b}, true});
  if (hi > b) out.push_back({{b, hi}, false});
  return out;
}

void Check(const Problem& p, const CertifyOptions& opt) {
  if (!p.certify.bound)
    throw InputError("problem '" + p.name + "' supplies no bounding of D from bounds on its inputs "
                     "(Problem::certify.bound), so nothing about it can be proven: certify refuses it");
  if (p.state_dim() > kMaxAffineDims)
    throw InputError("problem '" + p.name + "' has " + std::to_string(p.state_dim()) + " states; certify handles at most " +
                     std::to_string(kMaxAffineDims));
  if (!(opt.epsilon > 0) || !std::isfinite(opt.epsilon))
    throw InputError("epsilon must be a finite number > 0 (the equilibrium's neighbourhood |x| < epsilon is "
                     "excluded), got " + FormatDouble(opt.epsilon));
  bool leaves_some = p.certify.equilibrium_states.empty();
  std::string set, ranges;
  for (int i : p.certify.equilibrium_states) {
    const std::string& s = p.state_names[static_cast<std::size_t>(i)];
    leaves_some = leaves_some || p.roi_lo(i) < -opt.epsilon || p.roi_hi(i) > opt.epsilon;
    set += (set.empty() ? "|" : ", |") + s + "|";
    ranges += (ranges.empty() ? "" : ", ") + s + " in [" + FormatDouble(p.roi_lo(i)) + ", " + FormatDouble(p.roi_hi(i)) + "]";
  }
  if (!leaves_some)
    throw InputError("epsilon " + FormatDouble(opt.epsilon) + " is outside the RoI: the excluded set " + set + " < " +
                     FormatDouble(opt.epsilon) + " covers the whole RoI (" + ranges + ")");
  if (opt.max_depth < 0 || opt.max_depth > 200)
    throw InputError("max_depth must be in [0, 200], got " + std::to_string(opt.max_depth));
  if (!(opt.time_limit_s > 0)) throw InputError("time_limit must be > 0 s, got " + FormatDouble(opt.time_limit_s));
  if (opt.jobs < 1 || opt.jobs > 256) throw InputError("jobs must be in [1, 256], got " + std::to_string(opt.jobs));
}

class Search {
 public:
  Search(const Problem& p, const PolicyBoundFactory& policy, const CertifyOptions& opt, CertifyResult* r)
      : p_(p), policy_(policy), opt_(opt), r_(*r), n_(p.state_dim()) {}

  void Run(Clock::time_point t0) {
    deadline_ = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(opt_.time_limit_s));
    std::vector<int> wave = MakeRoots();
    while (!wave.empty()) {
      r_.depth_reached = std::max(r_.depth_reached, r_.nodes[static_cast<std::size_t>(wave[0])].depth);
      wave = Step(wave);
    }
  }

 private:
  enum Decision : std::uint8_t { kSafe, kViolating, kUndecided, kSplit };

  int AddNode(int depth, const double* lo, const double* hi) {
    CertifyNode node;
    node.depth = depth;
    r_.nodes.push_back(node);
    r_.boxes.insert(r_.boxes.end(), lo, lo + n_);
    r_.boxes.insert(r_.boxes.end(), hi, hi + n_);
    return static_cast<int>(r_.nodes.size()) - 1;
  }

  // The RoI cut at +-epsilon along the equilibrium states; returns the roots to search.
  std::vector<int> MakeRoots() {
    std::vector<std::vector<std::pair<std::pair<double, double>, bool>>> cuts;
    for (int i : p_.certify.equilibrium_states) cuts.push_back(Pieces(p_.roi_lo(i), p_.roi_hi(i), opt_.epsilon));
    std::vector<int> todo;
    std::vector<std::size_t> idx(cuts.size(), 0);
    std::vector<double> lo(static_cast<std::size_t>(n_)), hi(static_cast<std::size_t>(n_));
    for (;;) {
      for (int d = 0; d < n_; ++d) {
        lo[static_cast<std::size_t>(d)] = p_.roi_lo(d);
        hi[static_cast<std::size_t>(d)] = p_.roi_hi(d);
      }
      bool middle = !cuts.empty();
      for (std::size_t k = 0; k < cuts.size(); ++k) {
        const auto& piece = cuts[k][idx[k]];
        const auto d = static_cast<std::size_t>(p_.certify.equilibrium_states[k]);
        lo[d] = piece.first.first;
        hi[d] = piece.first.second;
        middle = middle && piece.second;
      }
      const int node = AddNode(0, lo.data(), hi.data());
      r_.roots.push_back(node);
      if (middle) {
        r_.nodes[static_cast<std::size_t>(node)].status = BoxStatus::kExcluded;
        r_.excluded_volume += r_.Volume(node);
      } else {
        todo.push_back(node);
      }
      std::size_t k = 0;  // next combination of pieces
      while (k < cuts.size() && ++idx[k] == cuts[k].size()) idx[k++] = 0;
      if (k == cuts.size()) break;
    }
    return todo;
  }

  // Bounds one box and decides it; *dim is the state to split.
  Decision Decide(int node, PolicyBound& bound, StateBox* box, std::vector<InputEnclosure>* u,
                  std::vector<double>* score, int* dim) const {
    box->lo = Eigen::Map<const Eigen::VectorXd>(r_.lo(node), n_);
    box->hi = Eigen::Map<const Eigen::VectorXd>(r_.hi(node), n_);
    bound(*box, u);
    score->clear();
    const Interval D = p_.certify.bound(*box, *u, score);
    if (D.hi < 0) return kSafe;
    if (D.lo >= 0) return kViolating;
    if (r_.nodes[static_cast<std::size_t>(node)].depth >= opt_.max_depth) return kUndecided;
    const bool use_score = opt_.split == SplitRule::kScore && static_cast<int>(score->size()) == n_ &&
                           *std::max_element(score->begin(), score->end()) > 0;
    double best = -1, best_width = -1;
    *dim = -1;
    for (int d = 0; d < n_; ++d) {
      const double lo = box->lo(d), hi = box->hi(d), mid = lo + 0.5 * (hi - lo);
      if (!(mid > lo && mid < hi)) continue;  // no double strictly inside: cannot split
      const double width = (hi - lo) / (p_.roi_hi(d) - p_.roi_lo(d));
      const double s = use_score ? (*score)[static_cast<std::size_t>(d)] : width;
      if (s > best || (s == best && width > best_width)) {
        best = s;
        best_width = width;
        *dim = d;
      }
    }
    return *dim < 0 ? kUndecided : kSplit;
  }

  // Decides one depth's boxes in parallel; returns the next depth's.
  std::vector<int> Step(const std::vector<int>& wave) {
    const std::size_t N = wave.size();
    std::vector<Decision> decision(N, kUndecided);
    std::vector<int> dims(N, -1);
    std::atomic<std::size_t> next{0};
    std::atomic<bool> late{r_.time_limit_reached};
    std::atomic<long long> evaluated{0};
    auto work = [&]() {
      PolicyBound bound = policy_();
      StateBox box;
      std::vector<InputEnclosure> u;
      std::vector<double> score;
      long long count = 0;
      for (;;) {
        const std::size_t begin = next.fetch_add(kChunk);
        if (begin >= N) break;
        for (std::size_t i = begin; i < std::min(N, begin + kChunk); ++i) {
          if (late.load(std::memory_order_relaxed) || Clock::now() > deadline_) {
            late = true;
            continue;  // left undecided
          }
          decision[i] = Decide(wave[i], bound, &box, &u, &score, &dims[i]);
          ++count;
        }
      }
      evaluated += count;
    };
    const int T = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(opt_.jobs), (N + kChunk - 1) / kChunk));
    if (T <= 1) {
      work();
    } else {
      std::vector<std::thread> pool;
      for (int t = 0; t < T; ++t) pool.emplace_back(work);
      for (auto& th : pool) th.join();
    }
    r_.boxes_evaluated += evaluated;
    r_.time_limit_reached = late;
    // In wave order: leaves get their status, split boxes their two children.
    std::vector<int> out;
    std::vector<double> lo(static_cast<std::size_t>(n_)), hi(static_cast<std::size_t>(n_));
    for (std::size_t i = 0; i < N; ++i) {
      const int node = wave[i];
      if (decision[i] != kSplit || late) {
        CertifyNode& nd = r_.nodes[static_cast<std::size_t>(node)];
        nd.status = decision[i] == kSafe ? BoxStatus::kSafe
                    : decision[i] == kViolating ? BoxStatus::kViolating : BoxStatus::kUndecided;
        ++r_.leaves;
        const double v = r_.Volume(node);
        (nd.status == BoxStatus::kSafe ? r_.safe_volume
         : nd.status == BoxStatus::kViolating ? r_.violating_volume : r_.undecided_volume) += v;
        continue;
      }
      const int d = dims[i];
      std::copy(r_.lo(node), r_.lo(node) + n_, lo.begin());
      std::copy(r_.hi(node), r_.hi(node) + n_, hi.begin());
      const double mid = lo[static_cast<std::size_t>(d)] + 0.5 * (hi[static_cast<std::size_t>(d)] - lo[static_cast<std::size_t>(d)]);
      const int depth = r_.nodes[static_cast<std::size_t>(node)].depth + 1;
      const double keep_hi = hi[static_cast<std::size_t>(d)];
      hi[static_cast<std::size_t>(d)] = mid;
      const int a = AddNode(depth, lo.data(), hi.data());
      hi[static_cast<std::size_t>(d)] = keep_hi;
      lo[static_cast<std::size_t>(d)] = mid;
      AddNode(depth, lo.data(), hi.data());
      CertifyNode& nd = r_.nodes[static_cast<std::size_t>(node)];  // after AddNode: may have moved
      nd.child = a;
      nd.split_dim = d;
      out.push_back(a);
      out.push_back(a + 1);
    }
    return out;
  }

  static constexpr std::size_t kChunk = 64;
  const Problem& p_;
  const PolicyBoundFactory& policy_;
  const CertifyOptions& opt_;
  CertifyResult& r_;
  const int n_;
  Clock::time_point deadline_;
};

}  // namespace

CertifyResult Certify(const Problem& p, const PolicyBoundFactory& policy, const CertifyOptions& opt) {
  Check(p, opt);
  CertifyResult r;
  r.problem = p.name;
  r.state_names = p.state_names;
  r.roi_lo = p.roi_lo;
  r.roi_hi = p.roi_hi;
  r.equilibrium_states = p.certify.equilibrium_states;
  r.epsilon = opt.epsilon;
  const auto t0 = Clock::now();
  Search(p, policy, opt, &r).Run(t0);
  FindNonsafeRegions(&r);
  r.wall_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return r;
}

std::vector<int> LeavesContaining(const CertifyResult& r, const Eigen::VectorXd& x) {
  const int n = r.dim();
  std::vector<int> out, stack(r.roots.rbegin(), r.roots.rend());
  while (!stack.empty()) {
    const int node = stack.back();
    stack.pop_back();
    bool inside = true;
    for (int d = 0; d < n && inside; ++d) inside = r.lo(node)[d] <= x(d) && x(d) <= r.hi(node)[d];
    if (!inside) continue;
    const CertifyNode& nd = r.nodes[static_cast<std::size_t>(node)];
    if (nd.child < 0) {
      out.push_back(node);
    } else {
      stack.push_back(nd.child + 1);
      stack.push_back(nd.child);
    }
  }
  return out;
}

}  // namespace isim::policy::method
