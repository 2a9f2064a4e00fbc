# The paper's case study (Ke et al., section "Training of interception policy").
#   interceptsim train policy/configs/paper_ibvs_train.yaml --out policy/networks/paper_ibvs.json
# Keys left out keep their defaults; the policy file stores the fully resolved config.
seed: 1
threads: 2                 # results do not depend on it
problem:
  eta: 2.0                 # Eq. Lyapunov_condition
  w_gain: 1.0              # W = w_gain * pbar^2
  roi:                     # Tab. ROIrange, [lo, hi]
    pbar: [-1, 1]
    omega_y_radps: [-0.2, 0.2]
    v_z_mps: [0.1, 15]
    c_z_m: [0.5, 50]
  input_bounds:            # not in the paper; wide enough never to bind in the RoI (<= 135 m/s needed)
    v_x_mps: [-150, 150]
    v_y_mps: [-150, 150]
dataset:
  sampling: random         # seeded uniform states in the RoI
  samples: 40000
  inexact: exclude
  solver:
    tolerance: 1.0e-9
training:
  hidden_layers: [16, 16, 16]
  activation: tanh
  loss: mean_norm          # the paper's (1/N) sum ||c(x_j) - u_j||
  learning_rate: 0.01
  learning_rate_final: 0.0001
  epochs: 40
  batch_size: 128
  validation_fraction: 0.05
verify:
  reference: {v_z_mps: 15, omega_y_radps: 0, pbar_other: 0}
  reference_resolution: [1000, 1000]      # pbar x c_z: 1e6 points per axis
  full_roi_resolution: [100, 30, 100, 5, 5]
  map_resolution: [200, 200]
particle:
  v_z_mps: 15
  c_z_stop_m: 0.5
  fixed_c_z_m: 10
  dt_s: 0.001
