// The result files of a certification (certify.hpp), for any problem: the per-axis JSON entry,
// the leaf boxes as CSV and 2-D sections of the leaves for maps.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "isim/policy/method/certify.hpp"

namespace isim::policy::method {

// safe_fraction, violating_fraction, undecided_fraction (of the certified volume: they add up to
// 1), epsilon, the excluded set, boxes (leaves outside it), boxes_evaluated, boxes_per_s,
// wall_time_s, depth_reached, time_limit_reached, the largest non-safe region and the non-safe
// and violating leaves' extent, each with its distance from the equilibrium.
nlohmann::json CertifyJson(const CertifyResult& r);

// One row per leaf outside the excluded set: axis, status, then <state>_lo, <state>_hi for the
// states of all results together in the order they first appear (a row leaves the states its
// problem does not have empty). `axes` pairs a label ("x") with its result.
std::string BoxesCsv(const std::vector<std::pair<std::string, const CertifyResult*>>& axes);

// A leaf (or the excluded box) cut by a plane of two states.
struct SectionRect {
  BoxStatus status;
  double x_lo, x_hi, y_lo, y_hi;
};

// The leaves and excluded boxes whose closed box holds the plane through `at` spanned by states
// dim_x and dim_y (the other states fixed at at's values), in node order.
std::vector<SectionRect> Section(const CertifyResult& r, int dim_x, int dim_y, const Eigen::VectorXd& at);

}  // namespace isim::policy::method
