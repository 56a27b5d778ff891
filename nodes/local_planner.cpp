// local_planner: the move_base action server (move_base, /move_base_simple/goal) driven by the
// harmonic local window (harmonic_nav/ros/local_planner_node.hpp).
#include <memory>

#include <ros/ros.h>

#include "harmonic_nav/ros/node_main.hpp"
#include "harmonic_nav/ros/local_planner_node.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "move_base");
  return harmonic_nav_ros::runNode("local_planner", [] {
    ros::NodeHandle nh, pnh("~");
    ros::AsyncSpinner spinner(2);  // map and scan callbacks while the action thread runs
    spinner.start();
    harmonic_nav_ros::MoveBaseServer server(
        nh, pnh, std::make_unique<harmonic_nav_ros::HarmonicController>(nh, pnh));
    harmonic_nav_ros::logEffectiveParams("local_planner");
    ros::waitForShutdown();
  });
}
