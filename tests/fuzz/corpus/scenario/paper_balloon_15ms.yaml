# The paper's flight: hover, enter interception, close on a static red balloon at a final
# speed of 15 m/s with the paper's NN policy (c_z fixed at 10 m, yaw law 0.002 * p_x),
# camera 10 Hz, policy 30 Hz. Balloon 40 m ahead, 5 m to the right, 3 m up.
name: paper_balloon_15ms
description: static balloon, paper NN policy, oracle sensor, 15 m/s final speed
vehicle: vehicles/paper_quad.yaml
duration_s: 12
initial: {position_ned_m: [0, 0, -10]}
target: {present: true, position_ned_m: [40, 5, -13], radius_m: 0.15}
camera: {rate_hz: 10, latency_s: 0.0}
sensor: {source: oracle, conversion: exact, oracle: {pixel_noise_px: 1.0, dropout_probability: 0.02}}
policy:
  type: paper_nn
  start_s: 1.0
  forward_speed_mps: 15
  ramp_s: 3.0
  distance: {source: fixed, fixed_m: 10}
  params: {policy_file: policy/networks/paper_ibvs.json}
campaign:
  runs: 200
  seed: 1
  vary:
    target.position_ned_m[0]: {uniform: [35, 45]}
    target.position_ned_m[1]: {uniform: [-8, 8]}
    target.position_ned_m[2]: {uniform: [-15, -11]}
