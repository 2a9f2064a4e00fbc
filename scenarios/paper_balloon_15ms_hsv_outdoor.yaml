# paper_balloon_15ms_hsv (the same flight, policy, detector and campaign) over the outdoor
# scene: noise-textured terrain, the daylight sky with clouds, haze and 4x multisampling
# (docs/rendering.md).
name: paper_balloon_15ms_hsv_outdoor
description: the paper flight seen by the rendered camera over the outdoor scene, HSV colour detector
vehicle: vehicles/paper_quad.yaml
duration_s: 12
initial: {position_ned_m: [0, 0, -10]}
target: {present: true, position_ned_m: [40, 5, -13], radius_m: 0.15}
camera: {rate_hz: 10, latency_s: 0.0}
sensor: {source: render, conversion: exact}
scene:
  msaa_samples: 4
  ground: {pattern: terrain}
  sky: {model: daylight, turbidity: 3, cloud_cover: 0.35, haze_per_m: 0.002}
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
