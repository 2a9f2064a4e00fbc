// Certification of the Lyapunov condition over a problem's whole RoI: a sound branch and bound.
//
// The RoI is first cut at +-epsilon along the problem's equilibrium states (DBounding): the box
// |x_i| < epsilon (all of them) is excluded, the rest are roots. Each box gets sound bounds of
// the policy's output (a PolicyBound: for a network, IBP and CROWN, mlp_bounds.hpp) and, from
// them, of D over the box (Problem::certify.bound). It is then
//   safe       if D < 0 is proven at every point of the box,
//   violating  if D >= 0 is proven at every point,
//   else split in two along one state (the largest split score, or the widest state relative to
//   the RoI), down to max_depth bisections; what is left at the depth or time limit is
//   undecided.
// The boxes are processed breadth first, one depth at a time, each depth's boxes in parallel:
// which boxes exist and what they are does not depend on the number of jobs (only a time limit
// that is reached makes the result depend on the machine; the result says so).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "isim/policy/method/mlp_bounds.hpp"
#include "isim/policy/method/problem.hpp"

namespace isim::policy::method {

// Sound bounds of the policy's output over a box of states: one InputEnclosure per problem input.
using PolicyBound = std::function<void(const StateBox& box, std::vector<InputEnclosure>* u)>;
// Makes one PolicyBound per worker thread (they may hold scratch space).
using PolicyBoundFactory = std::function<PolicyBound()>;

// A network as the problem's policy: its inputs are the states Problem::PolicyInputs() selects,
// clamped to [clamp_lo, clamp_hi] (per network input; -inf / inf: none) before it.
PolicyBoundFactory MlpPolicyBound(const Problem& p, const MlpSpec& net, const Eigen::VectorXd& clamp_lo,
                                  const Eigen::VectorXd& clamp_hi, MlpBoundMethod method = MlpBoundMethod::kBoth);

enum class BoxStatus : std::uint8_t { kSafe, kViolating, kUndecided, kExcluded };
const char* BoxStatusName(BoxStatus s);  // "safe", "violating", "undecided", "excluded"

enum class SplitRule { kScore, kWidest };

// Defaults: the shipped network's certificate of both axes in about 30 s on two cores, limited by
// the depth (so the same on every machine); the time limit is a stop for slow machines
// (docs/method.md#certify, docs/performance.md).
struct CertifyOptions {
  // The equilibrium's neighbourhood |x_i| < epsilon is excluded (> 0; must leave part of the
  // RoI). 1/640: one pixel of the paper's camera (f_oc = 640 px) in normalised image units.
  double epsilon = 1.0 / 640;
  int max_depth = 23;         // bisections from a root box
  double time_limit_s = 120;  // per certification; then the remaining boxes are undecided
  int jobs = 2;               // worker threads; the result does not depend on it
  SplitRule split = SplitRule::kScore;
};

// One box of the search tree. Its children (if any) are nodes child and child + 1, the halves
// [lo, mid] and [mid, hi] along split_dim.
struct CertifyNode {
  int child = -1;  // -1: a leaf
  int split_dim = -1;
  int depth = 0;
  BoxStatus status = BoxStatus::kUndecided;  // of a leaf
};

// A set of face-connected leaves that are not safe (violating or undecided).
struct CertifyRegion {
  long long boxes = 0;
  double fraction = 0;            // of the certified (not excluded) volume
  double violating_fraction = 0;  // the violating part of it, same unit
  Eigen::VectorXd bbox_lo, bbox_hi;
  // Distance from the equilibrium: max over the equilibrium states of |x_i|, its smallest and
  // largest value over the region.
  double min_distance = 0, max_distance = 0;
};

struct CertifyResult {
  std::string problem;
  std::vector<std::string> state_names;
  Eigen::VectorXd roi_lo, roi_hi;
  std::vector<int> equilibrium_states;
  double epsilon = 0;
  std::vector<CertifyNode> nodes;
  std::vector<double> boxes;  // 2 n per node: lo[0..n), hi[0..n)
  std::vector<int> roots;     // the RoI's pieces, the excluded one(s) included
  // Volumes as fractions of the RoI's; the certified ones add up to 1 - excluded.
  double safe_volume = 0, violating_volume = 0, undecided_volume = 0, excluded_volume = 0;
  long long leaves = 0;           // leaves outside the excluded set
  long long boxes_evaluated = 0;  // bounds computed
  int depth_reached = 0;
  double wall_time_s = 0;
  bool time_limit_reached = false;
  int regions = 0;          // connected non-safe regions
  CertifyRegion largest;    // the largest of them (by volume)
  CertifyRegion nonsafe;    // all non-safe leaves together (boxes == 0: none)
  CertifyRegion violating;  // all violating leaves together

  int dim() const { return static_cast<int>(state_names.size()); }
  const double* lo(int node) const { return &boxes[static_cast<std::size_t>(2 * dim() * node)]; }
  const double* hi(int node) const { return lo(node) + dim(); }
  // A node's volume as a fraction of the RoI's.
  double Volume(int node) const;
  // The fractions of the certified volume (they add up to 1).
  double SafeFraction() const;
  double ViolatingFraction() const;
  double UndecidedFraction() const;
};

// Certifies the policy over p's RoI. Throws isim::InputError when p has no certify.bound or
// more than kMaxAffineDims states, or when epsilon is not > 0 or its excluded box covers the RoI
// ("epsilon ..." in the message).
CertifyResult Certify(const Problem& p, const PolicyBoundFactory& policy, const CertifyOptions& opt);

// The leaves (node indices) whose closed box holds x: one, or several on shared faces; none
// outside the RoI.
std::vector<int> LeavesContaining(const CertifyResult& r, const Eigen::VectorXd& x);

// Fills regions, largest, nonsafe and violating from the leaves (certify_regions.cpp).
void FindNonsafeRegions(CertifyResult* r);

}  // namespace isim::policy::method
