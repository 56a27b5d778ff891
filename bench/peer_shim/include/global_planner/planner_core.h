// Shim (harmonic_nav bench, not ROS code): stands in for global_planner/planner_core.h, which
// pulls in ROS, costmap_2d and dynamic_reconfigure. The expanders and the gradient path need
// only the unassigned-potential constant from it.
#pragma once
#include <ros/console.h>
#include <costmap_2d/cost_values.h>
#define POT_HIGH 1.0e10  // unassigned cell potential (as in planner_core.h)
