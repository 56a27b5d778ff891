// Conversions between the core's types and ROS messages (the cartographer_ros ToRos/FromRos
// style). Nothing here computes: a node converts, calls the core, converts back.
#pragma once

#include <string>
#include <vector>

#include <geometry_msgs/Pose.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Quaternion.h>
#include <geometry_msgs/Transform.h>
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/Twist.h>
#include <geometry_msgs/PolygonStamped.h>
#include <nav_msgs/MapMetaData.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <ros/time.h>
#include <sensor_msgs/LaserScan.h>

#include "harmonic_nav/core/grid.hpp"
#include "harmonic_nav/core/sim/footprint.hpp"
#include "harmonic_nav/core/sim/kinematics.hpp"
#include "harmonic_nav/core/sim/raycast.hpp"

namespace harmonic_nav_ros {

using harmonic_nav::GridInfo;
using harmonic_nav::OccupancyGrid;
using harmonic_nav::Pose2D;

// ---- orientation ------------------------------------------------------------------------------
/// A rotation about z by `yaw` [rad].
geometry_msgs::Quaternion yawToQuaternion(double yaw);
/// The heading of a quaternion (rotation about z after projecting out roll and pitch, as
/// tf2::getYaw does). A zero quaternion reads as 0.
double quaternionToYaw(const geometry_msgs::Quaternion& q);

// ---- poses ------------------------------------------------------------------------------------
geometry_msgs::Pose toRos(const Pose2D& p);
Pose2D fromRos(const geometry_msgs::Pose& p);
geometry_msgs::PoseStamped toRosStamped(const Pose2D& p, const std::string& frame_id,
                                        const ros::Time& stamp);
geometry_msgs::Transform toRosTransform(const Pose2D& p);
Pose2D fromRos(const geometry_msgs::Transform& t);
geometry_msgs::TransformStamped toRosTransformStamped(const Pose2D& p, const std::string& parent,
                                                      const std::string& child,
                                                      const ros::Time& stamp);

// ---- grids ------------------------------------------------------------------------------------
nav_msgs::MapMetaData toRos(const GridInfo& info, const ros::Time& map_load_time = ros::Time());
/// Throws std::invalid_argument when the metadata is not a valid GridInfo.
GridInfo fromRos(const nav_msgs::MapMetaData& meta);
/// Same cell order (row-major, row 0 at the bottom) and values (-1, 0..100).
nav_msgs::OccupancyGrid toRos(const OccupancyGrid& grid, const std::string& frame_id,
                              const ros::Time& stamp);
/// Throws std::invalid_argument when data.size() != width * height or the metadata is bad.
OccupancyGrid fromRos(const nav_msgs::OccupancyGrid& msg);

// ---- paths ------------------------------------------------------------------------------------
nav_msgs::Path toRos(const std::vector<Pose2D>& path, const std::string& frame_id,
                     const ros::Time& stamp);
std::vector<Pose2D> fromRos(const nav_msgs::Path& path);

// ---- velocities, footprints, scans ------------------------------------------------------------
/// linear.x, linear.y, angular.z; the other components are dropped.
harmonic_nav::sim::Twist2D fromRos(const geometry_msgs::Twist& t);
geometry_msgs::Twist toRos(const harmonic_nav::sim::Twist2D& t);
/// The footprint's outline in its own frame (a 32-gon for a disc), for rviz.
geometry_msgs::PolygonStamped toRos(const harmonic_nav::sim::Footprint& f,
                                    const std::string& frame_id, const ros::Time& stamp);
sensor_msgs::LaserScan toRos(const harmonic_nav::sim::ScanResult& scan,
                             const harmonic_nav::sim::LaserOptions& options,
                             const std::string& frame_id, const ros::Time& stamp,
                             double scan_time = 0.0);
/// A scan's beams in the map frame, the laser at `laser` (map frame): the returns into `hits`,
/// the ends of the beams without one (+inf or >= range_max, put at range_max) into `misses`;
/// NaN and readings under range_min say nothing and are dropped. Both vectors are replaced.
void scanPoints(const sensor_msgs::LaserScan& scan, const Pose2D& laser,
                std::vector<Pose2D>& hits, std::vector<Pose2D>& misses);

}  // namespace harmonic_nav_ros
