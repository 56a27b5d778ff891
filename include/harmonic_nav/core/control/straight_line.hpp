// A TRIVIAL straight-line goal follower: turn toward the goal, drive straight at it, turn to the
// goal heading. It knows nothing of obstacles. It exists so that the move_base action interface
// can be exercised end to end before the potential-field planners are wired in; it is not a
// planner. ROS-free.
#pragma once

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "harmonic_nav/core/grid.hpp"
#include "harmonic_nav/core/kinematics.hpp"

namespace harmonic_nav {
namespace control {

struct StraightLineOptions {
  double xy_goal_tolerance = 0.1;    ///< [m] position reached within this distance, > 0
  double yaw_goal_tolerance = 0.1;   ///< [rad] heading reached within this error, > 0
  double max_vel_x = 0.3;            ///< [m/s] driving speed, > 0
  double max_vel_theta = 1.0;        ///< [rad/s] turning speed, > 0
  double min_vel_theta = 0.2;        ///< [rad/s] slowest turn in place (so it does not stall), >= 0
  double heading_gain = 2.0;         ///< [1/s] turn rate per radian of heading error, > 0
  double distance_gain = 1.0;        ///< [1/s] speed per metre of remaining distance, > 0
  double turn_in_place_angle = 0.4;  ///< [rad] heading errors above this turn in place first, > 0

  /// Throws std::invalid_argument naming the bad field.
  void validate() const {
    auto pos = [](double v, const char* name) {
      if (!(v > 0.0) || !std::isfinite(v))
        throw std::invalid_argument(std::string("StraightLineOptions.") + name +
                                    " must be finite and > 0 (got " + std::to_string(v) + ")");
    };
    pos(xy_goal_tolerance, "xy_goal_tolerance");
    pos(yaw_goal_tolerance, "yaw_goal_tolerance");
    pos(max_vel_x, "max_vel_x");
    pos(max_vel_theta, "max_vel_theta");
    pos(heading_gain, "heading_gain");
    pos(distance_gain, "distance_gain");
    pos(turn_in_place_angle, "turn_in_place_angle");
    if (!(min_vel_theta >= 0.0) || !(min_vel_theta <= max_vel_theta))
      throw std::invalid_argument(
          "StraightLineOptions.min_vel_theta must be in [0, max_vel_theta] (got " +
          std::to_string(min_vel_theta) + ")");
  }
};

enum class FollowStatus {
  kTurningToGoal,     ///< turning in place toward the goal position
  kDriving,           ///< driving at the goal position
  kTurningToHeading,  ///< at the position, turning to the goal heading
  kReached,           ///< within both tolerances: the command is zero
};
inline const char* toString(FollowStatus s) {
  switch (s) {
    case FollowStatus::kTurningToGoal: return "turning_to_goal";
    case FollowStatus::kDriving: return "driving";
    case FollowStatus::kTurningToHeading: return "turning_to_heading";
    case FollowStatus::kReached: return "reached";
  }
  return "?";
}

struct FollowCommand {
  FollowStatus status = FollowStatus::kTurningToGoal;
  Twist2D cmd;
  double distance = 0.0;       ///< [m] to the goal position
  double heading_error = 0.0;  ///< [rad] to the goal heading
};

/// Stateful: once the position is reached it only turns (no re-approach from small drifts)
/// until reset() or a new goal.
class StraightLineFollower {
 public:
  explicit StraightLineFollower(const StraightLineOptions& o = StraightLineOptions()) : o_(o) {
    o_.validate();
  }

  void setGoal(const Pose2D& goal) {
    goal_ = goal;
    at_position_ = false;
  }
  const Pose2D& goal() const { return goal_; }
  const StraightLineOptions& options() const { return o_; }
  /// New options (validated first; the goal and its progress are kept).
  void setOptions(const StraightLineOptions& o) {
    o.validate();
    o_ = o;
  }

  FollowCommand update(const Pose2D& pose) {
    FollowCommand c;
    const double dx = goal_.x - pose.x, dy = goal_.y - pose.y;
    c.distance = std::hypot(dx, dy);
    c.heading_error = wrapAngle(goal_.yaw - pose.yaw);
    if (c.distance <= o_.xy_goal_tolerance) at_position_ = true;
    if (at_position_) {
      if (std::abs(c.heading_error) <= o_.yaw_goal_tolerance) {
        c.status = FollowStatus::kReached;
        return c;
      }
      c.status = FollowStatus::kTurningToHeading;
      c.cmd.wz = turn(c.heading_error);
      return c;
    }
    const double e = wrapAngle(std::atan2(dy, dx) - pose.yaw);
    if (std::abs(e) > o_.turn_in_place_angle) {
      c.status = FollowStatus::kTurningToGoal;
      c.cmd.wz = turn(e);
      return c;
    }
    c.status = FollowStatus::kDriving;
    c.cmd.vx = std::min(o_.max_vel_x, o_.distance_gain * c.distance) * std::cos(e);
    c.cmd.wz = std::clamp(o_.heading_gain * e, -o_.max_vel_theta, o_.max_vel_theta);
    return c;
  }

 private:
  double turn(double e) const {
    double w = std::clamp(o_.heading_gain * e, -o_.max_vel_theta, o_.max_vel_theta);
    if (std::abs(w) < o_.min_vel_theta) w = std::copysign(o_.min_vel_theta, e);
    return w;
  }

  StraightLineOptions o_;
  Pose2D goal_;
  bool at_position_ = false;
};

}  // namespace control
}  // namespace harmonic_nav
