# global_planner: unset parameters keep the defaults of
# harmonic_nav::navigation::GlobalPlannerOptions and CSpaceOptions (docs/ros.md).
global_frame: map
robot_base_frame: base_link
planner: dijkstra         # dijkstra | astar | distance_transform | path_transform | wavefront | voronoi
default_tolerance: 0.0    # [m]
robot_radius: 0.15
cspace_tolerance: 0.05
# The obstacle layer (the laser's hits, as launch/local_planner.yaml has them): plans see what
# the laser sees; new hits on the plan replan it.
use_scan: true
hit_radius: 0.16
hit_lifetime: 3.0
scan_clearing: true
