// The policy trace of a run: one entry per policy tick after the policy starts, with the truth
// the per-run metrics and the reports need, and its CSV form (DIR/trace.csv of `fly`,
// DIR/traces/run_NNNNN.csv of `batch`).
//
// CSV columns (velocities in the paper's gimbal frame: x right, y down, z forward):
//   t_s, target_valid, p_bar_x, p_bar_y, p_x_px, p_y_px, box_w_px, box_h_px,
//   cmd_v_x_mps, cmd_v_y_mps, cmd_v_z_mps, cmd_yaw_rate_radps,
//   v_x_mps, v_y_mps, v_z_mps, yaw_rate_radps, p_n_m, p_e_m, p_d_m,
//   target_n_m, target_e_m, target_d_m, speed_mps, distance_m, c_z_true_m
// and, when the scenario's sensor.tracker is on, a last column target_coasted: 1 when the report
// the policy saw (target_valid = 1) was the tracker's prediction through a frame without an
// associated detection, else 0. Without the tracker the columns are the ones above, unchanged.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "isim/policy/policy.hpp"

namespace isim::flight {

struct PolicyTraceEntry {
  policy::Observation obs;       // what the policy saw (its estimate of the vehicle state)
  policy::Action act;            // what it commanded (after lost-target handling)
  double c_z_true_m = 0.0;       // target depth along the gimbal z axis
  Eigen::Vector3d p_W_m = Eigen::Vector3d::Zero();       // vehicle position, NED
  Eigen::Vector3d target_W_m = Eigen::Vector3d::Zero();  // target position, NED
  bool coasted = false;          // obs's report is the tracker's prediction (sensor.tracker)
};

using PolicyTrace = std::vector<PolicyTraceEntry>;

// coasted_column: write target_coasted (pass the scenario's sensor.tracker.enabled).
std::string PolicyTraceCsv(const PolicyTrace& trace, bool coasted_column = false);

}  // namespace isim::flight
