# Issue 15 section 4: lidar noise 0.02 m, dropout 5 %, a 5 cm / 2 degree localization error.
lidar:
  noise_stddev: 0.02
  dropout: 0.05
localization:
  error_xy_m: 0.05
  error_yaw_rad: 0.03490658503988659   # 2 degrees
  correlation_time_s: 20.0
