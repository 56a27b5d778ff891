// map_server-compatible map publisher: `map_server [MAP.yaml]` (or ~yaml_filename).
#include <ros/ros.h>

#include "harmonic_nav/ros/map_server_node.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "map_server");
  std::vector<std::string> args;
  ros::removeROSArgs(argc, argv, args);
  try {
    harmonic_nav_ros::MapServerNode node(ros::NodeHandle(), ros::NodeHandle("~"), args.size() > 1 ? args[1] : "");
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL_STREAM("map_server: " << e.what());
    return 1;
  }
  return 0;
}
