# A reduced case-study config for smoke tests: seconds, not the shipped quality.
seed: 7
threads: 2
dataset:
  samples: 4000
training:
  epochs: 6
  batch_size: 256
verify:
  reference_resolution: [200, 200]
  full_roi_resolution: [20, 4, 20, 3, 3]
  map_resolution: [60, 50]
  maps:
    - {v_z_mps: 15, omega_y_radps: 0, pbar_other: 0}
    - {v_z_mps: 5, omega_y_radps: 0.1, pbar_other: 0.5}
particle:
  dt_s: 0.002
