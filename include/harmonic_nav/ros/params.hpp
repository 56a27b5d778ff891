// ROS parameters into the core's options structs. Each member's default is the struct's own:
// a parameter that is not set leaves the member as it is, so every default is written once
// (in the core header). After reading, the struct's validate() names a bad field.
#pragma once

#include <cstdint>
#include <string>

#include <ros/node_handle.h>

#include "harmonic_nav/core/grid.hpp"
#include "harmonic_nav/core/sim/footprint.hpp"
#include "harmonic_nav/core/sim/kinematics.hpp"
#include "harmonic_nav/core/sim/raycast.hpp"
#include "harmonic_nav/core/sim/sim_base.hpp"

namespace harmonic_nav_ros {

/// Reads `name` into `value` when the parameter exists; `value` is the default otherwise.
/// A parameter that exists with the wrong type throws std::invalid_argument naming the resolved
/// parameter, the type wanted and the value found (roscpp's param() would keep the default
/// silently). Conversions that lose nothing are accepted: an int for a double, a double with an
/// integral value (271.0) for an int; a double 2.5 for an int, a string for a number, or a number
/// for a bool are refused.
void readParam(const ros::NodeHandle& nh, const std::string& name, double& value);
void readParam(const ros::NodeHandle& nh, const std::string& name, int& value);
void readParam(const ros::NodeHandle& nh, const std::string& name, std::uint32_t& value);
void readParam(const ros::NodeHandle& nh, const std::string& name, bool& value);
void readParam(const ros::NodeHandle& nh, const std::string& name, std::string& value);
/// Other types (lists, maps): roscpp's param(), the default kept when unset.
template <class T>
void readParam(const ros::NodeHandle& nh, const std::string& name, T& value) {
  nh.param(name, value, value);
}

/// max_vel_x, min_vel_x, max_vel_y, max_vel_theta, acc_lim_x, acc_lim_y, acc_lim_theta and
/// `drive` ("differential" or "holonomic").
void readParams(const ros::NodeHandle& nh, harmonic_nav::sim::KinematicsOptions& o);
/// `robot_radius` [m], and `footprint` as costmap_2d takes it: a list [[x, y], ...] or the same
/// as a string "[[x, y], ...]". A footprint given wins over the radius.
void readParams(const ros::NodeHandle& nh, harmonic_nav::sim::Footprint& f);
/// occupied_threshold [0..100], unknown_is_obstacle.
void readParams(const ros::NodeHandle& nh, harmonic_nav::sim::BlockingOptions& o);
/// In the namespace `nh` given (sim_base uses ~scan): angle_min, angle_max, num_beams, range_min,
/// range_max, noise_stddev.
void readParams(const ros::NodeHandle& nh, harmonic_nav::sim::LaserOptions& o);
/// In ~drift: linear_scale_error, angular_scale_error, angular_bias, linear_noise, angular_noise, seed.
void readParams(const ros::NodeHandle& nh, harmonic_nav::sim::DriftOptions& o);
/// All of SimBaseOptions (kinematics, footprint, collision, ~scan/..., ~drift/..., laser_x,
/// laser_y, laser_yaw, cmd_timeout, relocalization_period, latch_collision, outside_is_obstacle),
/// then validate() (throws std::invalid_argument naming the field).
void readParams(const ros::NodeHandle& nh, harmonic_nav::sim::SimBaseOptions& o);

/// Parses costmap_2d's footprint string "[[x, y], [x, y], ...]"; throws std::invalid_argument.
std::vector<harmonic_nav::sim::Point2D> parseFootprintString(const std::string& s);

}  // namespace harmonic_nav_ros
