# The frames the shipped balloon detector (render/models/balloon_detector.onnx) learned from:
# `interceptsim dataset` samples onboard views around the paper flight's approach (the balloon
# positions of paper_balloon_15ms's campaign), at 640x360 with the paper camera's field of view
# (f = 320 px: the same angles as 1280x720 at f = 640 px), with motion blur over a 4 ms exposure
# and the dataset section's domain randomisation (light, colours, distractors, occluders, noise).
name: detector_dataset
description: labelled synthetic onboard frames for training and measuring balloon detectors
vehicle: vehicles/paper_quad.yaml
duration_s: 12
initial: {position_ned_m: [0, 0, -10]}
target: {present: true, position_ned_m: [40, 5, -13], radius_m: 0.15}
camera: {width_px: 640, height_px: 360, focal_px: 320, rate_hz: 10}
sensor:
  source: render
  conversion: exact
  effects: {motion_blur: {exposure_s: 0.004, subframes: 4}}
dataset:
  val_fraction: 0.2
  distance_m: [2, 60]
  radius_m: [0.12, 0.3]
  noise: true
campaign:
  runs: 200
  seed: 1
  vary:
    target.position_ned_m[0]: {uniform: [35, 45]}
    target.position_ned_m[1]: {uniform: [-8, 8]}
    target.position_ned_m[2]: {uniform: [-15, -11]}
