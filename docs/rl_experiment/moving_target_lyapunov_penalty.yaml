# A balloon drifting east at 1 m/s and weaving +-2 m north-south at 0.3 Hz.
name: moving_target
description: weaving, drifting balloon; paper NN policy; oracle sensor
vehicle: vehicles/paper_quad.yaml
duration_s: 14
initial: {position_ned_m: [0, 0, -10]}
target:
  present: true
  position_ned_m: [40, -4, -12]
  radius_m: 0.15
  motion: {type: weave, velocity_ned_mps: [0, 1, 0], weave_axis_ned: [0, 0, 1], weave_amplitude_m: 1.0, weave_frequency_hz: 0.3}
camera: {rate_hz: 10}
sensor: {source: oracle, conversion: exact, oracle: {pixel_noise_px: 1.0, dropout_probability: 0.02}}
policy:
  type: paper_nn
  start_s: 1.0
  forward_speed_mps: 15
  ramp_s: 3.0
  distance: {source: fixed, fixed_m: 10}
campaign:
  runs: 50
  seed: 3
  vary:
    target.position_ned_m[1]: {uniform: [-6, 2]}
    target.motion.velocity_ned_mps[1]: {uniform: [0, 2]}

rl:
  reward: {lyapunov_penalty: 0.05}
