# Camera latency and rate sweep (the paper's case: 10 Hz camera, 30 Hz policy), with the
# attitude used for the gimbal conversion taken at capture time.
name: latency_sweep
description: grid over camera latency and frame rate; paper NN policy; oracle sensor
vehicle: vehicles/paper_quad.yaml
duration_s: 14
initial: {position_ned_m: [0, 0, -10]}
target: {present: true, position_ned_m: [40, 5, -13], radius_m: 0.15}
rates: {command_hz: 30}
camera: {rate_hz: 10, latency_s: 0.0}
sensor: {source: oracle, conversion: paper, oracle: {pixel_noise_px: 1.0, dropout_probability: 0.02}}
policy:
  type: paper_nn
  start_s: 1.0
  forward_speed_mps: 15
  ramp_s: 3.0
  distance: {source: fixed, fixed_m: 10}
campaign:
  runs: 10
  seed: 11
  vary:
    camera.latency_s: {grid: [0.0, 0.05, 0.1, 0.2]}
    camera.rate_hz: {grid: [10, 15, 30]}
    target.position_ned_m[1]: {uniform: [-6, 6]}
