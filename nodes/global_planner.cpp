// global_planner: Dijkstra (or A*, distance/path transform) on the whole C-space map; ~plan,
// ~make_plan; replans when the map changes (harmonic_nav/ros/global_planner_node.hpp).
#include <ros/ros.h>

#include "harmonic_nav/ros/global_planner_node.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "global_planner");
  try {
    ros::NodeHandle nh, pnh("~");
    harmonic_nav_ros::GlobalPlannerNode node(nh, pnh);
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL_STREAM("global_planner: " << e.what());
    return 1;
  }
  return 0;
}
