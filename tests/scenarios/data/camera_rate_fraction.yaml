# Hostile input: a camera rate that is not a whole number of hertz.
name: camera_rate_fraction
vehicle: vehicles/paper_quad.yaml
target: {present: true, position_ned_m: [40, 5, -13]}
camera: {rate_hz: 12.5}
policy: {type: pursuit}
