// map_server-compatible map publisher: `map_server [MAP.yaml]` (or ~yaml_filename).
#include <ros/ros.h>

#include "harmonic_nav/ros/node_main.hpp"
#include "harmonic_nav/ros/map_server_node.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "map_server");
  std::vector<std::string> args;
  ros::removeROSArgs(argc, argv, args);
  return harmonic_nav_ros::runNode("map_server", [&args] {
    harmonic_nav_ros::MapServerNode node(ros::NodeHandle(), ros::NodeHandle("~"),
                                         args.size() > 1 ? args[1] : "");
    harmonic_nav_ros::logEffectiveParams("map_server");
    ros::spin();
  });
}
