// Simulated robot base (see include/harmonic_nav/ros/sim_base_node.hpp for its topics).
#include <ros/ros.h>

#include "harmonic_nav/ros/sim_base_node.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "sim_base");
  try {
    harmonic_nav_ros::SimBaseNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL_STREAM("sim_base: " << e.what());
    return 1;
  }
  return 0;
}
