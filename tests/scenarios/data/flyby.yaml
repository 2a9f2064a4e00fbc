# A scripted flight past a balloon (camera-in-the-loop test): from hover 10 m up, fly north at
# 8 m/s, passing 2 m to the left of and 1 m below the balloon, yawing slowly.
name: flyby
vehicle: vehicles/paper_quad.yaml
duration_s: 8
initial: {position_ned_m: [0, 0, -10]}
target: {present: true, position_ned_m: [45, 2, -11], radius_m: 0.3}
camera: {rate_hz: 10}
sensor: {source: render, conversion: exact}
commands:
  - {t_s: 0, velocity_ned_mps: [8, 0, 0], yaw_rate_degps: 2}
