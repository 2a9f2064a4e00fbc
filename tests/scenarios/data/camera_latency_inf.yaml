# Hostile input: an infinite camera latency.
name: camera_latency_inf
vehicle: vehicles/paper_quad.yaml
target: {present: true, position_ned_m: [40, 5, -13]}
camera:
  rate_hz: 10
  latency_s: .inf
policy: {type: pursuit}
campaign: {runs: 3}
