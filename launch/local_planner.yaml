# local_planner (the move_base action server with the harmonic local window). Unset parameters
# keep the defaults of harmonic_nav::navigation::LocalWindowOptions, CSpaceOptions,
# harmonic_nav_ros::HarmonicControllerOptions and MoveBaseServerOptions (docs/ros.md).
global_frame: map
robot_base_frame: base_link
controller_frequency: 20.0
robot_radius: 0.15        # as sim_base.yaml
cspace_tolerance: 0.05    # extra C-space margin [m]
window_size: 2.0          # [m]
recentre_margin: 0.5      # [m]
xy_goal_tolerance: 0.1
yaw_goal_tolerance: 0.1
max_vel_x: 0.4
max_vel_theta: 1.5
acc_lim_x: 1.0
acc_lim_theta: 3.0
progress_timeout: 15.0    # [s] abort when the remaining path does not shrink
solve_budget_ms: 5.0
hit_radius: 0.16          # [m] laser hits grown by the robot radius + 1 cm (not the full C-space margin)
hit_lifetime: 3.0         # [s] laser hits not seen again for this long are freed (moving obstacles)
scan_clearing: true       # beams free the hit cells they pass through (raytrace clearing; costmap_2d's clearing)
# Steering (issue 7; docs/steering.md "local planner"): the law on the window's potential, the
# seed's approach strategy (the goal's yaw = heading of travel on arrival) and the bias modes.
steering_law: steepest    # steepest (the interpolated-gradient follower) | newton
approach: false           # true: arrive travelling along the goal's yaw where there is room
turning_radius: 0.2       # [m] approach: how fast the bias may turn
sensor_range: 2.0         # [m] approach: the goal must be this near and in line of sight
bias: none                # none | N NE E SE S SW W NW | left | right (not with approach)
