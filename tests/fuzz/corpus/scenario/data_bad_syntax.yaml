name: bad_syntax
vehicle: vehicles/paper_quad.yaml
initial: {position_ned_m: [0, 0, -10]
duration_s: 5
