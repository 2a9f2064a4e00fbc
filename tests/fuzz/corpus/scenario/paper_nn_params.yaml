name: fuzz_seed_paper_nn
vehicle: vehicles/paper_quad.yaml
target: {present: true, motion: {}}
policy:
  type: paper_nn
  params: {policy_file: policy/networks/paper_ibvs.json, v_z_min_mps: 0.5, v_z_max_mps: 14, c_z_min_m: 1, c_z_max_m: 40}
campaign:
  runs: 2
  vary:
    policy.params.yaw_gain_radps_per_px: {grid: [0.001, 0.002, 0.004]}
    policy.params.c_z_max_m: {uniform: [30, 50]}
