#include "harmonic_nav/ros/map_server_node.hpp"

#include <fstream>
#include <stdexcept>

#include "harmonic_nav/core/error.hpp"
#include "harmonic_nav/core/map_io.hpp"
#include "harmonic_nav/ros/conversions.hpp"
#include "harmonic_nav/ros/params.hpp"

namespace harmonic_nav_ros {

MapServerNode::MapServerNode(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& yaml_path)
    : nh_(nh), pnh_(pnh) {
  readParam(pnh_, "frame_id", frame_id_);
  std::string path = yaml_path;
  if (path.empty()) readParam(pnh_, "yaml_filename", path);
  else recordParam(pnh_, "yaml_filename", "'" + path + "' (argument)", true);
  if (path.empty())
    throw std::runtime_error("no map: give the YAML file as argument or set ~yaml_filename");
  map_pub_ = nh_.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
  meta_pub_ = nh_.advertise<nav_msgs::MapMetaData>("map_metadata", 1, true);
  std::string error;
  if (load(path, error) != nav_msgs::LoadMap::Response::RESULT_SUCCESS)
    throw std::runtime_error(error);
  get_srv_ = nh_.advertiseService("static_map", &MapServerNode::onGetMap, this);
  change_srv_ = nh_.advertiseService("change_map", &MapServerNode::onChangeMap, this);
}

std::uint8_t MapServerNode::load(const std::string& yaml_path, std::string& error) {
  using Res = nav_msgs::LoadMap::Response;
  std::string path = yaml_path;
  if (path.rfind("file://", 0) == 0) path = path.substr(7);
  if (!std::ifstream(path).good()) {
    error = "map file '" + path + "' does not exist or cannot be read";
    ROS_ERROR_STREAM(error);
    return Res::RESULT_MAP_DOES_NOT_EXIST;
  }
  harmonic_nav::LoadedMap loaded;
  try {
    loaded = harmonic_nav::loadMap(path);
  } catch (const harmonic_nav::InputError& e) {
    error = e.what();
    ROS_ERROR_STREAM("cannot load map: " << error);
    return e.file() == path ? Res::RESULT_INVALID_MAP_METADATA : Res::RESULT_INVALID_MAP_DATA;
  } catch (const std::exception& e) {
    error = e.what();
    ROS_ERROR_STREAM("cannot load map: " << error);
    return Res::RESULT_UNDEFINED_FAILURE;
  }
  const ros::Time now = ros::Time::now();
  map_ = toRos(loaded.grid, frame_id_, now);
  map_pub_.publish(map_);
  meta_pub_.publish(map_.info);
  ROS_INFO_STREAM("map " << path << ": " << map_.info.width << " x " << map_.info.height
                         << " cells at " << map_.info.resolution << " m/cell, frame '" << frame_id_
                         << "'");
  error.clear();
  return Res::RESULT_SUCCESS;
}

bool MapServerNode::onGetMap(nav_msgs::GetMap::Request&, nav_msgs::GetMap::Response& res) {
  res.map = map_;
  return true;
}

bool MapServerNode::onChangeMap(nav_msgs::LoadMap::Request& req, nav_msgs::LoadMap::Response& res) {
  std::string error;
  res.result = load(req.map_url, error);
  if (res.result == nav_msgs::LoadMap::Response::RESULT_SUCCESS) res.map = map_;
  return true;
}

}  // namespace harmonic_nav_ros
