# 'speed' is not a RoI key: exit 2 naming problem.roi.speed
problem:
  roi:
    speed: [1, 2]
