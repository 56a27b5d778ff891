#include "harmonic_nav/ros/params.hpp"

#include "harmonic_nav/ros/global_planner_node.hpp"
#include "harmonic_nav/ros/local_planner_node.hpp"
#include "harmonic_nav/ros/move_base_server.hpp"
#include "harmonic_nav/ros/sim_base_node.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include <XmlRpcValue.h>
#include <ros/console.h>
#include <ros/this_node.h>

namespace harmonic_nav_ros {

using namespace harmonic_nav::sim;

namespace {

const char* typeName(const XmlRpc::XmlRpcValue& v) {
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean: return "a bool";
    case XmlRpc::XmlRpcValue::TypeInt: return "an int";
    case XmlRpc::XmlRpcValue::TypeDouble: return "a double";
    case XmlRpc::XmlRpcValue::TypeString: return "a string";
    case XmlRpc::XmlRpcValue::TypeArray: return "a list";
    case XmlRpc::XmlRpcValue::TypeStruct: return "a dictionary";
    default: return "of another type";
  }
}

[[noreturn]] void wrongType(const ros::NodeHandle& nh, const std::string& name, const char* wanted,
                            XmlRpc::XmlRpcValue& v) {
  throw std::invalid_argument("parameter " + nh.resolveName(name) + " must be " + wanted +
                              " (got " + typeName(v) + ": " + v.toXml() + ")");
}

/// The parameter's value, or false when it is not set.
bool lookup(const ros::NodeHandle& nh, const std::string& name, XmlRpc::XmlRpcValue& v) {
  return nh.getParam(name, v) && v.valid();
}

long long integerParam(const ros::NodeHandle& nh, const std::string& name, XmlRpc::XmlRpcValue& v) {
  if (v.getType() == XmlRpc::XmlRpcValue::TypeInt) return static_cast<int>(v);
  if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble) {
    const double d = static_cast<double>(v);
    if (std::isfinite(d) && d == std::floor(d) && std::fabs(d) <= 2147483647.0)
      return static_cast<long long>(d);
  }
  wrongType(nh, name, "an integer", v);
}

std::mutex g_effective_mutex;
std::vector<std::pair<std::string, std::string>> g_effective;  // name, value (in read order)

template <class T>
std::string show(const T& v) {
  std::ostringstream s;
  s << v;
  return s.str();
}
std::string show(bool v) { return v ? "true" : "false"; }
std::string show(const std::string& v) { return "'" + v + "'"; }

template <class T>
void record(const ros::NodeHandle& nh, const std::string& name, const T& value, bool set) {
  recordParam(nh, name, show(value), set);
}

}  // namespace

void recordParam(const ros::NodeHandle& nh, const std::string& name, const std::string& value,
                 bool set) {
  std::string key = nh.resolveName(name);
  const std::string own = ros::this_node::getName() + "/";
  if (key.compare(0, own.size(), own) == 0) key = key.substr(own.size());
  std::lock_guard<std::mutex> lock(g_effective_mutex);
  for (auto& kv : g_effective) {
    if (kv.first == key) {  // read twice (e.g. by two option structs): the last value counts
      kv.second = value + (set ? "*" : "");
      return;
    }
  }
  g_effective.emplace_back(key, value + (set ? "*" : ""));
}

std::string takeEffectiveParams() {
  std::lock_guard<std::mutex> lock(g_effective_mutex);
  std::string line;
  for (const auto& kv : g_effective) line += (line.empty() ? "" : " ") + kv.first + "=" + kv.second;
  g_effective.clear();
  return line;
}

void logEffectiveParams(const std::string& node) {
  ROS_INFO_STREAM(node << ": effective parameters (* = set, others the default): "
                       << takeEffectiveParams());
}

void readParam(const ros::NodeHandle& nh, const std::string& name, double& value) {
  XmlRpc::XmlRpcValue v;
  const bool set = lookup(nh, name, v);
  if (set) {
    if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble) value = static_cast<double>(v);
    else if (v.getType() == XmlRpc::XmlRpcValue::TypeInt) value = static_cast<int>(v);
    else wrongType(nh, name, "a number", v);
  }
  record(nh, name, value, set);
}

void readParam(const ros::NodeHandle& nh, const std::string& name, int& value) {
  XmlRpc::XmlRpcValue v;
  const bool set = lookup(nh, name, v);
  if (set) value = static_cast<int>(integerParam(nh, name, v));
  record(nh, name, value, set);
}

void readParam(const ros::NodeHandle& nh, const std::string& name, std::uint32_t& value) {
  XmlRpc::XmlRpcValue v;
  const bool set = lookup(nh, name, v);
  if (set) {
    const long long i = integerParam(nh, name, v);
    if (i < 0)
      throw std::invalid_argument("parameter " + nh.resolveName(name) + " must be >= 0 (got " +
                                  std::to_string(i) + ")");
    value = static_cast<std::uint32_t>(i);
  }
  record(nh, name, value, set);
}

void readParam(const ros::NodeHandle& nh, const std::string& name, bool& value) {
  XmlRpc::XmlRpcValue v;
  const bool set = lookup(nh, name, v);
  if (set) {
    if (v.getType() != XmlRpc::XmlRpcValue::TypeBoolean)
      wrongType(nh, name, "a bool (true or false)", v);
    value = static_cast<bool>(v);
  }
  record(nh, name, value, set);
}

void readParam(const ros::NodeHandle& nh, const std::string& name, std::string& value) {
  XmlRpc::XmlRpcValue v;
  const bool set = lookup(nh, name, v);
  if (set) {
    if (v.getType() != XmlRpc::XmlRpcValue::TypeString) wrongType(nh, name, "a string", v);
    value = static_cast<std::string>(v);
  }
  record(nh, name, value, set);
}

void readParams(const ros::NodeHandle& nh, KinematicsOptions& o) {
  std::string drive = toString(o.model);
  readParam(nh, "drive", drive);
  o.model = driveModelFromString(drive);
  readParam(nh, "max_vel_x", o.max_vel_x);
  readParam(nh, "min_vel_x", o.min_vel_x);
  readParam(nh, "max_vel_y", o.max_vel_y);
  readParam(nh, "max_vel_theta", o.max_vel_theta);
  readParam(nh, "acc_lim_x", o.acc_lim_x);
  readParam(nh, "acc_lim_y", o.acc_lim_y);
  readParam(nh, "acc_lim_theta", o.acc_lim_theta);
}

namespace {
double numberAt(XmlRpc::XmlRpcValue& v, const std::string& where) {
  if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble) return static_cast<double>(v);
  if (v.getType() == XmlRpc::XmlRpcValue::TypeInt) return static_cast<int>(v);
  throw std::invalid_argument(where + " must be a number");
}
}  // namespace

std::vector<Point2D> parseFootprintString(const std::string& s) {
  // Numbers in order, brackets and commas as separators: "[[0.2, 0.1], [-0.2, 0.1], ...]".
  std::vector<double> nums;
  std::size_t i = 0;
  int depth = 0, max_depth = 0;
  while (i < s.size()) {
    const char c = s[i];
    if (c == '[') {
      max_depth = std::max(max_depth, ++depth);
      ++i;
    } else if (c == ']') {
      if (--depth < 0) throw std::invalid_argument("footprint: unbalanced ']' in '" + s + "'");
      ++i;
    } else if (c == ',' || std::isspace(static_cast<unsigned char>(c))) {
      ++i;
    } else {
      std::size_t used = 0;
      double v = 0.0;
      try {
        v = std::stod(s.substr(i), &used);
      } catch (const std::exception&) {
        throw std::invalid_argument("footprint: cannot read a number at '" + s.substr(i) + "'");
      }
      nums.push_back(v);
      i += used;
    }
  }
  if (depth != 0 || max_depth != 2 || nums.size() % 2 != 0)
    throw std::invalid_argument("footprint must look like [[x, y], [x, y], ...] (got '" + s + "')");
  std::vector<Point2D> out;
  for (std::size_t k = 0; k < nums.size(); k += 2) out.push_back(Point2D{nums[k], nums[k + 1]});
  return out;
}

namespace {
std::string showPolygon(const std::vector<Point2D>& p) {
  if (p.empty()) return "[]";
  std::ostringstream s;
  s << "[";
  for (std::size_t i = 0; i < p.size(); ++i)
    s << (i ? ", " : "") << "[" << p[i].x << ", " << p[i].y << "]";
  s << "]";
  return s.str();
}
}  // namespace

void readParams(const ros::NodeHandle& nh, Footprint& f) {
  readParam(nh, "robot_radius", f.radius);
  XmlRpc::XmlRpcValue v;
  if (!nh.getParam("footprint", v)) {
    recordParam(nh, "footprint", showPolygon(f.polygon), false);
    return;
  }
  const std::string where = nh.resolveName("footprint");
  if (v.getType() == XmlRpc::XmlRpcValue::TypeString) {
    f.polygon = parseFootprintString(static_cast<std::string>(v));
  } else if (v.getType() == XmlRpc::XmlRpcValue::TypeArray) {
    f.polygon.clear();
    for (int i = 0; i < v.size(); ++i) {
      XmlRpc::XmlRpcValue& p = v[i];
      if (p.getType() != XmlRpc::XmlRpcValue::TypeArray || p.size() != 2)
        throw std::invalid_argument(where + "[" + std::to_string(i) + "] must be a pair [x, y]");
      f.polygon.push_back(Point2D{numberAt(p[0], where), numberAt(p[1], where)});
    }
  } else {
    throw std::invalid_argument(where + " must be a list [[x, y], ...] or such a string");
  }
  recordParam(nh, "footprint", showPolygon(f.polygon), true);
}

void readParams(const ros::NodeHandle& nh, BlockingOptions& o) {
  readParam(nh, "occupied_threshold", o.occupied_threshold);
  readParam(nh, "unknown_is_obstacle", o.unknown_is_obstacle);
}

void readParams(const ros::NodeHandle& nh, LaserOptions& o) {
  readParam(nh, "angle_min", o.angle_min);
  readParam(nh, "angle_max", o.angle_max);
  readParam(nh, "num_beams", o.num_beams);
  readParam(nh, "range_min", o.range_min);
  readParam(nh, "range_max", o.range_max);
  readParam(nh, "noise_stddev", o.noise_stddev);
}

void readParams(const ros::NodeHandle& nh, DriftOptions& o) {
  readParam(nh, "linear_scale_error", o.linear_scale_error);
  readParam(nh, "angular_scale_error", o.angular_scale_error);
  readParam(nh, "angular_bias", o.angular_bias);
  readParam(nh, "linear_noise", o.linear_noise);
  readParam(nh, "angular_noise", o.angular_noise);
  readParam(nh, "seed", o.seed);
}

void readParams(const ros::NodeHandle& nh, SimBaseOptions& o) {
  readParams(nh, o.kinematics);
  readParams(nh, o.footprint);
  readParams(nh, o.collision.blocking);
  readParam(nh, "outside_is_obstacle", o.collision.outside_is_obstacle);
  o.laser.blocking = o.collision.blocking;
  readParams(ros::NodeHandle(nh, "scan"), o.laser);
  readParams(ros::NodeHandle(nh, "drift"), o.drift);
  readParam(nh, "laser_x", o.laser_pose.x);
  readParam(nh, "laser_y", o.laser_pose.y);
  readParam(nh, "laser_yaw", o.laser_pose.yaw);
  readParam(nh, "cmd_timeout", o.cmd_timeout);
  readParam(nh, "relocalization_period", o.relocalization_period);
  readParam(nh, "latch_collision", o.latch_collision);
  o.validate();
}

// --- The nodes' own options (every node's parameters are read in this file).

void readParams(const ros::NodeHandle& nh, harmonic_nav::navigation::GlobalPlannerOptions& o) {
  std::string planner = harmonic_nav::navigation::toString(o.method);
  readParam(nh, "planner", planner);
  o.method = harmonic_nav::navigation::globalMethodFromString(planner);
  readParam(nh, "default_tolerance", o.default_tolerance);
  readParam(nh, "alpha", o.path_transform.alpha);
  readParam(nh, "influence_distance", o.path_transform.influence_distance);
  o.validate();
}

void readParams(const ros::NodeHandle& nh, harmonic_nav::navigation::HitLayerOptions& o) {
  readParam(nh, "hit_lifetime", o.hit_lifetime);
  readParam(nh, "hit_radius", o.hit_radius);
  readParam(nh, "scan_clearing", o.scan_clearing);
  o.validate();
}

void readParams(const ros::NodeHandle& nh, harmonic_nav::CSpaceOptions& o) {
  readParam(nh, "robot_radius", o.robot_radius);
  readParam(nh, "cspace_tolerance", o.tolerance);
  readParam(nh, "occupied_threshold", o.occupied_threshold);
  std::string unknown = harmonic_nav::toString(o.unknown);
  readParam(nh, "unknown", unknown);
  o.unknown = harmonic_nav::unknownPolicyFromString(unknown);
  o.inflation_radius = o.defaultInflationRadius();  // unless given
  readParam(nh, "inflation_radius", o.inflation_radius);
  readParam(nh, "cost_scaling_factor", o.cost_scaling_factor);
  o.validate();
}

void readParams(const ros::NodeHandle& nh, harmonic_nav::navigation::LocalWindowOptions& o) {
  readParam(nh, "window_size", o.size);
  readParam(nh, "window_resolution", o.resolution);
  readParam(nh, "recentre_margin", o.recentre_margin);
  readParam(nh, "xy_goal_tolerance", o.xy_goal_tolerance);
  readParam(nh, "yaw_goal_tolerance", o.yaw_goal_tolerance);
  readParam(nh, "lookahead", o.lookahead);
  readParam(nh, "progress_distance", o.progress_distance);
  readParam(nh, "progress_timeout", o.progress_timeout);
  readParam(nh, "heading_gain", o.heading_gain);
  readParam(nh, "turn_in_place_angle", o.turn_in_place_angle);
  readParam(nh, "slowdown_distance", o.slowdown_distance);
  readParam(nh, "min_vel_theta", o.min_vel_theta);
  readParam(nh, "hit_lifetime", o.hit_lifetime);
  readParam(nh, "hit_radius", o.hit_radius);
  readParam(nh, "scan_clearing", o.scan_clearing);
  readParams(nh, o.limits);
  std::string method = harmonic_nav::harmonic::toString(o.solver.method);
  readParam(nh, "solver_method", method);
  o.solver.method = harmonic_nav::harmonic::methodFromString(method);
  std::string kernel = harmonic_nav::harmonic::toString(o.solver.kernel);
  readParam(nh, "kernel", kernel);  // uniform | quadtree (docs/harmonic.md "Quadtree kernel")
  o.solver.kernel = harmonic_nav::harmonic::kernelFromString(kernel);
  readParam(nh, "residual_tolerance", o.solver.residual_tolerance);
  std::string law = harmonic_nav::steering::toString(o.steering_law);
  readParam(nh, "steering_law", law);
  try {
    o.steering_law = harmonic_nav::steering::parseLaw(law);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("parameter " + nh.resolveName("steering_law") + ": " + e.what());
  }
  readParam(nh, "newton_delta", o.newton.delta);
  readParam(nh, "approach", o.approach);
  readParam(nh, "turning_radius", o.turning_radius);
  readParam(nh, "sensor_range", o.sensor_range);
  readParam(nh, "approach_clearance", o.approach_clearance);
  readParam(nh, "cone_margin", o.cone_margin);
  readParam(nh, "approach_retries", o.approach_retries);
  std::string bias = harmonic_nav::steering::toString(o.bias);
  readParam(nh, "bias", bias);
  try {
    o.bias = harmonic_nav::steering::parsePreposition(bias);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("parameter " + nh.resolveName("bias") + ": " + e.what());
  }
  o.validate();
}

void readParams(const ros::NodeHandle& nh, HarmonicControllerOptions& o) {
  readParam(nh, "solve_budget_ms", o.solve_budget_ms);
  readParam(nh, "visualization_rate", o.visualization_rate);
  readParam(nh, "gradient_spacing", o.gradient_spacing);
  readParam(nh, "use_scan", o.use_scan);
  readParam(nh, "use_global_plan", o.use_global_plan);
  readParam(nh, "global_frame", o.global_frame);
  readParam(nh, "costmap_publish_frequency", o.costmap_publish_frequency);
  readParam(nh, "global_costmap/always_send_full_costmap", o.global_always_send_full_costmap);
  readParam(nh, "local_costmap/always_send_full_costmap", o.local_always_send_full_costmap);
  readParam(nh, "recovery_rotation_speed", o.recovery_rotation_speed);
  o.validate();
}

void readParams(const ros::NodeHandle& nh, harmonic_nav::navigation::RecoveryOptions& o,
                double robot_radius) {
  namespace hn = harmonic_nav::navigation;
  readParam(nh, "recovery_behavior_enabled", o.enabled);
  bool rotation = true;
  readParam(nh, "clearing_rotation_allowed", rotation);
  double conservative = 3.0;  // move_base's conservative_reset_dist
  readParam(nh, "conservative_reset_dist", conservative);
  readParam(nh, "planner_patience", o.planner_patience);
  readParam(nh, "controller_patience", o.controller_patience);
  readParam(nh, "max_planning_retries", o.max_planning_retries);
  readParam(nh, "oscillation_timeout", o.oscillation_timeout);
  readParam(nh, "oscillation_distance", o.oscillation_distance);
  // move_base's aggressive reset: 4 x the circumscribed radius (the robot's, a disc here).
  o.behaviors = hn::defaultRecoveryBehaviors(conservative, 4.0 * robot_radius, rotation);
  XmlRpc::XmlRpcValue list;
  if (nh.getParam("recovery_behaviors", list)) {
    const std::string where = nh.resolveName("recovery_behaviors");
    if (list.getType() != XmlRpc::XmlRpcValue::TypeArray)
      throw std::invalid_argument("parameter " + where +
                                  " must be a list of {name: ..., type: ...} (got " +
                                  typeName(list) + ")");
    std::vector<hn::RecoveryBehavior> behaviors;
    std::string shown;
    for (int i = 0; i < list.size(); ++i) {
      XmlRpc::XmlRpcValue& e = list[i];
      if (e.getType() != XmlRpc::XmlRpcValue::TypeStruct || !e.hasMember("name") ||
          !e.hasMember("type") || e["name"].getType() != XmlRpc::XmlRpcValue::TypeString ||
          e["type"].getType() != XmlRpc::XmlRpcValue::TypeString)
        throw std::invalid_argument("parameter " + where + "[" + std::to_string(i) +
                                    "] must be {name: NAME, type: TYPE} with two strings (got " +
                                    e.toXml() + ")");
      hn::RecoveryBehavior b;
      b.name = static_cast<std::string>(e["name"]);
      const std::string type = static_cast<std::string>(e["type"]);
      if (type == "clear_costmap_recovery/ClearCostmapRecovery") {
        b.kind = hn::RecoveryKind::kClearCostmap;
        b.reset_distance = 3.0;  // ClearCostmapRecovery's default
        readParam(ros::NodeHandle(nh, b.name), "reset_distance", b.reset_distance);
      } else if (type == "rotate_recovery/RotateRecovery") {
        b.kind = hn::RecoveryKind::kRotate;
      } else {
        ROS_WARN_STREAM(
            "parameter "
            << where << "[" << i << "]: recovery behaviour type '" << type
            << "' is not one harmonic_nav runs (clear_costmap_recovery/ClearCostmapRecovery, "
               "rotate_recovery/RotateRecovery): '"
            << b.name << "' skipped");
        continue;
      }
      shown += (shown.empty() ? "" : ",") + b.name;
      behaviors.push_back(b);
    }
    o.behaviors = behaviors;
    recordParam(nh, "recovery_behaviors", "[" + shown + "]", true);
  } else {
    std::string shown;
    for (const auto& b : o.behaviors) shown += (shown.empty() ? "" : ",") + b.name;
    recordParam(nh, "recovery_behaviors", "[" + shown + "]", false);
  }
  o.validate();
}

std::vector<std::string> warnIgnoredMoveBaseParams(const ros::NodeHandle& nh) {
  // move_base's parameters without a counterpart here, and why (docs/ros.md, "move_base's
  // interface").
  static const std::pair<const char*, const char*> kIgnored[] = {
      {"shutdown_costmaps",
       "the costmaps are views of the local window's C-space and hits, nothing to shut down"},
      {"allow_unknown",
       "unknown cells follow the C-space's `unknown` parameter (free | obstacle | unknown)"},
      {"planner_frequency",
       "the window replans its path when laser hits block it or free a shorter one; periodic "
       "replanning is "
       "global_planner's ~planner_frequency"},
      {"base_global_planner",
       "the global path is the window's Dijkstra on the C-space with the laser hits"},
      {"base_local_planner", "the local planner is the harmonic window"},
      {"make_plan_clear_costmap", "make_plan plans on the C-space with the hits as they are"},
      {"make_plan_add_unreachable_goal",
       "make_plan returns the plan to the goal used (within the tolerance)"},
      {"restore_defaults",
       "dynamic_reconfigure of cfg/LocalPlanner.cfg has its own defaults (the parameters read)"},
  };
  std::vector<std::string> names;
  for (const auto& p : kIgnored) {
    if (!nh.hasParam(p.first)) continue;
    names.push_back(p.first);
    recordParam(nh, p.first, "(ignored)", true);
    ROS_WARN_STREAM("parameter " << nh.resolveName(p.first)
                                 << " is move_base's and is accepted but ignored: " << p.second);
  }
  return names;
}

void readParams(const ros::NodeHandle& nh, harmonic_nav::control::StraightLineOptions& o) {
  readParam(nh, "xy_goal_tolerance", o.xy_goal_tolerance);
  readParam(nh, "yaw_goal_tolerance", o.yaw_goal_tolerance);
  readParam(nh, "max_vel_x", o.max_vel_x);
  readParam(nh, "max_vel_theta", o.max_vel_theta);
  readParam(nh, "min_vel_theta", o.min_vel_theta);
  readParam(nh, "heading_gain", o.heading_gain);
  readParam(nh, "distance_gain", o.distance_gain);
  readParam(nh, "turn_in_place_angle", o.turn_in_place_angle);
  o.validate();
}

void readParams(const ros::NodeHandle& nh, MoveBaseServerOptions& o) {
  readParam(nh, "global_frame", o.global_frame);
  readParam(nh, "robot_base_frame", o.robot_base_frame);
  readParam(nh, "controller_frequency", o.controller_frequency);
  readParam(nh, "transform_tolerance", o.transform_tolerance);
  readParam(nh, "pose_timeout", o.pose_timeout);
  readParam(nh, "goal_timeout", o.goal_timeout);
  readParam(nh, "diagnostics_period", o.diagnostics_period);
  o.validate();
}

void readParams(const ros::NodeHandle& nh, SimBaseNodeOptions& n) {
  readParam(nh, "rate", n.rate);
  readParam(nh, "scan_rate", n.scan_rate);
  readParam(nh, "map_frame", n.map_frame);
  readParam(nh, "odom_frame", n.odom_frame);
  readParam(nh, "base_frame", n.base_frame);
  readParam(nh, "laser_frame", n.laser_frame);
  readParam(nh, "tf_prefix", n.tf_prefix);
  readParam(nh, "publish_map_to_odom", n.publish_map_to_odom);
  readParam(nh, "initial_pose_x", n.initial_pose.x);
  readParam(nh, "initial_pose_y", n.initial_pose.y);
  readParam(nh, "initial_pose_a", n.initial_pose.yaw);
  readParam(nh, "obstacle_marker_rate", n.obstacle_marker_rate);
  n.validate();
}

void readParams(const ros::NodeHandle& nh, RandomObstacleOptions& r, ObstacleMotionOptions& m) {
  {
    const ros::NodeHandle p(nh, "random_obstacles");
    readParam(p, "count", r.count);
    readParam(p, "radius", r.radius);
    readParam(p, "speed", r.speed);
    readParam(p, "clearance", r.clearance);
    readParam(p, "seed", r.seed);
    r.validate();
  }
  m.seed = r.seed;  // unless obstacle_motion/seed says otherwise
  {
    const ros::NodeHandle p(nh, "obstacle_motion");
    readParam(p, "patience", m.patience);
    readParam(p, "robot_gap", m.robot_gap);
    readParam(p, "seed", m.seed);
    m.validate();
  }
}

void readParams(const ros::NodeHandle& nh, harmonic_nav::swarm::SwarmOptions& o) {
  readParam(nh, "spacing", o.spacing);
  readParam(nh, "partition", o.partition);
  readParam(nh, "escape", o.escape);
  readParam(nh, "unification", o.unification);
  o.travel_speed *= o.spacing;  // speeds scale with the spacing (harmonic_nav_swarm --spacing)
  o.max_speed *= o.spacing;
  o.validate();
}

void readParams(const ros::NodeHandle& nh, SwarmSimParams& p, harmonic_nav::swarm::SimOptions& so) {
  readParam(nh, "scenario", p.scenario);
  readParam(nh, "robots", p.robots);
  readParam(nh, "seed", so.seed);
  readParam(nh, "time_limit", so.time_limit);
  readParam(nh, "goal_sensing", so.goal_sensing);
  readParam(nh, "real_time_factor", p.real_time_factor);
  if (p.robots < 1 || p.robots > 16)
    throw std::invalid_argument("parameter " + nh.resolveName("robots") +
                                " must be in 1 .. 16 (got " + std::to_string(p.robots) + ")");
  if (!(p.real_time_factor >= 0.0) || !std::isfinite(p.real_time_factor))
    throw std::invalid_argument("parameter " + nh.resolveName("real_time_factor") +
                                " must be >= 0 (got " + std::to_string(p.real_time_factor) + ")");
  readParams(nh, so.robot);
  so.robots = p.robots;
}

}  // namespace harmonic_nav_ros
