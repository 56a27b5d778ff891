# sim_base parameters for the demo robot (a TurtleBot-sized differential drive). Anything not
# set here keeps the default of harmonic_nav::sim::SimBaseOptions (docs/ros.md lists them).
drive: differential
robot_radius: 0.15
max_vel_x: 0.4
min_vel_x: -0.1
max_vel_theta: 1.5
acc_lim_x: 1.0
acc_lim_theta: 3.0
cmd_timeout: 0.5
rate: 50.0
scan_rate: 10.0
scan:
  angle_min: -2.35619449
  angle_max: 2.35619449
  num_beams: 271
  range_min: 0.05
  range_max: 6.0
  noise_stddev: 0.005
drift:
  linear_scale_error: 0.0
  angular_bias: 0.0
relocalization_period: 0.0
# Moving obstacles wait when they would come within robot_gap of the robot; after patience
# seconds of waiting they turn away on a new (seeded) heading (ObstacleMotionOptions).
obstacle_motion:
  patience: 2.0
  robot_gap: 0.05
