# W = w_gain * pbar^2 not positive: exit 2 naming problem.w_gain
problem:
  w_gain: -1
