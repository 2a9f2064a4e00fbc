# paper_balloon_15ms (the same flight, policy and campaign) with perception in the loop:
# the paper flight seen by the rendered camera, HSV colour detector.
# docs/detection.md compares the oracle, HSV and learned detectors on it.
name: paper_balloon_15ms_hsv
description: the paper flight seen by the rendered camera, HSV colour detector
vehicle: vehicles/paper_quad.yaml
duration_s: 12
initial: {position_ned_m: [0, 0, -10]}
target: {present: true, position_ned_m: [40, 5, -13], radius_m: 0.15}
camera: {rate_hz: 10, latency_s: 0.0}
sensor: {source: render, conversion: exact}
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
