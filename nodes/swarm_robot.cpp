// One swarm robot's controller (see include/harmonic_nav/ros/swarm_nodes.hpp for its topics).
#include <ros/ros.h>

#include "harmonic_nav/ros/node_main.hpp"
#include "harmonic_nav/ros/swarm_nodes.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "swarm_robot");
  return harmonic_nav_ros::runNode("swarm_robot", [] {
    harmonic_nav_ros::SwarmRobotNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::spin();
  });
}
