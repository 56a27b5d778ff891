// The swarm simulator (see include/harmonic_nav/ros/swarm_nodes.hpp for its topics).
#include <ros/ros.h>

#include "harmonic_nav/ros/node_main.hpp"
#include "harmonic_nav/ros/swarm_nodes.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "swarm_sim");
  return harmonic_nav_ros::runNode("swarm_sim", [] {
    harmonic_nav_ros::SwarmSimNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::spin();
  });
}
