# paper_balloon_15ms_learned (the same flight, policy and campaign) with the image-space tracker:
# the learned detector re-detects at native resolution in a window around the track's prediction
# and searches the frame by tiles while there is no track; coasted frames report the prediction.
name: paper_balloon_15ms_learned_tracker
description: the paper flight seen by the rendered camera, the learned detector with the image-space tracker
vehicle: vehicles/paper_quad.yaml
duration_s: 12
initial: {position_ned_m: [0, 0, -10]}
target: {present: true, position_ned_m: [40, 5, -13], radius_m: 0.15}
camera: {rate_hz: 10, latency_s: 0.0}
sensor:
  source: render
  conversion: exact
  detector: {type: onnx, model: render/models/balloon_detector.onnx, layout: yolov5, input_size: [512, 288], conf: 0.5}
  tracker:
    enabled: true
    confirm_hits: 2
    confirm_window: 3
    max_coast_frames: 5
    search: {crop: true, crop_scale: 1.0, acquire: tiles}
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
