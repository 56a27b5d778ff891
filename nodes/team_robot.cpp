// One team robot's layers (see include/harmonic_nav/ros/team_nodes.hpp for its topics).
#include <ros/ros.h>

#include "harmonic_nav/ros/node_main.hpp"
#include "harmonic_nav/ros/team_nodes.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "team_robot");
  return harmonic_nav_ros::runNode("team_robot", [] {
    harmonic_nav_ros::TeamRobotNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::spin();
  });
}
