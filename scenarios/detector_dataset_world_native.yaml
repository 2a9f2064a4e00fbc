# The new world's frames at the loop camera's native pixel scale, for training the detector that
# searches the perception benchmark's 1280x720 frames in native-resolution tiles:
# detector_dataset_world.yaml with the focal length 2.5x (800 px at 640x360). The detector's
# letterbox shrinks a frame by 0.8 to its 512x288 input, so a balloon there spans as many pixels
# as in the benchmark camera's (focal 640 px) and as in a tile; a 0.2 m balloon at 45 m is about
# 6 px, where the 320 px frames of detector_dataset_world.yaml make it 2 px. The same clutter,
# sky and haze; more distractors, more of them red and more of them boxes (houses with red
# roofs, vehicles, sign boards), the hard negatives a tile shows at that scale.
name: detector_dataset_world_native
description: labelled synthetic onboard frames of the new world at the 1280x720 loop camera's pixel scale (focal 800 px at 640x360), for training the tiled search's detector
vehicle: vehicles/paper_quad.yaml
duration_s: 12
initial: {position_ned_m: [0, 0, -10]}
target: {present: true, position_ned_m: [40, 5, -13], radius_m: 0.15}
camera: {width_px: 640, height_px: 360, focal_px: 800, rate_hz: 10}
sensor:
  source: render
  conversion: exact
  effects: {motion_blur: {exposure_s: 0.004, subframes: 4}}
dataset:
  val_fraction: 0.2
  distance_m: [2, 120]
  radius_m: [0.12, 0.3]
  noise: true
  distractors: [4, 16]
  reddish_fraction: 0.5
  box_fraction: 0.5
  outdoor_fraction: 0.5
  haze_per_m: [0, 0.004]
campaign:
  runs: 200
  seed: 1
  vary:
    target.position_ned_m[0]: {uniform: [35, 45]}
    target.position_ned_m[1]: {uniform: [-8, 8]}
    target.position_ned_m[2]: {uniform: [-15, -11]}
