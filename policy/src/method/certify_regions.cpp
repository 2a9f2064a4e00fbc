// Connected regions of the leaves certify could not prove safe (certify.hpp): union-find over
// face-adjacent leaves, the adjacent pairs found by walking the search tree (two halves of a
// box touch on their split plane; only their sub-boxes on that plane can touch each other).
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>

#include "isim/policy/method/certify.hpp"

namespace isim::policy::method {

namespace {

class Regions {
 public:
  explicit Regions(CertifyResult* r) : r_(*r), n_(r->dim()), parent_(r->nodes.size()), has_(r->nodes.size(), 0) {
    std::iota(parent_.begin(), parent_.end(), 0);
    // Children come after their parent in the node list: one pass from the end.
    for (std::size_t i = r_.nodes.size(); i-- > 0;) {
      const CertifyNode& nd = r_.nodes[i];
      has_[i] = nd.child < 0 ? Nonsafe(static_cast<int>(i))
                             : (has_[static_cast<std::size_t>(nd.child)] || has_[static_cast<std::size_t>(nd.child + 1)]);
    }
  }

  void Connect() {
    for (int root : r_.roots) Within(root);
    for (std::size_t i = 0; i < r_.roots.size(); ++i)
      for (std::size_t j = 0; j < r_.roots.size(); ++j) {
        const int a = r_.roots[i], b = r_.roots[j];
        for (int d = 0; d < n_; ++d)
          if (i != j && r_.hi(a)[d] == r_.lo(b)[d]) Across(a, b, d);
      }
  }

  void Summarise() {
    const double total = r_.safe_volume + r_.violating_volume + r_.undecided_volume;
    std::map<int, CertifyRegion> comps;  // by union-find root; leaves visited in node order
    std::vector<int> order;
    r_.nonsafe = CertifyRegion{};
    r_.violating = CertifyRegion{};
    for (std::size_t i = 0; i < r_.nodes.size(); ++i) {
      const int node = static_cast<int>(i);
      if (r_.nodes[i].child >= 0 || !Nonsafe(node)) continue;
      const int c = Find(node);
      if (!comps.count(c)) order.push_back(c);
      const bool viol = r_.nodes[i].status == BoxStatus::kViolating;
      Add(node, viol, total, &comps[c]);
      Add(node, viol, total, &r_.nonsafe);
      if (viol) Add(node, viol, total, &r_.violating);
    }
    r_.regions = static_cast<int>(comps.size());
    r_.largest = CertifyRegion{};
    for (int c : order) {
      const CertifyRegion& g = comps[c];
      if (g.fraction > r_.largest.fraction || (g.fraction == r_.largest.fraction && g.boxes > r_.largest.boxes)) r_.largest = g;
    }
  }

 private:
  bool Nonsafe(int node) const {
    const BoxStatus s = r_.nodes[static_cast<std::size_t>(node)].status;
    return s == BoxStatus::kViolating || s == BoxStatus::kUndecided;
  }
  bool Leaf(int node) const { return r_.nodes[static_cast<std::size_t>(node)].child < 0; }

  int Find(int x) {
    while (parent_[static_cast<std::size_t>(x)] != x) {
      parent_[static_cast<std::size_t>(x)] = parent_[static_cast<std::size_t>(parent_[static_cast<std::size_t>(x)])];
      x = parent_[static_cast<std::size_t>(x)];
    }
    return x;
  }
  void Union(int a, int b) {
    a = Find(a);
    b = Find(b);
    if (a != b) parent_[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
  }

  void Within(int node) {
    const CertifyNode& nd = r_.nodes[static_cast<std::size_t>(node)];
    if (nd.child < 0 || !has_[static_cast<std::size_t>(node)]) return;
    Within(nd.child);
    Within(nd.child + 1);
    Across(nd.child, nd.child + 1, nd.split_dim);
  }

  // a's upper face on state d lies on b's lower face; unites the non-safe leaves that share a
  // piece of it (overlap of positive length in every other state).
  void Across(int a, int b, int d) {
    if (!has_[static_cast<std::size_t>(a)] || !has_[static_cast<std::size_t>(b)]) return;
    for (int k = 0; k < n_; ++k)
      if (k != d && !(std::min(r_.hi(a)[k], r_.hi(b)[k]) > std::max(r_.lo(a)[k], r_.lo(b)[k]))) return;
    if (Leaf(a) && Leaf(b)) {
      Union(a, b);
      return;
    }
    if (!Leaf(a)) {
      const CertifyNode& na = r_.nodes[static_cast<std::size_t>(a)];
      if (na.split_dim != d) Across(na.child, b, d);
      Across(na.child + 1, b, d);
    } else {
      const CertifyNode& nb = r_.nodes[static_cast<std::size_t>(b)];
      Across(a, nb.child, d);
      if (nb.split_dim != d) Across(a, nb.child + 1, d);
    }
  }

  void Add(int node, bool viol, double total, CertifyRegion* g) const {
    const double v = r_.Volume(node);
    double near = 0, far = 0;
    for (int i : r_.equilibrium_states) {
      const double lo = r_.lo(node)[i], hi = r_.hi(node)[i];
      near = std::max(near, lo > 0 ? lo : hi < 0 ? -hi : 0.0);
      far = std::max(far, std::max(std::abs(lo), std::abs(hi)));
    }
    if (g->boxes == 0) {
      g->bbox_lo = Eigen::Map<const Eigen::VectorXd>(r_.lo(node), n_);
      g->bbox_hi = Eigen::Map<const Eigen::VectorXd>(r_.hi(node), n_);
      g->min_distance = near;
      g->max_distance = far;
    } else {
      g->bbox_lo = g->bbox_lo.cwiseMin(Eigen::Map<const Eigen::VectorXd>(r_.lo(node), n_));
      g->bbox_hi = g->bbox_hi.cwiseMax(Eigen::Map<const Eigen::VectorXd>(r_.hi(node), n_));
      g->min_distance = std::min(g->min_distance, near);
      g->max_distance = std::max(g->max_distance, far);
    }
    ++g->boxes;
    g->fraction += total > 0 ? v / total : 0.0;
    if (viol) g->violating_fraction += total > 0 ? v / total : 0.0;
  }

  CertifyResult& r_;
  const int n_;
  std::vector<int> parent_;
  std::vector<char> has_;
};

}  // namespace

void FindNonsafeRegions(CertifyResult* r) {
  Regions g(r);
  g.Connect();
  g.Summarise();
}

}  // namespace isim::policy::method
