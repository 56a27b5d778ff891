# global_planner: unset parameters keep the defaults of
# harmonic_nav::navigation::GlobalPlannerOptions and CSpaceOptions (docs/ros.md).
global_frame: map
robot_base_frame: base_link
planner: dijkstra         # dijkstra | astar | distance_transform | path_transform | wavefront | voronoi
default_tolerance: 0.0    # [m]
robot_radius: 0.15
cspace_tolerance: 0.05
