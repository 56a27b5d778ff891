// A mobile base's velocities and their limits (names as in base_local_planner): the body twist,
// velocity and acceleration limits, and exact integration of a constant twist over a time step
// (the SE(2) exponential). The base layer: the local planner limits its commands with these, and
// the simulator (sim/) moves its base with them.
#pragma once

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "harmonic_nav/core/geometry.hpp"
#include "harmonic_nav/core/grid.hpp"

namespace harmonic_nav {

/// How the base may move.
enum class DriveModel {
  kDifferential,  ///< unicycle: forward speed and turn rate only (body vy is always 0)
  kHolonomic,     ///< forward, sideways and turn independently
};
inline const char* toString(DriveModel m) {
  return m == DriveModel::kDifferential ? "differential" : "holonomic";
}
/// Parses "differential" (also "diff", "unicycle") or "holonomic" (also "omni");
/// throws std::invalid_argument otherwise.
inline DriveModel driveModelFromString(const std::string& s) {
  if (s == "differential" || s == "diff" || s == "unicycle") return DriveModel::kDifferential;
  if (s == "holonomic" || s == "omni") return DriveModel::kHolonomic;
  throw std::invalid_argument("drive model must be 'differential' or 'holonomic' (got '" + s +
                              "')");
}

/// A velocity in the base's own frame: vx forward [m/s], vy to the left [m/s], wz
/// counter-clockwise [rad/s].
struct Twist2D {
  double vx = 0.0;
  double vy = 0.0;
  double wz = 0.0;
};

/// Velocity and acceleration limits (names as in base_local_planner / dwa_local_planner).
struct KinematicsOptions {
  DriveModel model = DriveModel::kDifferential;
  double max_vel_x = 0.5;        ///< [m/s] largest forward speed, >= 0
  double min_vel_x = -0.2;       ///< [m/s] largest reverse speed (negative or 0), <= max_vel_x
  double max_vel_y = 0.5;        ///< [m/s] largest sideways speed (holonomic only), >= 0
  double max_vel_theta = 1.5;    ///< [rad/s] largest turn rate, >= 0
  double acc_lim_x = 1.0;        ///< [m/s^2] forward acceleration limit, > 0
  double acc_lim_y = 1.0;        ///< [m/s^2] sideways acceleration limit, > 0
  double acc_lim_theta = 3.0;    ///< [rad/s^2] angular acceleration limit, > 0

  /// Throws std::invalid_argument naming the bad field.
  void validate() const {
    auto finite = [](double v, const char* name) {
      if (!std::isfinite(v))
        throw std::invalid_argument(std::string("KinematicsOptions.") + name + " must be finite");
    };
    finite(max_vel_x, "max_vel_x");
    finite(min_vel_x, "min_vel_x");
    finite(max_vel_y, "max_vel_y");
    finite(max_vel_theta, "max_vel_theta");
    finite(acc_lim_x, "acc_lim_x");
    finite(acc_lim_y, "acc_lim_y");
    finite(acc_lim_theta, "acc_lim_theta");
    if (max_vel_x < 0.0)
      throw std::invalid_argument("KinematicsOptions.max_vel_x must be >= 0 (got " +
                                  std::to_string(max_vel_x) + ")");
    if (min_vel_x > 0.0 || min_vel_x > max_vel_x)
      throw std::invalid_argument(
          "KinematicsOptions.min_vel_x must be <= 0 and <= max_vel_x (got " +
          std::to_string(min_vel_x) + ")");
    if (max_vel_y < 0.0)
      throw std::invalid_argument("KinematicsOptions.max_vel_y must be >= 0 (got " +
                                  std::to_string(max_vel_y) + ")");
    if (max_vel_theta < 0.0)
      throw std::invalid_argument("KinematicsOptions.max_vel_theta must be >= 0 (got " +
                                  std::to_string(max_vel_theta) + ")");
    if (!(acc_lim_x > 0.0))
      throw std::invalid_argument("KinematicsOptions.acc_lim_x must be > 0 (got " +
                                  std::to_string(acc_lim_x) + ")");
    if (!(acc_lim_y > 0.0))
      throw std::invalid_argument("KinematicsOptions.acc_lim_y must be > 0 (got " +
                                  std::to_string(acc_lim_y) + ")");
    if (!(acc_lim_theta > 0.0))
      throw std::invalid_argument("KinematicsOptions.acc_lim_theta must be > 0 (got " +
                                  std::to_string(acc_lim_theta) + ")");
  }
};

/// Clamps a commanded twist to the velocity limits (and drops vy for a differential drive).
/// Non-finite components are read as 0.
inline Twist2D clampVelocity(const Twist2D& cmd, const KinematicsOptions& o) {
  auto fin = [](double v) { return std::isfinite(v) ? v : 0.0; };
  Twist2D t;
  t.vx = std::clamp(fin(cmd.vx), o.min_vel_x, o.max_vel_x);
  t.vy =
      o.model == DriveModel::kHolonomic ? std::clamp(fin(cmd.vy), -o.max_vel_y, o.max_vel_y) : 0.0;
  t.wz = std::clamp(fin(cmd.wz), -o.max_vel_theta, o.max_vel_theta);
  return t;
}

/// The twist the base reaches after `dt` seconds when it was moving at `current` and is asked
/// for `cmd`: first clamped to the velocity limits, then each component moves toward it by at
/// most acc_lim * dt.
inline Twist2D limitTwist(const Twist2D& cmd, const Twist2D& current, const KinematicsOptions& o,
                          double dt) {
  const Twist2D target = clampVelocity(cmd, o);
  auto step = [dt](double from, double to, double acc) {
    const double max_change = acc * std::max(dt, 0.0);
    return from + std::clamp(to - from, -max_change, max_change);
  };
  Twist2D t;
  t.vx = step(current.vx, target.vx, o.acc_lim_x);
  t.vy = o.model == DriveModel::kHolonomic ? step(current.vy, target.vy, o.acc_lim_y) : 0.0;
  t.wz = step(current.wz, target.wz, o.acc_lim_theta);
  return t;
}

/// The pose reached from `pose` by holding the body twist `v` constant for `dt` seconds:
/// exact (arc of a circle when wz != 0, straight line otherwise).
inline Pose2D integrate(const Pose2D& pose, const Twist2D& v, double dt) {
  const double th = v.wz * dt;
  double dx = 0.0, dy = 0.0;  // displacement in the body frame at the start of the step
  if (std::abs(th) < 1e-9) {
    // Second-order series of sin(th)/th and (1 - cos th)/th.
    const double s = 1.0 - th * th / 6.0, c = th / 2.0;
    dx = (v.vx * s - v.vy * c) * dt;
    dy = (v.vx * c + v.vy * s) * dt;
  } else {
    const double s = std::sin(th) / th, c = (1.0 - std::cos(th)) / th;
    dx = (v.vx * s - v.vy * c) * dt;
    dy = (v.vx * c + v.vy * s) * dt;
  }
  const double cy = std::cos(pose.yaw), sy = std::sin(pose.yaw);
  Pose2D out;
  out.x = pose.x + cy * dx - sy * dy;
  out.y = pose.y + sy * dx + cy * dy;
  out.yaw = wrapAngle(pose.yaw + th);
  return out;
}

}  // namespace harmonic_nav
