# grid sampling needs 5 counts (pbar, v_z, c_z, omega_y, pbar_other): exit 2 naming dataset.grid
dataset:
  sampling: grid
  grid: [10, 10, 10]
