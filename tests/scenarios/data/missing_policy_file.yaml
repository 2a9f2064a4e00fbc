# Hostile input: the paper network's file does not exist.
name: missing_policy_file
vehicle: vehicles/paper_quad.yaml
target: {present: true, position_ned_m: [40, 5, -13]}
policy:
  type: paper_nn
  params: {policy_file: no_such_network.json}
