// A scenario's `rl:` section: what the reinforcement-learning environments (python/, the
// `interceptsim` package's InterceptEnv and VectorInterceptEnv) observe, how their action maps
// to the vehicle's command, and the reward. Only the environments read it; every other command
// validates it and flies the scenario's own policy.
//
//   rl:
//     observation: {box_size: false, detection_age: false, body_rates: false}
//     action: {mode: lateral, normalized: false, max_lateral_mps: 10, yaw_gain_radps_per_px: 0.002,
//              max_yaw_rate_degps: 60}
//     reward: {image_error_weight: 1, hit_bonus: 10, miss_penalty_per_m: 5,
//              lyapunov_penalty: 0, lyapunov_eta: 2, lyapunov_w_gain: 1}
//
// Observation (float64, in this order): the paper's network inputs p̄_x, p̄_y (normalised gimbal
// image coordinates of the detection), v_z (the commanded forward speed, m/s) and c_z (the
// distance estimate the scenario's policy.distance configures, m); then, when switched on, the
// bounding box width and height (px), the detection's age (s) and the body rates p, q, r
// (rad/s, FRD).
// The observation space's bounds (python/src/env_core.cpp), finite where the loop bounds the
// value, infinite where nothing does:
// - p̄_x, p̄_y: ±inf. A detection's strapdown point lies in the image (|p̄_s| up to the
//   half-diagonal / f: atan(734/640) = 48.9° off the optical axis for 1280×720, f = 640), but
//   its gimbal p̄ is the tangent of its ray's angle off the level gimbal axis, and that angle
//   reaches 90° when tilt + mount pitch + 48.9° does (the shipped vehicle: MPC_TILTMAX_AIR 45°,
//   mount 15°: 108.9°); the tilt limit bounds the attitude setpoint, not the attitude (overshoot,
//   gusts, a crash), and the paper conversion's p̄_y = tan(atan(y₁) − θ) has no bound either.
//   The oracle's pixel noise is Gaussian (no bound on p̄_s). Level flight keeps |p̄_x| <= 1,
//   |p̄_y| <= 0.56 (the image's half-width and half-height / f), a scale, not a bound.
// - v_z: [0, policy.forward_speed_mps] (the ramp, exactly).
// - c_z, policy.distance fixed: [fixed_m, fixed_m]. true: (-inf, inf): the target's depth along
//   the gimbal axis, negative once it is behind (a pass, a loss), and no world bound holds for a
//   trajectory. box_size: c_z = f·2r/max(w, h), 0 when there is no detection (an episode's last
//   observation after a loss: no estimate); with the oracle a target is reported only if its
//   image's minor diameter is >= oracle.min_diameter_px, and a box is at least that wide, so
//   [0, f·2r/min_diameter_px] (1e-9 relative for the rounding of the box's corners); a rendered
//   image's detector has no such minimum: [0, inf).
// - box width, height: [0, width_px], [0, height_px]: as much of the box as the image shows (the
//   oracle's projection of a close sphere can be larger; the observation is clipped there).
// - detection age: [0, duration_s] (now − capture, both within the run; 0 before the first
//   frame; not below 0 where the tick's and the camera's clocks differ by rounding).
// - body rates: ±inf. MC_ROLLRATE_MAX, MC_PITCHRATE_MAX, MC_YAWRATE_MAX bound the rate
//   setpoints, not the rates (tracking error, gusts, a collision), and the airframe's rotational
//   damping bounds nothing useful.
// The reset of an episode whose run could not start observes zeros moved into the bounds.
// Action: mode `lateral` is the paper's (v_x, v_y) in the gimbal frame (m/s) with the forward
// speed v_z = the commanded ramp and the paper's yaw law ω_y = k·p_x (p_x in pixels); mode
// `lateral_yaw` adds ω_y (rad/s) as a third component. Actions are clipped to the action space.
// normalized: false (the default) — the action space is the physical one: v_x, v_y in
// [-max_lateral_mps, max_lateral_mps] m/s, ω_y in [-max_yaw_rate_degps, max_yaw_rate_degps] as
// rad/s. normalized: true — every component is in [-1, 1], clipped there first and then mapped
// linearly to the physical command: v_x = a_0·max_lateral_mps, v_y = a_1·max_lateral_mps,
// ω_y = a_2·max_yaw_rate_degps·π/180 (the environments' action_scale is that half-range per
// component); the loop always gets the physical command (python/src/env_core.cpp, MapAction).
// Reward per agent tick: -image_error_weight·|p̄|² (after the action's tick), minus
// lyapunov_penalty when the case study's D + η W > 0 for the action taken (D of
// render/image_kinematics.hpp at the true depth, W = w_gain·|p̄|²); at the episode's end
// +hit_bonus for a hit and -miss_penalty_per_m·(closest approach, m).
#pragma once

#include <string>

#include "isim/base/serialize.hpp"

namespace isim::scenarios {

struct RlObservationConfig {
  bool box_size = false;       // + bounding box width, height (px)
  bool detection_age = false;  // + now - capture time of the detection (s)
  bool body_rates = false;     // + p, q, r (rad/s)

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("box_size", &box_size);
    a->Visit("detection_age", &detection_age);
    a->Visit("body_rates", &body_rates);
  }
  int size() const { return 4 + 2 * box_size + detection_age + 3 * body_rates; }
};

struct RlActionConfig {
  std::string mode = "lateral";          // lateral | lateral_yaw
  bool normalized = false;               // the action space: [-1, 1] per component (see above)
  double max_lateral_mps = 10.0;         // the action space: |v_x|, |v_y| <= this
  double yaw_gain_radps_per_px = 0.002;  // k of the paper's yaw law (mode lateral)
  double max_yaw_rate_degps = 60.0;      // |ω_y| <= this (mode lateral_yaw)

  template <class Archive>
  void Serialize(Archive* a) {
    a->VisitChoice("mode", &mode, {"lateral", "lateral_yaw"});
    a->Visit("normalized", &normalized);
    a->Visit("max_lateral_mps", &max_lateral_mps, Bounds::Closed(0.01, 30));
    a->Visit("yaw_gain_radps_per_px", &yaw_gain_radps_per_px, Bounds::Closed(-1, 1));
    a->Visit("max_yaw_rate_degps", &max_yaw_rate_degps, Bounds::Closed(0.01, 200));
  }
  int size() const { return mode == "lateral_yaw" ? 3 : 2; }
};

struct RlRewardConfig {
  double image_error_weight = 1.0;  // per tick: -w |p̄|²
  double hit_bonus = 10.0;          // at the end, for a hit
  double miss_penalty_per_m = 5.0;  // at the end: -k · closest approach (m)
  double lyapunov_penalty = 0.0;    // per tick where D + η W > 0
  double lyapunov_eta = 2.0;        // η (the paper's)
  double lyapunov_w_gain = 1.0;     // W = w_gain |p̄|² (the paper's)

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("image_error_weight", &image_error_weight, Bounds::Closed(0, 1e6));
    a->Visit("hit_bonus", &hit_bonus, Bounds::Closed(-1e6, 1e6));
    a->Visit("miss_penalty_per_m", &miss_penalty_per_m, Bounds::Closed(0, 1e6));
    a->Visit("lyapunov_penalty", &lyapunov_penalty, Bounds::Closed(0, 1e6));
    a->Visit("lyapunov_eta", &lyapunov_eta, Bounds::Positive());
    a->Visit("lyapunov_w_gain", &lyapunov_w_gain, Bounds::Positive());
  }
};

struct RlConfig {
  RlObservationConfig observation;
  RlActionConfig action;
  RlRewardConfig reward;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("observation", &observation);
    a->Visit("action", &action);
    a->Visit("reward", &reward);
  }
};

}  // namespace isim::scenarios
