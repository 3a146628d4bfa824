# Control run: the acceptance's lidar noise and dropout without the localization error.
lidar:
  noise_stddev: 0.02
  dropout: 0.05
