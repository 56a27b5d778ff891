// Simulated robot base (see include/harmonic_nav/ros/sim_base_node.hpp for its topics).
#include <ros/ros.h>

#include "harmonic_nav/ros/node_main.hpp"
#include "harmonic_nav/ros/sim_base_node.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "sim_base");
  return harmonic_nav_ros::runNode("sim_base", [] {
    harmonic_nav_ros::SimBaseNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    harmonic_nav_ros::logEffectiveParams("sim_base");
    ros::spin();
  });
}
