# Hostile input: an infinite camera frame rate (every command must refuse it before flying).
name: camera_rate_inf
vehicle: vehicles/paper_quad.yaml
target: {present: true, position_ned_m: [40, 5, -13]}
camera: {rate_hz: .inf}
policy: {type: pursuit}
campaign: {runs: 3}
