# perception_far_clutter_hsv_outdoor.yaml with the sensor of perception_far_clutter_learned_track.yaml:
# the learned detector trained on the new world (render/models/balloon_detector_world.onnx), its
# colour check and the image-space tracker, flying the benchmark's approach over the outdoor
# scene (terrain, the daylight sky with clouds, sun shadows, haze, 4x MSAA, a power line, birds,
# the balloon's tether). Not one of the benchmark's arms (about 15x the CPU per frame of their scene); README
# shows frames of its run video.
name: perception_far_clutter_learned_track_outdoor
description: the perception benchmark flight and clutter over the outdoor scene (terrain, daylight sky, clouds, sun shadows, MSAA, a power line, birds, the balloon's tether), learned detector with the colour check and the image-space tracker
vehicle: vehicles/paper_quad.yaml
duration_s: 16
initial: {position_ned_m: [0, 0, -10]}
target: {present: true, position_ned_m: [115, 0, -11], radius_m: 0.2}
camera: {rate_hz: 10, latency_s: 0.0}
sensor:
  source: render
  conversion: exact
  effects:
    motion_blur: {exposure_s: 0.004, subframes: 4}
    distortion: {k1: -0.05, k2: 0.01}
    noise: {enabled: true}
  detector:
    {type: onnx, model: render/models/balloon_detector_world.onnx, layout: yolov5, input_size: [512, 288], conf: 0.5,
     colour_check: {enabled: true}}   # a box counts only if its contrast to its surroundings is red
  tracker:
    enabled: true
    confirm_hits: 2
    confirm_window: 3
    max_coast_frames: 5
    candidates: 5   # the gate chooses the balloon among the detector's survivors in the window
    search: {crop: true, crop_scale: 1.0, acquire: tiles_and_full}
scene:
  msaa_samples: 4
  shadows: {enabled: true}
  balloon: {tether: {enabled: true}}
  birds: {count: 12, north_m: [20, 160], east_m: [-40, 40], height_m: [14, 35]}
  ground: {pattern: terrain}
  sky: {model: daylight, turbidity: 3, cloud_cover: 0.3, sun_elevation_deg: 25, sun_azimuth_deg: 120, haze_per_m: 0.002}
  distractors:
    # Red sign boards on grey posts, facing the approach.
    - {kind: box, base_W_m: [45, -9, 0], size_m: [0.15, 2.4, 1.6], height_m: 6.0, rgb: [0.82, 0.08, 0.07]}
    - {kind: pole, base_W_m: [45, -9, 0], height_m: 4.4, radius_m: 0.08, rgb: [0.55, 0.55, 0.55]}
    - {kind: box, base_W_m: [62, 10, 0], size_m: [0.15, 2.0, 2.0], height_m: 5.5, rgb: [0.78, 0.10, 0.09]}
    - {kind: pole, base_W_m: [62, 10, 0], height_m: 3.5, radius_m: 0.08, rgb: [0.55, 0.55, 0.55]}
    - {kind: box, base_W_m: [80, -4, 0], size_m: [0.15, 1.6, 1.2], height_m: 4.0, rgb: [0.85, 0.12, 0.10]}
    - {kind: pole, base_W_m: [80, -4, 0], height_m: 2.8, radius_m: 0.08, rgb: [0.55, 0.55, 0.55]}
    # Houses with red roofs.
    - {kind: box, base_W_m: [100, 22, 0], size_m: [10, 8, 5], height_m: 5, rgb: [0.80, 0.78, 0.72]}
    - {kind: box, base_W_m: [100, 22, 0], size_m: [10.6, 8.6, 0.6], height_m: 5.6, rgb: [0.70, 0.12, 0.08]}
    - {kind: box, base_W_m: [135, -26, 0], size_m: [8, 12, 4], height_m: 4, rgb: [0.75, 0.72, 0.66]}
    - {kind: box, base_W_m: [135, -26, 0], size_m: [8.6, 12.6, 0.6], height_m: 4.6, rgb: [0.74, 0.16, 0.10]}
    # Red and white vehicles.
    - {kind: box, base_W_m: [55, 4, 0], size_m: [4.3, 1.8, 1.4], height_m: 1.4, rgb: [0.80, 0.06, 0.06]}
    - {kind: box, base_W_m: [90, -13, 0], size_m: [1.8, 4.3, 1.5], height_m: 1.5, rgb: [0.75, 0.05, 0.08]}
    - {kind: box, base_W_m: [70, 16, 0], size_m: [4.5, 1.9, 1.5], height_m: 1.5, rgb: [0.90, 0.90, 0.88]}
    # Balloons of other colours.
    - {kind: sphere, base_W_m: [70, -7, 0], height_m: 11.6, radius_m: 0.3, rgb: [0.95, 0.80, 0.10]}
    - {kind: sphere, base_W_m: [105, 9, 0], height_m: 12.5, radius_m: 0.25, rgb: [0.15, 0.35, 0.85]}
    # Trees and poles.
    - {kind: tree, base_W_m: [50, 18, 0], height_m: 10, radius_m: 0.25, canopy_radius_m: 3.0, rgb: [0.16, 0.36, 0.12]}
    - {kind: tree, base_W_m: [85, 20, 0], height_m: 12, radius_m: 0.3, canopy_radius_m: 3.5, rgb: [0.20, 0.40, 0.15]}
    - {kind: tree, base_W_m: [110, -16, 0], height_m: 9, radius_m: 0.25, canopy_radius_m: 2.8, rgb: [0.18, 0.38, 0.13]}
    - {kind: tree, base_W_m: [150, 12, 0], height_m: 13, radius_m: 0.3, canopy_radius_m: 4.0, rgb: [0.17, 0.35, 0.12]}
    - {kind: pole, base_W_m: [40, 14, 0], height_m: 9, radius_m: 0.15, rgb: [0.45, 0.45, 0.48]}
    - {kind: pole, base_W_m: [95, -6, 0], height_m: 8, radius_m: 0.12, rgb: [0.40, 0.30, 0.22]}
    # A power line across the approach, its two wires 16-19 m up (over the flight), and its poles.
    - {kind: pole, base_W_m: [75, -40, 0], height_m: 19, radius_m: 0.2, rgb: [0.42, 0.36, 0.30]}
    - {kind: pole, base_W_m: [75, 40, 0], height_m: 19, radius_m: 0.2, rgb: [0.42, 0.36, 0.30]}
    - {kind: wire, base_W_m: [75, -40, 0], end_W_m: [75, 40, 0], height_m: 18.7, sag_m: 2.0, radius_m: 0.012, rgb: [0.12, 0.12, 0.12]}
    - {kind: wire, base_W_m: [75, -40, 0], end_W_m: [75, 40, 0], height_m: 17.9, sag_m: 2.0, radius_m: 0.012, rgb: [0.12, 0.12, 0.12]}
# Far out the balloon is under a pixel: until the first detection the vehicle flies on north at
# 10 m/s (lost.search_forward_speed_mps), and a run ends as target_lost only after 14 s without one.
termination: {target_lost_s: 14}
policy:
  type: paper_nn
  start_s: 1.0
  forward_speed_mps: 15
  ramp_s: 3.0
  lost: {hold_s: 0.5, search_forward_speed_mps: 10}
  distance: {source: fixed, fixed_m: 10}
  params: {policy_file: policy/networks/paper_ibvs.json}
campaign:
  runs: 50
  seed: 1
  vary:
    target.position_ned_m[0]: {uniform: [80, 150]}
    target.position_ned_m[1]: {uniform: [-10, 10]}
    target.position_ned_m[2]: {uniform: [-14, -8]}
    target.radius_m: {uniform: [0.15, 0.3]}
    scene.sky.sun_azimuth_deg: {uniform: [-60, 60]}
