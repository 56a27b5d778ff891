// A map_server-compatible map publisher: reads a map_server YAML map with the core's loadMap
// and publishes it latched on `map` and `map_metadata`; answers `static_map`
// (nav_msgs/GetMap) and swaps maps at run time on `change_map` (nav_msgs/LoadMap), as
// map_server 1.16 does.
#pragma once

#include <string>

#include <nav_msgs/GetMap.h>
#include <nav_msgs/LoadMap.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>

namespace harmonic_nav_ros {

class MapServerNode {
 public:
  /// `yaml_path` empty: the path comes from the private parameter ~yaml_filename. Throws
  /// std::runtime_error when no map can be loaded at start-up.
  MapServerNode(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& yaml_path);

  /// Loads and publishes a map; on failure keeps the current one, returns a
  /// nav_msgs::LoadMap result code and sets `error`.
  std::uint8_t load(const std::string& yaml_path, std::string& error);

  const nav_msgs::OccupancyGrid& current() const { return map_; }

 private:
  bool onGetMap(nav_msgs::GetMap::Request& req, nav_msgs::GetMap::Response& res);
  bool onChangeMap(nav_msgs::LoadMap::Request& req, nav_msgs::LoadMap::Response& res);

  ros::NodeHandle nh_, pnh_;
  std::string frame_id_ = "map";
  nav_msgs::OccupancyGrid map_;
  ros::Publisher map_pub_, meta_pub_;
  ros::ServiceServer get_srv_, change_srv_;
};

}  // namespace harmonic_nav_ros
