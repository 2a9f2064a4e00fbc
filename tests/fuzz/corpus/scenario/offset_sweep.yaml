# A grid sweep over the target's bearing (initial heading offset), elevation and distance,
# with the paper's NN policy and the oracle sensor; 4 noisy runs per cell.
name: offset_sweep
description: grid over initial bearing, elevation and distance of a static balloon
vehicle: vehicles/paper_quad.yaml
duration_s: 14
initial: {position_ned_m: [0, 0, -10]}
target: {present: true, position_ned_m: [40, 0, -13], radius_m: 0.15}
camera: {rate_hz: 10}
sensor: {source: oracle, conversion: exact, oracle: {pixel_noise_px: 1.0, dropout_probability: 0.02}}
policy:
  type: paper_nn
  start_s: 1.0
  forward_speed_mps: 15
  ramp_s: 3.0
  distance: {source: fixed, fixed_m: 10}
campaign:
  runs: 4
  seed: 7
  vary:
    initial.attitude_rpy_deg[2]: {grid: [-30, 0, 30]}     # bearing of the balloon off the nose
    target.position_ned_m[2]: {grid: [-16, -13, -10]}     # elevation: 6, 3, 0 m above the start
    target.position_ned_m[0]: {grid: [25, 40, 55]}        # distance north
