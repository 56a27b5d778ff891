#include "harmonic_nav/ros/conversions.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace harmonic_nav_ros {

geometry_msgs::Quaternion yawToQuaternion(double yaw) {
  geometry_msgs::Quaternion q;
  q.x = 0.0;
  q.y = 0.0;
  q.z = std::sin(0.5 * yaw);
  q.w = std::cos(0.5 * yaw);
  return q;
}

double quaternionToYaw(const geometry_msgs::Quaternion& q) {
  // z axis heading of the rotated x axis (tf2::getYaw's formula).
  const double siny = 2.0 * (q.w * q.z + q.x * q.y);
  const double cosy = 1.0 - 2.0 * (q.y * q.y + q.z * q.z);
  if (siny == 0.0 && cosy == 0.0) return 0.0;
  return std::atan2(siny, cosy);
}

geometry_msgs::Pose toRos(const Pose2D& p) {
  geometry_msgs::Pose m;
  m.position.x = p.x;
  m.position.y = p.y;
  m.position.z = 0.0;
  m.orientation = yawToQuaternion(p.yaw);
  return m;
}

Pose2D fromRos(const geometry_msgs::Pose& p) {
  return Pose2D{p.position.x, p.position.y, quaternionToYaw(p.orientation)};
}

geometry_msgs::PoseStamped toRosStamped(const Pose2D& p, const std::string& frame_id,
                                        const ros::Time& stamp) {
  geometry_msgs::PoseStamped m;
  m.header.frame_id = frame_id;
  m.header.stamp = stamp;
  m.pose = toRos(p);
  return m;
}

geometry_msgs::Transform toRosTransform(const Pose2D& p) {
  geometry_msgs::Transform t;
  t.translation.x = p.x;
  t.translation.y = p.y;
  t.translation.z = 0.0;
  t.rotation = yawToQuaternion(p.yaw);
  return t;
}

Pose2D fromRos(const geometry_msgs::Transform& t) {
  return Pose2D{t.translation.x, t.translation.y, quaternionToYaw(t.rotation)};
}

geometry_msgs::TransformStamped toRosTransformStamped(const Pose2D& p, const std::string& parent,
                                                      const std::string& child,
                                                      const ros::Time& stamp) {
  geometry_msgs::TransformStamped t;
  t.header.frame_id = parent;
  t.header.stamp = stamp;
  t.child_frame_id = child;
  t.transform = toRosTransform(p);
  return t;
}

nav_msgs::MapMetaData toRos(const GridInfo& info, const ros::Time& map_load_time) {
  nav_msgs::MapMetaData m;
  m.map_load_time = map_load_time;
  m.resolution = static_cast<float>(info.resolution);
  m.width = static_cast<std::uint32_t>(info.width);
  m.height = static_cast<std::uint32_t>(info.height);
  m.origin = toRos(info.origin);
  return m;
}

GridInfo fromRos(const nav_msgs::MapMetaData& meta) {
  if (meta.width > 0x7fffffffu || meta.height > 0x7fffffffu)
    throw std::invalid_argument("MapMetaData: width/height too large");
  GridInfo info;
  info.width = static_cast<int>(meta.width);
  info.height = static_cast<int>(meta.height);
  // The message carries float32: take the shortest decimal that rounds to it (0.05f -> 0.05),
  // which is what the map's YAML said.
  info.resolution = meta.resolution;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.7g", static_cast<double>(meta.resolution));
  const double decimal = std::strtod(buf, nullptr);
  if (static_cast<float>(decimal) == meta.resolution) info.resolution = decimal;
  info.origin = fromRos(meta.origin);
  info.validate();
  return info;
}

nav_msgs::OccupancyGrid toRos(const OccupancyGrid& grid, const std::string& frame_id,
                              const ros::Time& stamp) {
  nav_msgs::OccupancyGrid m;
  m.header.frame_id = frame_id;
  m.header.stamp = stamp;
  m.info = toRos(grid.info(), stamp);
  m.data.assign(grid.data().begin(), grid.data().end());
  return m;
}

OccupancyGrid fromRos(const nav_msgs::OccupancyGrid& msg) {
  const GridInfo info = fromRos(msg.info);
  if (msg.data.size() != info.size())
    throw std::invalid_argument("OccupancyGrid: data has " + std::to_string(msg.data.size()) +
                                " values, expected width*height = " + std::to_string(info.size()));
  return OccupancyGrid(info, std::vector<std::int8_t>(msg.data.begin(), msg.data.end()));
}

nav_msgs::Path toRos(const std::vector<Pose2D>& path, const std::string& frame_id,
                     const ros::Time& stamp) {
  nav_msgs::Path m;
  m.header.frame_id = frame_id;
  m.header.stamp = stamp;
  m.poses.reserve(path.size());
  for (const Pose2D& p : path) m.poses.push_back(toRosStamped(p, frame_id, stamp));
  return m;
}

std::vector<Pose2D> fromRos(const nav_msgs::Path& path) {
  std::vector<Pose2D> out;
  out.reserve(path.poses.size());
  for (const auto& p : path.poses) out.push_back(fromRos(p.pose));
  return out;
}

harmonic_nav::sim::Twist2D fromRos(const geometry_msgs::Twist& t) {
  return harmonic_nav::sim::Twist2D{t.linear.x, t.linear.y, t.angular.z};
}

geometry_msgs::Twist toRos(const harmonic_nav::sim::Twist2D& t) {
  geometry_msgs::Twist m;
  m.linear.x = t.vx;
  m.linear.y = t.vy;
  m.angular.z = t.wz;
  return m;
}

geometry_msgs::PolygonStamped toRos(const harmonic_nav::sim::Footprint& f,
                                    const std::string& frame_id, const ros::Time& stamp) {
  geometry_msgs::PolygonStamped m;
  m.header.frame_id = frame_id;
  m.header.stamp = stamp;
  auto add = [&m](double x, double y) {
    geometry_msgs::Point32 p;
    p.x = static_cast<float>(x);
    p.y = static_cast<float>(y);
    p.z = 0.0f;
    m.polygon.points.push_back(p);
  };
  if (f.isPolygon()) {
    for (const auto& p : f.polygon) add(p.x, p.y);
  } else {
    constexpr int kSides = 32;
    for (int i = 0; i < kSides; ++i) {
      const double a = 2.0 * M_PI * i / kSides;
      add(f.radius * std::cos(a), f.radius * std::sin(a));
    }
  }
  return m;
}

sensor_msgs::LaserScan toRos(const harmonic_nav::sim::ScanResult& scan,
                             const harmonic_nav::sim::LaserOptions& options,
                             const std::string& frame_id, const ros::Time& stamp,
                             double scan_time) {
  sensor_msgs::LaserScan m;
  m.header.frame_id = frame_id;
  m.header.stamp = stamp;
  m.angle_min = static_cast<float>(options.angle_min);
  m.angle_max = static_cast<float>(options.angle_max);
  m.angle_increment = static_cast<float>(options.angleIncrement());
  m.time_increment = 0.0f;  // all beams at once
  m.scan_time = static_cast<float>(scan_time);
  m.range_min = static_cast<float>(options.range_min);
  m.range_max = static_cast<float>(options.range_max);
  m.ranges = scan.ranges;
  return m;
}

void scanPoints(const sensor_msgs::LaserScan& scan, const Pose2D& laser,
                std::vector<Pose2D>& hits, std::vector<Pose2D>& misses) {
  hits.clear();
  misses.clear();
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    double r = scan.ranges[i];
    if (std::isnan(r) || r < scan.range_min) continue;
    const bool miss = r >= scan.range_max;  // +inf included
    if (miss) r = scan.range_max;
    if (!std::isfinite(r) || !(r > 0.0)) continue;
    const double a = scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    const Pose2D beam{r * std::cos(a), r * std::sin(a), 0.0};
    (miss ? misses : hits).push_back(harmonic_nav::sim::compose(laser, beam));
  }
}

}  // namespace harmonic_nav_ros
