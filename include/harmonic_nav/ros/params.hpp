// ROS parameters into the core's options structs; every node's readParams is defined in
// src/ros/params.cpp (the nodes' own structs declare theirs beside them). Each member's default is
// the struct's own: a parameter that is not set leaves the member as it is, so every default is
// written once (in the core header). After reading, the struct's validate() names a bad field.
#pragma once

#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <boost/any.hpp>
#include <ros/node_handle.h>

#include "harmonic_nav/core/grid.hpp"
#include "harmonic_nav/core/sim/footprint.hpp"
#include "harmonic_nav/core/sim/kinematics.hpp"
#include "harmonic_nav/core/sim/raycast.hpp"
#include "harmonic_nav/core/sim/sim_base.hpp"
#include "harmonic_nav/core/swarm/simulator.hpp"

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
/// Every readParam() above records the parameter's effective value (the one set, or the
/// default kept) for logEffectiveParams(); readers of other kinds call this themselves.
void recordParam(const ros::NodeHandle& nh, const std::string& name, const std::string& value,
                 bool set);
/// Other types (lists, maps): roscpp's param(), the default kept when unset.
template <class T>
void readParam(const ros::NodeHandle& nh, const std::string& name, T& value) {
  const bool set = nh.hasParam(name);
  nh.param(name, value, value);
  recordParam(nh, name, set ? "(set)" : "(default)", set);
}

/// The parameters read since the last call, as one line "name=value ..." (names relative to the
/// node's private namespace, `*` after a value that was set rather than defaulted); clears them.
std::string takeEffectiveParams();
/// ROS_INFO of takeEffectiveParams(): each node logs its effective parameters once at start.
void logEffectiveParams(const std::string& node);

/// Refuses a value that a dynamic_reconfigure .cfg range would clamp: the server's
/// updateConfig() clamps to [min, max] silently, so check the values read from the parameters
/// first. Throws std::invalid_argument naming the parameter, the range and the value.
template <class Config>
void checkConfigRange(const ros::NodeHandle& nh, const Config& c, const std::string& cfg_file) {
  const Config& lo = Config::__getMin__();
  const Config& hi = Config::__getMax__();
  for (const auto& d : Config::__getParamDescriptions__()) {
    boost::any v, a, b;
    d->getValue(c, v);
    d->getValue(lo, a);
    d->getValue(hi, b);
    std::ostringstream msg;
    if (d->type == "double") {
      const double x = boost::any_cast<double>(v), l = boost::any_cast<double>(a),
                   h = boost::any_cast<double>(b);
      if (x >= l && x <= h) continue;
      msg << x << " is outside [" << l << ", " << h << "]";
    } else if (d->type == "int") {
      const int x = boost::any_cast<int>(v), l = boost::any_cast<int>(a),
                h = boost::any_cast<int>(b);
      if (x >= l && x <= h) continue;
      msg << x << " is outside [" << l << ", " << h << "]";
    } else {
      continue;  // bool, str: no range
    }
    throw std::invalid_argument("parameter " + nh.resolveName(d->name) + ": " + msg.str() +
                                ", the range of " + cfg_file +
                                " (dynamic_reconfigure would clamp it)");
  }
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
/// In ~drift: linear_scale_error, angular_scale_error, angular_bias, linear_noise, angular_noise,
/// seed.
void readParams(const ros::NodeHandle& nh, harmonic_nav::sim::DriftOptions& o);
/// All of SimBaseOptions (kinematics, footprint, collision, ~scan/..., ~drift/..., laser_x,
/// laser_y, laser_yaw, cmd_timeout, relocalization_period, latch_collision, outside_is_obstacle),
/// then validate() (throws std::invalid_argument naming the field).
void readParams(const ros::NodeHandle& nh, harmonic_nav::sim::SimBaseOptions& o);

/// In ~random_obstacles: count, radius, speed, clearance, seed; in ~obstacle_motion: patience,
/// robot_gap, seed (default: random_obstacles/seed); then validate() of each.
void readParams(const ros::NodeHandle& nh, harmonic_nav::sim::RandomObstacleOptions& r,
                harmonic_nav::sim::ObstacleMotionOptions& m);

/// Parses costmap_2d's footprint string "[[x, y], [x, y], ...]"; throws std::invalid_argument.
std::vector<harmonic_nav::sim::Point2D> parseFootprintString(const std::string& s);

/// Seed 003's swarm controller (swarm_robot, and swarm_sim for its robots): `spacing`,
/// `partition`, `escape`, `unification`; the speeds scale with the spacing, as harmonic_nav_swarm's
/// --spacing does. Then SwarmOptions::validate().
void readParams(const ros::NodeHandle& nh, harmonic_nav::swarm::SwarmOptions& o);

/// swarm_sim's own parameters (the rest of the run is SimOptions).
struct SwarmSimParams {
  std::string scenario = "fig11";  ///< fig11 | fig13 (harmonic_nav::swarm::scenarioByName)
  int robots = 8;                  ///< N, 1 .. 16 (the launch file's namespaces)
  double real_time_factor = 1.0;   ///< 1: real time; 0: as fast as the robots answer
};
/// `scenario`, `robots`, `seed`, `time_limit`, `goal_sensing`, `real_time_factor` and the
/// controller's (readParams(SwarmOptions)); validates both.
void readParams(const ros::NodeHandle& nh, SwarmSimParams& p, harmonic_nav::swarm::SimOptions& so);

}  // namespace harmonic_nav_ros
