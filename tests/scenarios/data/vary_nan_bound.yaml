# Hostile input: a NaN bound in the campaign section (fly must refuse the file as batch does).
name: vary_nan_bound
vehicle: vehicles/paper_quad.yaml
target: {present: true, position_ned_m: [40, 5, -13]}
policy: {type: pursuit}
campaign:
  runs: 3
  vary:
    target.position_ned_m[1]: {uniform: [-8, .nan]}
