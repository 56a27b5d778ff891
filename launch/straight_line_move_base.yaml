# straight_line_move_base: the trivial straight-line follower behind the move_base action.
# Unset parameters keep the defaults of harmonic_nav::control::StraightLineOptions and
# harmonic_nav_ros::MoveBaseServerOptions.
global_frame: map
robot_base_frame: base_link
controller_frequency: 20.0
xy_goal_tolerance: 0.1
yaw_goal_tolerance: 0.1
max_vel_x: 0.3
max_vel_theta: 1.0
