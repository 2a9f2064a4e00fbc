# Hand-cut seed: scripted commands (NaN keeps the previous value), YAML anchors and aliases,
# flow and block styles mixed.
name: fuzz_seed_commands
vehicle: vehicles/paper_quad.yaml
duration_s: 8
wind: {velocity_ned_mps: &wind [1.0, -0.5, 0.0]}
initial:
  position_ned_m: [0, 0, -10]
  velocity_ned_mps: *wind
commands:
  - {t_s: 0.0, velocity_ned_mps: [0, 0, 0], yaw_rate_degps: 0}
  - {t_s: 1.5, velocity_ned_mps: [2, .nan, 0]}
  - t_s: 3.0
    velocity_ned_mps: [.nan, 1, -0.5]
    yaw_rate_degps: 30
  - {t_s: 6.0, yaw_rate_degps: .nan}
campaign:
  runs: 2
  vary:
    commands[1].t_s: {uniform: [1.0, 2.0]}
    wind.velocity_ned_mps[0]: {normal: [0, 0]}
