# eta <= 0: exit 2 naming problem.eta
problem:
  eta: 0
