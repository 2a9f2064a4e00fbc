# The paper's flight in a 4 m/s crosswind from the west with gusts (sigma 1.5 m/s horizontal).
name: wind_gusts
description: crosswind with sinusoidal gusts; paper NN policy; oracle sensor
vehicle: vehicles/paper_quad.yaml
duration_s: 14
initial: {position_ned_m: [0, 0, -10]}
target: {present: true, position_ned_m: [40, 5, -13], radius_m: 0.15}
wind:
  velocity_ned_mps: [0, 4, 0]
  gust: {type: sinusoids, sigma_mps: [1.5, 1.5, 0.5], min_frequency_hz: 0.05, max_frequency_hz: 1.0}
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
  seed: 5
  vary:
    target.position_ned_m[1]: {uniform: [-8, 8]}
    wind.velocity_ned_mps[1]: {uniform: [-6, 6]}
