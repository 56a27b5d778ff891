// Moving obstacles of the simulator: convex shapes (discs or polygons) that move at a constant
// velocity and bounce off the map's walls as billiard balls do, added and removed at run time or
// scattered at random with a seed. They are painted into a copy of the map at grid resolution
// (every cell their
// shape overlaps becomes occupied), so that the laser sees them and the robot collides with
// them exactly as with walls. An obstacle never moves into the robot: it waits while its next
// pose would overlap the robot's footprint (grown by ObstacleMotionOptions::robot_gap), so that
// every collision is the robot's doing. One that has waited for `patience` seconds turns away
// from the robot onto a new heading drawn from a seeded generator (so that an obstacle parked
// beside a waiting robot does not deadlock it). ROS-free.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "harmonic_nav/core/grid.hpp"
#include "harmonic_nav/core/sim/footprint.hpp"
#include "harmonic_nav/core/sim/kinematics.hpp"

namespace harmonic_nav {
namespace sim {

struct MovingObstacle {
  std::string id;
  Footprint shape;   ///< disc or convex polygon, in the obstacle's own frame
  Pose2D pose;       ///< [m, m, rad] in the map frame
  Twist2D velocity;  ///< vx, vy [m/s] in the MAP frame, wz [rad/s]; zero: static
  double waited = 0.0;  ///< [s] how long it has been waiting for the robot (state, set by step())
};

/// How moving obstacles behave near the robot (every obstacle of a layer).
struct ObstacleMotionOptions {
  /// [s] an obstacle that has waited this long for the robot turns away onto a new heading
  /// (seeded, at its old speed, pointing away from the robot); 0 = wait for ever.
  double patience = 2.0;
  /// [m] an obstacle waits when its next pose would come closer than this to the robot's
  /// footprint, measured between circumscribed discs (0: only when it would share a grid cell
  /// with the robot, the test at any gap).
  double robot_gap = 0.0;
  std::uint32_t seed = 1;  ///< the generator of the new headings
  void validate() const {
    if (!(patience >= 0.0) || !std::isfinite(patience))
      throw std::invalid_argument("ObstacleMotionOptions.patience must be >= 0 (got " +
                                  std::to_string(patience) + ")");
    if (!(robot_gap >= 0.0) || !std::isfinite(robot_gap))
      throw std::invalid_argument("ObstacleMotionOptions.robot_gap must be >= 0 (got " +
                                  std::to_string(robot_gap) + ")");
  }
};

enum class ObstacleStatus {
  kAdded,          ///< new id
  kReplaced,       ///< an obstacle with this id existed and was replaced
  kOverlapsRobot,  ///< refused: it would overlap the robot
  kInvalid,        ///< refused: bad shape, pose or velocity
};
inline const char* toString(ObstacleStatus s) {
  switch (s) {
    case ObstacleStatus::kAdded: return "added";
    case ObstacleStatus::kReplaced: return "replaced";
    case ObstacleStatus::kOverlapsRobot: return "overlaps_robot";
    case ObstacleStatus::kInvalid: return "invalid";
  }
  return "?";
}

/// Random obstacles: `count` discs of `radius` at free places, each moving at `speed` in a
/// random direction.
struct RandomObstacleOptions {
  int count = 0;          ///< >= 0
  double radius = 0.15;   ///< [m] > 0
  double speed = 0.2;     ///< [m/s] >= 0
  double clearance = 0.5; ///< [m] kept free around the robot's start, >= 0
  std::uint32_t seed = 1;
  void validate() const {
    if (count < 0) throw std::invalid_argument("RandomObstacleOptions.count must be >= 0");
    if (!(radius > 0.0) || !std::isfinite(radius))
      throw std::invalid_argument("RandomObstacleOptions.radius must be > 0");
    if (!(speed >= 0.0) || !std::isfinite(speed))
      throw std::invalid_argument("RandomObstacleOptions.speed must be >= 0");
    if (!(clearance >= 0.0) || !std::isfinite(clearance))
      throw std::invalid_argument("RandomObstacleOptions.clearance must be >= 0");
  }
};

class ObstacleLayer {
 public:
  ObstacleLayer() : rng_(motion_.seed) {}
  explicit ObstacleLayer(const ObstacleMotionOptions& motion) { setMotion(motion); }

  /// Replaces the motion options and reseeds the heading generator.
  void setMotion(const ObstacleMotionOptions& motion) {
    motion.validate();
    motion_ = motion;
    rng_.seed(motion_.seed);
  }
  const ObstacleMotionOptions& motion() const { return motion_; }
  /// How many times an obstacle gave up waiting and turned away.
  int turnsAway() const { return turns_away_; }

  /// The static map; painted obstacles are kept (repainted onto the new map).
  void setStatic(const OccupancyGrid& map) {
    static_ = map;
    grid_ = map;
    painted_.clear();
    repaint();
  }
  bool hasMap() const { return !static_.empty(); }
  /// The static map with the obstacles painted in (value 100).
  const OccupancyGrid& grid() const { return grid_; }
  const OccupancyGrid& staticMap() const { return static_; }
  const std::vector<MovingObstacle>& obstacles() const { return obstacles_; }

  /// Adds (or replaces, by id) an obstacle; refused when it would overlap the robot's footprint
  /// at `robot_pose`.
  ObstacleStatus add(const MovingObstacle& o, const Footprint& robot, const Pose2D& robot_pose) {
    try {
      o.shape.validate();
    } catch (const std::invalid_argument&) {
      return ObstacleStatus::kInvalid;
    }
    if (!std::isfinite(o.pose.x) || !std::isfinite(o.pose.y) || !std::isfinite(o.pose.yaw) ||
        !std::isfinite(o.velocity.vx) || !std::isfinite(o.velocity.vy) ||
        !std::isfinite(o.velocity.wz))
      return ObstacleStatus::kInvalid;
    if (hasMap() && overlapsRobot(o.shape, o.pose, robot, robot_pose))
      return ObstacleStatus::kOverlapsRobot;
    ObstacleStatus s = ObstacleStatus::kAdded;
    for (MovingObstacle& e : obstacles_)
      if (e.id == o.id) {
        e = o;
        s = ObstacleStatus::kReplaced;
      }
    if (s == ObstacleStatus::kAdded) obstacles_.push_back(o);
    repaint();
    return s;
  }

  /// Removes the obstacle `id` (all of them when id is empty); returns how many went.
  std::size_t remove(const std::string& id) {
    const std::size_t before = obstacles_.size();
    if (id.empty()) {
      obstacles_.clear();
    } else {
      std::vector<MovingObstacle> keep;
      for (const MovingObstacle& o : obstacles_)
        if (o.id != id) keep.push_back(o);
      obstacles_.swap(keep);
    }
    repaint();
    return before - obstacles_.size();
  }

  /// Scatters random moving discs (ids "random_0", ...) at free places of the static map, away
  /// from the robot and from each other. Returns how many were placed.
  int addRandom(const RandomObstacleOptions& r, const Footprint& robot, const Pose2D& robot_pose) {
    r.validate();
    if (!hasMap() || r.count == 0) return 0;
    std::mt19937 rng(r.seed);
    const GridInfo& info = static_.info();
    std::uniform_real_distribution<double> ux(0.0, info.width), uy(0.0, info.height),
        ua(-3.14159265358979, 3.14159265358979);
    int placed = 0;
    for (int tries = 0; placed < r.count && tries < 1000 * r.count; ++tries) {
      MovingObstacle o;
      o.id = "random_" + std::to_string(placed);
      o.shape.radius = r.radius;
      info.gridToWorld(ux(rng), uy(rng), o.pose.x, o.pose.y);
      const double heading = ua(rng);
      o.velocity = Twist2D{r.speed * std::cos(heading), r.speed * std::sin(heading), 0.0};
      if (std::hypot(o.pose.x - robot_pose.x, o.pose.y - robot_pose.y) <
          r.radius + robot.circumscribedRadius() + r.clearance)
        continue;
      if (!freeOfStatic(o.shape, o.pose)) continue;
      bool apart = true;
      for (const MovingObstacle& e : obstacles_)
        if (std::hypot(e.pose.x - o.pose.x, e.pose.y - o.pose.y) <
            r.radius + e.shape.circumscribedRadius() + 0.05)
          apart = false;
      if (!apart) continue;
      if (add(o, robot, robot_pose) == ObstacleStatus::kAdded) ++placed;
    }
    return placed;
  }

  /// Moves every obstacle by its velocity over `dt`. One that would overlap a static obstacle
  /// or leave the map bounces (reflect(): the velocity component into the wall flips) and stays;
  /// one that would come too close to the robot (see ObstacleMotionOptions) waits, and after
  /// `patience` seconds of waiting turns away (turnAway()). Returns true when any obstacle moved.
  bool step(double dt, const Footprint& robot, const Pose2D& robot_pose) {
    if (!hasMap() || !(dt > 0.0)) return false;
    bool moved = false;
    for (MovingObstacle& o : obstacles_) {
      if (o.velocity.vx == 0.0 && o.velocity.vy == 0.0 && o.velocity.wz == 0.0) continue;
      const Pose2D next = advance(o, dt);
      if (!freeOfStatic(o.shape, next)) {
        reflect(o, dt);
        continue;
      }
      if (tooClose(o.shape, next, robot, robot_pose)) {
        o.waited += dt;
        if (motion_.patience > 0.0 && o.waited >= motion_.patience) turnAway(o, robot, robot_pose);
        continue;
      }
      o.waited = 0.0;
      o.pose = next;
      moved = true;
    }
    if (moved) repaint();
    return moved;
  }

 private:
  // Off a wall like a billiard ball off a cushion (walls of a grid are axis-aligned): the first
  // of "flip vx", "flip vy" whose next pose is free, else the whole velocity reverses. (Reversing
  // always would send an obstacle back and forth along one segment for ever.)
  void reflect(MovingObstacle& o, double dt) const {
    o.velocity.wz = -o.velocity.wz;
    for (int axis = 0; axis < 2; ++axis) {
      MovingObstacle t = o;
      (axis == 0 ? t.velocity.vx : t.velocity.vy) *= -1.0;
      if ((axis == 0 ? o.velocity.vx : o.velocity.vy) != 0.0 &&
          freeOfStatic(t.shape, advance(t, dt))) {
        o.velocity = t.velocity;
        return;
      }
    }
    o.velocity.vx = -o.velocity.vx;
    o.velocity.vy = -o.velocity.vy;
  }
  static Pose2D advance(const MovingObstacle& o, double dt) {
    return Pose2D{o.pose.x + o.velocity.vx * dt, o.pose.y + o.velocity.vy * dt,
                  wrapAngle(o.pose.yaw + o.velocity.wz * dt)};
  }
  // A new heading at the old speed: the direction from the robot to the obstacle turned by up
  // to +-60 degrees (seeded), the first of 16 draws whose pose a little ahead (one diameter,
  // at least 0.1 m) is free of the walls and not too close to the robot; if none, straight away.
  void turnAway(MovingObstacle& o, const Footprint& robot, const Pose2D& robot_pose) {
    const double speed = std::hypot(o.velocity.vx, o.velocity.vy);
    o.waited = 0.0;
    ++turns_away_;
    if (!(speed > 0.0)) return;  // a pure rotation: nothing to turn away
    const double away = std::atan2(o.pose.y - robot_pose.y, o.pose.x - robot_pose.x);
    const double ahead = std::max(2.0 * o.shape.circumscribedRadius(), 0.1);
    std::uniform_real_distribution<double> turn(-kPi / 3.0, kPi / 3.0);
    double heading = away;
    for (int k = 0; k < 16; ++k) {
      const double h = away + turn(rng_);
      const Pose2D probe{o.pose.x + ahead * std::cos(h), o.pose.y + ahead * std::sin(h),
                         o.pose.yaw};
      if (freeOfStatic(o.shape, probe) && !tooClose(o.shape, probe, robot, robot_pose)) {
        heading = h;
        break;
      }
    }
    o.velocity.vx = speed * std::cos(heading);
    o.velocity.vy = speed * std::sin(heading);
  }

  bool tooClose(const Footprint& shape, const Pose2D& pose, const Footprint& robot,
                const Pose2D& robot_pose) const {
    if (overlapsRobot(shape, pose, robot, robot_pose)) return true;
    if (!(motion_.robot_gap > 0.0)) return false;
    // Between the circumscribed discs: exact for discs, no more than the true distance otherwise.
    const double d = std::hypot(pose.x - robot_pose.x, pose.y - robot_pose.y) -
                     shape.circumscribedRadius() - robot.circumscribedRadius();
    return d < motion_.robot_gap;
  }
  bool freeOfStatic(const Footprint& shape, const Pose2D& pose) const {
    CollisionOptions c;
    c.outside_is_obstacle = true;
    return !checkCollision(static_, shape, pose, c).collides();
  }
  // At grid resolution, as the obstacles are painted: they share a cell.
  bool overlapsRobot(const Footprint& shape, const Pose2D& pose, const Footprint& robot,
                     const Pose2D& robot_pose) const {
    if (!hasMap()) return false;
    const GridInfo& info = static_.info();
    const std::vector<Cell> mine = overlappingCells(info, shape, pose);
    if (mine.empty()) return false;
    const std::vector<Cell> theirs = overlappingCells(info, robot, robot_pose);
    for (const Cell& a : mine)
      for (const Cell& b : theirs)
        if (a == b) return true;
    return false;
  }
  void repaint() {
    for (std::size_t i : painted_) grid_[i] = static_[i];
    painted_.clear();
    if (!hasMap()) return;
    for (const MovingObstacle& o : obstacles_)
      for (const Cell& c : overlappingCells(static_.info(), o.shape, o.pose)) {
        const std::size_t i = static_.index(c);
        if (static_[i] != occupancy::kOccupied && grid_[i] == static_[i]) {
          grid_[i] = occupancy::kOccupied;
          painted_.push_back(i);
        }
      }
  }

  ObstacleMotionOptions motion_;
  std::mt19937 rng_;
  int turns_away_ = 0;
  OccupancyGrid static_, grid_;
  std::vector<std::size_t> painted_;
  std::vector<MovingObstacle> obstacles_;
};

}  // namespace sim
}  // namespace harmonic_nav
