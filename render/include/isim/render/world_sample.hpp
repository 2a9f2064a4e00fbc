// The world state the camera sees at one capture time, and its constant-velocity extrapolation
// over the short span of one exposure (motion blur, rolling shutter).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "isim/render/scene.hpp"

namespace isim::render {

// World state at one capture time. The rates are only used by the camera effects
// (camera_effects.hpp) to move the scene during the exposure; they default to zero (a still
// world), which is also what a clean, instantaneous capture assumes.
struct WorldSample {
  double t_s = 0.0;                                  // capture time, s
  Eigen::Vector3d p_WB_W = Eigen::Vector3d::Zero();  // vehicle position, NED, m
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();  // body → NED
  Eigen::Vector3d v_WB_W = Eigen::Vector3d::Zero();  // vehicle velocity, NED, m/s
  Eigen::Vector3d w_WB_B = Eigen::Vector3d::Zero();  // body angular velocity, body FRD, rad/s
  bool target_present = true;
  Eigen::Vector3d p_WT_W = Eigen::Vector3d::Zero();  // target centre, NED, m
  Eigen::Vector3d v_WT_W = Eigen::Vector3d::Zero();  // target velocity, NED, m/s
  double target_radius_m = 0.15;                     // m
};

// The sample moved by tau_s seconds at constant velocity: t + τ, p_WB + v_WB_W τ,
// q_WB ⊗ exp(w_WB_B τ) (a body-frame rate, so the increment multiplies on the right),
// p_WT + v_WT_W τ; rates unchanged. tau_s may be negative.
WorldSample ExtrapolateWorldSample(const WorldSample& sample, double tau_s);

// The moving part of the scene the renderer draws for `sample` (the balloon; no markers).
SceneState SceneStateOf(const WorldSample& sample);

}  // namespace isim::render
