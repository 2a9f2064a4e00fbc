name: unknown_key
vehicle: vehicles/paper_quad.yaml
duration_s: 5
initial:
  position_ned_m: [0, 0, -10]
  velocty_ned_mps: [1, 0, 0]
