# lo >= hi: exit 2 naming problem.roi.c_z_m
problem:
  roi:
    c_z_m: [50, 0.5]
