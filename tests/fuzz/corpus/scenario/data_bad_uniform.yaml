name: bad_uniform
vehicle: vehicles/paper_quad.yaml
target: {present: true}
campaign:
  runs: 3
  vary:
    target.position_ned_m[1]: {uniform: [8, -8]}
