// The robot team's world (see include/harmonic_nav/ros/team_nodes.hpp for its topics).
#include <ros/ros.h>

#include "harmonic_nav/ros/node_main.hpp"
#include "harmonic_nav/ros/team_nodes.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "team_world");
  return harmonic_nav_ros::runNode("team_world", [] {
    harmonic_nav_ros::TeamWorldNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::spin();
  });
}
