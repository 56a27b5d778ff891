// global_planner: Dijkstra (or A*, distance/path transform) on the whole C-space map; ~plan,
// ~make_plan; replans when the map changes (harmonic_nav/ros/global_planner_node.hpp).
#include <ros/ros.h>

#include "harmonic_nav/ros/node_main.hpp"
#include "harmonic_nav/ros/global_planner_node.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "global_planner");
  return harmonic_nav_ros::runNode("global_planner", [] {
    ros::NodeHandle nh, pnh("~");
    harmonic_nav_ros::GlobalPlannerNode node(nh, pnh);
    harmonic_nav_ros::logEffectiveParams("global_planner");
    ros::spin();
  });
}
