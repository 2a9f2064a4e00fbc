name: bad_path
vehicle: vehicles/paper_quad.yaml
campaign:
  runs: 3
  vary:
    target.positon_ned_m[1]: {uniform: [-8, 8]}
