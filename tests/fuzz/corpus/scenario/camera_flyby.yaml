# A scripted flight past a balloon, seen by the rendered camera (the camera-in-the-loop test):
# from hover 10 m up, fly north at 8 m/s, passing the balloon 2 m to its left and 1 m below it
# (the balloon is 2 m east and 1 m up of the flight line), yawing slowly.
name: camera_flyby
vehicle: vehicles/paper_quad.yaml
duration_s: 8
initial: {position_ned_m: [0, 0, -10]}
target: {present: true, position_ned_m: [45, 2, -11], radius_m: 0.3}
camera: {rate_hz: 10}
sensor: {source: render, conversion: exact}
commands:
  - {t_s: 0, velocity_ned_mps: [8, 0, 0], yaw_rate_degps: 2}
