# The frames of the new world for training and measuring balloon detectors: detector_dataset.yaml
# (the same camera, approach and randomisation) with the new world's dataset keys on. Half the
# frames over the outdoor scene (terrain, daylight sky, clouds), haze on every frame, a third of
# the distractors boxes (houses with roofs, vehicles, sign boards; 30 % of all distractors red
# or reddish), and balloons out to 120 m, the perception benchmark's far range.
name: detector_dataset_world
description: labelled synthetic onboard frames of the new world (outdoor scene, boxes, haze), for training and measuring balloon detectors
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
  distance_m: [2, 120]
  radius_m: [0.12, 0.3]
  noise: true
  box_fraction: 0.35
  outdoor_fraction: 0.5
  haze_per_m: [0, 0.004]
campaign:
  runs: 200
  seed: 1
  vary:
    target.position_ned_m[0]: {uniform: [35, 45]}
    target.position_ned_m[1]: {uniform: [-8, 8]}
    target.position_ned_m[2]: {uniform: [-15, -11]}
