name: repro
vehicle: vehicles/paper_quad.yaml
target: {present: true}
campaign:
  runs: 1
  vary:
    target.position_ned_m[99999999999]: {uniform: [0, 1]}
