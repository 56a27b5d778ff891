# Odometry that drifts (2 % distance error, 0.02 rad/s heading bias, some noise) and a
# re-localisation every 5 s that corrects map -> odom (the seed's position correction).
drift:
  linear_scale_error: 0.02
  angular_bias: 0.02
  linear_noise: 0.01
  angular_noise: 0.01
  seed: 1
relocalization_period: 5.0
