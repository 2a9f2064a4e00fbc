# Hover, then a 0 -> 15 m/s forward (north) step, then a yaw-rate step while holding 15 m/s.
name: velocity_step
description: hover, 0 -> 15 m/s forward velocity step, then a 30 deg/s yaw-rate step
vehicle: vehicles/paper_quad.yaml
duration_s: 24
initial:
  position_ned_m: [0, 0, -20]
commands:
  - {t_s: 0, velocity_ned_mps: [0, 0, 0], yaw_rate_degps: 0}
  - {t_s: 2, velocity_ned_mps: [15, 0, 0]}
  - {t_s: 14, yaw_rate_degps: 30}
  - {t_s: 20, yaw_rate_degps: 0}
