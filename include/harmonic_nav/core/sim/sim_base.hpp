// A simulated mobile base: kinematics with limits, a footprint that must not overlap the map's
// obstacles, drifting odometry with a periodic re-localisation, and a laser scanner.
//
// Three poses are kept (REP 105):
//   truePose()     where the robot really is in the map frame (the simulation's ground truth);
//   odomPose()     odom -> base_link, integrated from the wheel velocities with the drift errors;
//   mapToOdom()    map -> odom, the localisation's estimate. Without drift truePose() equals
//                  mapToOdom() * odomPose() at every step; with drift they part and each
//                  re-localisation (the seed's position correction) makes them equal again.
// ROS-free: the sim_base node feeds commands and time in and publishes what comes out.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "harmonic_nav/core/grid.hpp"
#include "harmonic_nav/core/sim/footprint.hpp"
#include "harmonic_nav/core/sim/kinematics.hpp"
#include "harmonic_nav/core/sim/obstacles.hpp"
#include "harmonic_nav/core/sim/raycast.hpp"

namespace harmonic_nav {
namespace sim {

/// Odometry errors. The odometry integrates (vx, vy) * (1 + linear_scale_error + n_l) and
/// wz * (1 + angular_scale_error + n_a) + angular_bias, n_* ~ N(0, *_noise) drawn each step.
struct DriftOptions {
  double linear_scale_error = 0.0;   ///< [-] systematic error of the travelled distance
  double angular_scale_error = 0.0;  ///< [-] systematic error of the turned angle
  double angular_bias = 0.0;         ///< [rad/s] gyro-like bias while moving
  double linear_noise = 0.0;         ///< [-] stddev of the per-step relative distance error
  double angular_noise = 0.0;        ///< [-] stddev of the per-step relative angle error
  std::uint32_t seed = 1;            ///< seed of the drift noise

  bool any() const {
    return linear_scale_error != 0.0 || angular_scale_error != 0.0 || angular_bias != 0.0 ||
           linear_noise != 0.0 || angular_noise != 0.0;
  }
  void validate() const {
    auto chk = [](double v, const char* name, bool nonneg) {
      if (!std::isfinite(v) || (nonneg && v < 0.0))
        throw std::invalid_argument(std::string("DriftOptions.") + name + " must be finite" +
                                    (nonneg ? " and >= 0" : "") + " (got " + std::to_string(v) +
                                    ")");
    };
    chk(linear_scale_error, "linear_scale_error", false);
    chk(angular_scale_error, "angular_scale_error", false);
    chk(angular_bias, "angular_bias", false);
    chk(linear_noise, "linear_noise", true);
    chk(angular_noise, "angular_noise", true);
  }
};

struct SimBaseOptions {
  KinematicsOptions kinematics;
  Footprint footprint;
  CollisionOptions collision;
  DriftOptions drift;
  LaserOptions laser;
  Pose2D laser_pose;                  ///< laser in base_link [m, m, rad]
  double cmd_timeout = 0.5;           ///< [s] stop when no command arrived for this long (0: never)
  double relocalization_period = 0.0; ///< [s] re-localise this often (0: never)
  bool latch_collision = true;        ///< after a collision the base stays stopped until cleared
  ObstacleMotionOptions obstacle_motion;  ///< how the moving obstacles behave near the robot

  void validate() const {
    kinematics.validate();
    footprint.validate();
    collision.validate();
    drift.validate();
    laser.validate();
    obstacle_motion.validate();
    if (!std::isfinite(cmd_timeout) || cmd_timeout < 0.0)
      throw std::invalid_argument("SimBaseOptions.cmd_timeout must be >= 0 (got " +
                                  std::to_string(cmd_timeout) + ")");
    if (!std::isfinite(relocalization_period) || relocalization_period < 0.0)
      throw std::invalid_argument("SimBaseOptions.relocalization_period must be >= 0 (got " +
                                  std::to_string(relocalization_period) + ")");
  }
};

/// What one step did.
enum class StepStatus {
  kMoved,       ///< integrated (possibly at zero velocity)
  kCollision,   ///< the step would have overlapped an obstacle: rejected, the base stopped
  kBlocked,     ///< a latched collision keeps the base stopped (clearCollision() releases it)
  kNoMap,       ///< no map yet: the base moves, nothing is checked
};
inline const char* toString(StepStatus s) {
  switch (s) {
    case StepStatus::kMoved: return "moved";
    case StepStatus::kCollision: return "collision";
    case StepStatus::kBlocked: return "blocked";
    case StepStatus::kNoMap: return "no_map";
  }
  return "?";
}

struct StepResult {
  StepStatus status = StepStatus::kMoved;
  Twist2D velocity;          ///< body velocity after the step
  CollisionResult collision; ///< for kCollision: what was hit
  bool relocalized = false;  ///< this step re-localised map -> odom
  std::string summary() const {
    std::string s = toString(status);
    if (status == StepStatus::kCollision) s += ": " + collision.summary();
    return s;
  }
};

class SimBase {
 public:
  explicit SimBase(const SimBaseOptions& options = SimBaseOptions(), const Pose2D& start = Pose2D())
      : options_(options), rng_(options.drift.seed), laser_rng_(options.drift.seed + 7919u) {
    options_.validate();
    layer_.setMotion(options_.obstacle_motion);
    reset(start);
  }

  const SimBaseOptions& options() const { return options_; }

  /// Replaces the static map the footprint and the laser are checked against (the moving
  /// obstacles stay).
  void setMap(const OccupancyGrid& map) {
    layer_.setStatic(map);
    has_map_ = !map.empty();
  }
  bool hasMap() const { return has_map_; }
  /// The map as the robot meets it: static map plus the obstacles painted in.
  const OccupancyGrid& map() const { return layer_.grid(); }

  /// Moving obstacles (see obstacles.hpp).
  ObstacleStatus addObstacle(const MovingObstacle& o) {
    return layer_.add(o, options_.footprint, true_pose_);
  }
  std::size_t removeObstacle(const std::string& id) { return layer_.remove(id); }
  int addRandomObstacles(const RandomObstacleOptions& r) {
    return layer_.addRandom(r, options_.footprint, true_pose_);
  }
  const std::vector<MovingObstacle>& obstacles() const { return layer_.obstacles(); }
  /// Removes the random obstacles ("random_*") and scatters `r.count` new ones; the obstacles'
  /// heading generator restarts from `motion.seed`. Returns how many were placed.
  int replaceRandomObstacles(const RandomObstacleOptions& r, const ObstacleMotionOptions& motion) {
    r.validate();
    motion.validate();
    std::vector<std::string> old;
    for (const MovingObstacle& o : layer_.obstacles())
      if (o.id.rfind("random_", 0) == 0) old.push_back(o.id);
    for (const std::string& id : old) layer_.remove(id);
    options_.obstacle_motion = motion;
    layer_.setMotion(motion);
    return layer_.addRandom(r, options_.footprint, true_pose_);
  }
  /// How often an obstacle gave up waiting for the robot and turned away.
  int obstacleTurnsAway() const { return layer_.turnsAway(); }

  /// Teleports the base (rviz's 2D Pose Estimate): stops it, clears a latched collision, resets
  /// the odometry to identity and localises exactly. Returns the collision state at the pose.
  CollisionResult reset(const Pose2D& pose) {
    true_pose_ = pose;
    odom_pose_ = Pose2D();
    map_to_odom_ = pose;
    velocity_ = Twist2D();
    cmd_ = Twist2D();
    collided_ = false;
    return checkAt(pose);
  }

  /// A new velocity command at time `now` [s].
  void command(const Twist2D& cmd, double now) {
    cmd_ = cmd;
    cmd_time_ = now;
    has_cmd_ = true;
  }

  /// Advances the simulation to time `now` [s] (the first call only sets the clock).
  StepResult step(double now) {
    StepResult r;
    if (!has_time_) {
      has_time_ = true;
      time_ = now;
      last_reloc_ = now;
      r.velocity = velocity_;
      r.status = has_map_ ? StepStatus::kMoved : StepStatus::kNoMap;
      return r;
    }
    const double dt = now - time_;
    time_ = now;
    if (!(dt > 0.0)) {
      r.velocity = velocity_;
      return r;
    }
    layer_.step(dt, options_.footprint, true_pose_);
    if (collided_ && options_.latch_collision) {
      velocity_ = Twist2D();
      r.status = StepStatus::kBlocked;
      return r;
    }
    Twist2D want = cmd_;
    if (!has_cmd_ || (options_.cmd_timeout > 0.0 && now - cmd_time_ > options_.cmd_timeout))
      want = Twist2D();
    const Twist2D v = limitTwist(want, velocity_, options_.kinematics, dt);
    // Average of the old and new velocity over the step (exact for a linear ramp in a straight
    // line).
    Twist2D mean{0.5 * (v.vx + velocity_.vx), 0.5 * (v.vy + velocity_.vy),
                 0.5 * (v.wz + velocity_.wz)};
    const Pose2D next = integrate(true_pose_, mean, dt);
    if (has_map_) {
      const CollisionResult c = checkAt(next);
      if (c.collides()) {
        velocity_ = Twist2D();
        collided_ = true;
        ++collisions_;
        r.status = StepStatus::kCollision;
        r.collision = c;
        return r;
      }
    }
    true_pose_ = next;
    velocity_ = v;
    odom_pose_ = integrate(odom_pose_, driftTwist(mean), dt);
    r.status = has_map_ ? StepStatus::kMoved : StepStatus::kNoMap;
    r.velocity = v;
    if (options_.relocalization_period > 0.0 &&
        now - last_reloc_ >= options_.relocalization_period) {
      relocalize();
      r.relocalized = true;
    }
    return r;
  }

  /// Corrects map -> odom so that the estimate equals the true pose again; the next periodic
  /// re-localisation is due one period later.
  void relocalize() {
    map_to_odom_ = compose(true_pose_, inverse(odom_pose_));
    last_reloc_ = time_;
  }

  /// Releases a latched collision (the base may move again).
  void clearCollision() { collided_ = false; }

  /// The footprint at `pose` against the current map (kFree without a map).
  CollisionResult checkAt(const Pose2D& pose) const {
    if (!has_map_) return CollisionResult();
    return checkCollision(layer_.grid(), options_.footprint, pose, options_.collision);
  }

  /// A laser scan from the true pose (noise drawn from the simulator's own generator).
  ScanResult scan() {
    if (!has_map_) {
      ScanResult s;
      s.ranges.assign(static_cast<std::size_t>(options_.laser.num_beams),
                      std::numeric_limits<float>::infinity());
      return s;
    }
    return simulateScan(layer_.grid(), compose(true_pose_, options_.laser_pose), options_.laser,
                        laser_rng_);
  }

  const Pose2D& truePose() const { return true_pose_; }
  const Pose2D& odomPose() const { return odom_pose_; }
  const Pose2D& mapToOdom() const { return map_to_odom_; }
  /// The localisation's estimate of the pose: mapToOdom() * odomPose().
  Pose2D estimatedPose() const { return compose(map_to_odom_, odom_pose_); }
  const Twist2D& velocity() const { return velocity_; }
  bool inCollision() const { return collided_; }
  int collisionCount() const { return collisions_; }
  double time() const { return time_; }

 private:
  Twist2D driftTwist(const Twist2D& v) {
    const DriftOptions& d = options_.drift;
    if (!d.any()) return v;
    double nl = 0.0, na = 0.0;
    if (d.linear_noise > 0.0) nl = std::normal_distribution<double>(0.0, d.linear_noise)(rng_);
    if (d.angular_noise > 0.0) na = std::normal_distribution<double>(0.0, d.angular_noise)(rng_);
    const double moving = (v.vx != 0.0 || v.vy != 0.0 || v.wz != 0.0) ? 1.0 : 0.0;
    Twist2D o;
    o.vx = v.vx * (1.0 + d.linear_scale_error + nl);
    o.vy = v.vy * (1.0 + d.linear_scale_error + nl);
    o.wz = v.wz * (1.0 + d.angular_scale_error + na) + moving * d.angular_bias;
    return o;
  }

  SimBaseOptions options_;
  ObstacleLayer layer_;
  bool has_map_ = false;
  Pose2D true_pose_, odom_pose_, map_to_odom_;
  Twist2D velocity_, cmd_;
  double cmd_time_ = 0.0, time_ = 0.0, last_reloc_ = 0.0;
  bool has_cmd_ = false, has_time_ = false, collided_ = false;
  int collisions_ = 0;
  std::mt19937 rng_, laser_rng_;
};

}  // namespace sim
}  // namespace harmonic_nav
