// What a Problem supplies so that `certify` (certify.hpp) can prove the Lyapunov condition
// D(x, pi(x)) < 0 over boxes of states: sound bounds of D over a box from sound bounds of the
// input u there, and where the equilibrium is.
#pragma once

#include <functional>
#include <vector>

#include <Eigen/Core>

#include "isim/policy/method/affine.hpp"
#include "isim/policy/method/interval.hpp"

namespace isim::policy::method {

// A box of states, lo <= hi per state. Its normalised coordinates s_k = (x_k - mid_k) / rad_k
// span [-1, 1] (Affine forms over the box use them).
struct StateBox {
  Eigen::VectorXd lo, hi;

  // State k as an affine form over the box (exactly x_k = mid + rad s_k).
  Affine Variable(int k) const {
    return Affine::Variable(static_cast<int>(lo.size()), k, lo(k), hi(k));
  }
  Interval Range(int k) const { return {lo(k), hi(k)}; }
};

// One input of the problem over a box, as the policy's bounds give it: for every x of the box,
// u(x) lies in `range`, equals `form` (its error term included), and lower(x) <= u(x) <= upper(x)
// (linear bounds: forms whose error term is part of the allowance, lower - e <= u <= upper + e).
// A bounding that is monotone in u gets its tightest enclosure from lower and upper.
struct InputEnclosure {
  Interval range;
  Affine form, lower, upper;
};

struct DBounding {
  // Encloses D(x, u(x)) for every x of the box and any u(x) the enclosures allow (one per
  // input). May write split_score (one entry per state, >= 0): how much each state widens the
  // enclosure (certify splits the largest); left empty, certify splits the widest state
  // (relative to the RoI). Called from several threads at once.
  std::function<Interval(const StateBox& box, const std::vector<InputEnclosure>& u,
                         std::vector<double>* split_score)>
      bound;
  // The states that are 0 at the equilibrium (where W = 0 and D = 0, so nothing can be proven):
  // certify excludes the box |x_i| < epsilon for all of them at once.
  std::vector<int> equilibrium_states;
};

}  // namespace isim::policy::method
