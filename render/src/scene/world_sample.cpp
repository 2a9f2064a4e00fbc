#include "isim/render/world_sample.hpp"

namespace isim::render {

WorldSample ExtrapolateWorldSample(const WorldSample& sample, double tau_s) {
  WorldSample w = sample;
  if (tau_s == 0.0) return w;
  w.t_s = sample.t_s + tau_s;
  w.p_WB_W = sample.p_WB_W + sample.v_WB_W * tau_s;
  w.p_WT_W = sample.p_WT_W + sample.v_WT_W * tau_s;
  // exp of the body-frame rotation vector w τ, applied on the right (body-frame rate).
  const Eigen::Vector3d phi = sample.w_WB_B * tau_s;
  const double angle = phi.norm();
  if (angle > 0.0) {
    w.q_WB = (sample.q_WB * Eigen::Quaterniond(Eigen::AngleAxisd(angle, phi / angle))).normalized();
  }
  return w;
}

SceneState SceneStateOf(const WorldSample& sample) {
  SceneState state;
  state.target_present = sample.target_present;
  state.p_WT_W = sample.p_WT_W;
  state.target_radius_m = sample.target_radius_m;
  state.t_s = sample.t_s;
  return state;
}

}  // namespace isim::render
