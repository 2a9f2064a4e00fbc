// Test helper: an observation whose fields hold 1, 2, ..., 23 in the order of the observation
// vector (torchscript_policy.hpp kObs*), for the tests of the layouts the policy plug-ins see
// (the C mirror, the TorchScript vector): a field copied to the wrong place, or not at all, shows.
#pragma once

#include <Eigen/Geometry>

#include "isim/policy/policy.hpp"

namespace isim::policy::testing {

// t 1, p̄ (2, 3), p_px (4, 5), box (6, 7), focal 8, q_WB (w, x, y, z) = (9, 10, 11, 12) (not
// normalised: only the layout is checked), yaw 13, v_W 14-16, v_G 17-19, w_B 20-22, forward
// speed 23; the target valid, its age and c_z left at their defaults (+inf, NaN).
inline Observation NumberedObservation(DistanceSource c_z_source) {
  Observation o;
  o.t_s = 1;
  o.target_valid = true;
  o.p_bar = {2, 3};
  o.p_px = {4, 5};
  o.box_size_px = {6, 7};
  o.focal_px = 8;
  o.q_WB = Eigen::Quaterniond(9, 10, 11, 12);
  o.yaw_rad = 13;
  o.v_W_mps = {14, 15, 16};
  o.v_G_mps = {17, 18, 19};
  o.w_B_radps = {20, 21, 22};
  o.forward_speed_cmd_mps = 23;
  o.c_z_source = c_z_source;
  return o;
}

}  // namespace isim::policy::testing
