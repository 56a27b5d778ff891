// The Fire Bird V closed loop of seed 003's real-time section: the robot follows the global
// path of a goal-distance grid (the DT, as the chapter's hybrid) and its eight IR readings
// (firebird.hpp: Table 1 model, seeded noise, rays against the map with the moving obstacles of
// an ObstacleLayer painted in) go through the chapter's threshold rules (decideFireBird) each
// control step; the white line sensor on a white disc painted round the goal stops it.
//
// How a decision becomes motion (chosen; the chapter says only "turn", "move forward with a
// greater velocity", "stop"):
//  - turn left / right / back: rotate on the spot at max_turn_rate by at least turn_angle
//    (back: pi) and until IR3 is above its threshold, then drive straight on for
//    dodge_distance, then follow the path again. A turn in progress keeps its direction.
//  - speed up: this step forward at max_speed (the chapter's top speed, 0.24 m/s).
//  - follow: pure pursuit of the point `lookahead` metres down the goal distance's steepest
//    descent from the robot's cell, at cruise_speed; on the spot when the heading error > 60 deg.
//  - the side of a plain front turn (rule 5), and of a turn after a bump, is the side of the
//    previous turn when that began less than side_memory seconds ago (so that the robot keeps
//    going round an obstacle instead of swinging back into it), else the side the target lies on.
// A motion that would make the robot overlap a wall or an obstacle is refused (the robot stays
// and the step counts as a bump), so that the run measures how often the rules fail to keep it
// clear; the next step then turns as on a plain front threshold (chosen: a single IR3 ray misses
// an obstacle that is off the centre line but in the body's way, and the chapter has no rule for
// the contact). Clearances are exact for disc obstacles (centre distance minus radii), the bounding
// disc otherwise. ROS-free, header-only.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "harmonic_nav/core/error.hpp"
#include "harmonic_nav/core/grid.hpp"
#include "harmonic_nav/core/sim/firebird.hpp"
#include "harmonic_nav/core/sim/footprint.hpp"
#include "harmonic_nav/core/sim/kinematics.hpp"
#include "harmonic_nav/core/sim/obstacles.hpp"

namespace harmonic_nav {
namespace sim {

struct FireBirdSimOptions {
  double dt = 0.05;               ///< [s] control period
  double max_time = 300.0;        ///< [s] simulated time before giving up
  double lookahead = 0.15;        ///< [m] pure-pursuit target distance along the path
  double turn_angle = kPi / 4;    ///< [rad] least rotation of a left/right turn decision
  double dodge_distance = 0.12;   ///< [m] straight drive after a turn
  double side_memory = 5.0;       ///< [s] a new plain turn keeps the side of a turn this recent
  double goal_radius = 0.10;      ///< [m] the white disc painted round the goal
  double white_line_noise = 2.0;  ///< [counts]
  unsigned seed = 1;              ///< the sensor noise
  bool ir_rules = true;           ///< false: only the white line rule (the DT path alone)
  void validate() const {
    auto pos = [](double v, const char* key) {
      if (!(v > 0.0) || !std::isfinite(v))
        throw InputError("FireBirdSimOptions", std::string("key '") + key + "'",
                         "must be a finite number > 0 (got " + std::to_string(v) + ")");
    };
    pos(dt, "dt");
    pos(max_time, "max_time");
    pos(lookahead, "lookahead");
    pos(turn_angle, "turn_angle");
    pos(dodge_distance, "dodge_distance");
    pos(goal_radius, "goal_radius");
    pos(side_memory, "side_memory");
    if (!(white_line_noise >= 0.0) || !std::isfinite(white_line_noise))
      throw InputError(
          "FireBirdSimOptions", "key 'white_line_noise'",
          "must be a finite number >= 0 (got " + std::to_string(white_line_noise) + ")");
  }
};

enum class FireBirdStatus { kReached, kTimeout };
inline const char* toString(FireBirdStatus s) {
  return s == FireBirdStatus::kReached ? "reached" : "timeout";
}

struct FireBirdRun {
  FireBirdStatus status = FireBirdStatus::kTimeout;
  double time_s = 0.0;  ///< simulated time to the stop
  int steps = 0;
  int bumps = 0;  ///< refused motions (the robot would have overlapped something)
  double path_length_m = 0.0;
  double goal_error_m = 0.0;  ///< distance from the goal where it stopped
  double min_obstacle_clearance_m = std::numeric_limits<double>::infinity();
  double min_wall_clearance_m =
      std::numeric_limits<double>::infinity();        ///< IR-independent: exact ray fan
  std::array<int, kFireBirdRuleCount> rule_steps{};   ///< steps on which each FireBirdRule decided
  std::array<int, kFireBirdRuleCount> rule_events{};  ///< times each rule started a manoeuvre
  int speed_up_steps = 0;
  int bump_turns = 0;                                ///< turns started by a bump
  std::vector<Pose2D> trail;                         ///< robot pose after each step (start first)
  std::vector<std::vector<Pose2D>> obstacle_trails;  ///< per obstacle
  std::string summary() const {
    return std::string(toString(status)) + " after " + std::to_string(time_s) + " s (" +
           std::to_string(steps) + " steps), " + std::to_string(bumps) + " bumps, path " +
           std::to_string(path_length_m) + " m, " +
           std::to_string(rule_events[static_cast<int>(FireBirdRule::kFront)] +
                          rule_events[static_cast<int>(FireBirdRule::kFrontLeft)] +
                          rule_events[static_cast<int>(FireBirdRule::kFrontRight)] +
                          rule_events[static_cast<int>(FireBirdRule::kFrontLeftRight)]) +
           " turns, " + std::to_string(speed_up_steps) + " speed-up steps";
  }
};

class FireBirdSim {
 public:
  /// `goal_distance`: finite where the robot may go, decreasing towards `goal` (e.g. the DT of
  /// the robot's free cells); same frame as `map`.
  FireBirdSim(const OccupancyGrid& map, Grid<double> goal_distance, const Pose2D& goal,
              const FireBirdOptions& robot = {}, const FireBirdThresholds& thresholds = {},
              const FireBirdSimOptions& options = {}, const IrModel* model = nullptr)
      : map_(map),
        dist_(std::move(goal_distance)),
        goal_(goal),
        robot_(robot),
        thr_(thresholds),
        opt_(options) {
    robot_.validate();
    thr_.validate();
    opt_.validate();
    if (!dist_.info().sameFrame(map.info()))
      throw InputError("FireBirdSim", "goal_distance", "has another frame than the map");
    model_ = model ? *model : fitTable1(robot_).model;
    footprint_.radius = robot_.radius;
    floor_ = Grid<std::uint8_t>(map.info(), 40);
    for (int y = 0; y < floor_.height(); ++y)
      for (int x = 0; x < floor_.width(); ++x) {
        const Pose2D c = floor_.info().cellCentre(Cell{x, y});
        if (std::hypot(c.x - goal.x, c.y - goal.y) <= opt_.goal_radius) floor_(x, y) = 255;
      }
  }
  const IrModel& model() const { return model_; }
  const Grid<std::uint8_t>& floor() const { return floor_; }

  /// The point `lookahead` down the steepest descent from the robot's cell (the goal when nearer).
  Pose2D target(const Pose2D& p) const {
    Cell c;
    if (!dist_.info().worldToCell(p.x, p.y, c)) return goal_;
    const int n =
        std::max(1, static_cast<int>(std::lround(opt_.lookahead / dist_.info().resolution)));
    for (int k = 0; k < n; ++k) {
      Cell best = c;
      for (int m = 0; m < 8; ++m) {
        const Cell q{c.x + kNeighbourDx[m], c.y + kNeighbourDy[m]};
        if (dist_.inBounds(q) && (dist_[q] < dist_[best] || !std::isfinite(dist_[best]))) best = q;
      }
      if (best == c) break;
      c = best;
    }
    if (!std::isfinite(dist_[c]) || dist_[c] <= 0.0) return goal_;
    return dist_.info().cellCentre(c);
  }

  /// Runs from `start` among `layer`'s obstacles (stepped in place; its static map should be
  /// `map`).
  FireBirdRun run(const Pose2D& start, ObstacleLayer& layer) const {
    FireBirdRun r;
    std::mt19937 rng(opt_.seed);
    Pose2D pose = start;
    enum class Mode { kFollow, kTurning, kDodge } mode = Mode::kFollow;
    double turn_left = 0.0, turn_sign = 1.0, dodge_left = 0.0;
    bool was_fast = false, bumped = false;
    double last_turn_t = -std::numeric_limits<double>::infinity();
    auto record = [&]() {
      r.trail.push_back(pose);
      r.obstacle_trails.resize(layer.obstacles().size());
      for (std::size_t i = 0; i < layer.obstacles().size(); ++i)
        r.obstacle_trails[i].push_back(layer.obstacles()[i].pose);
    };
    auto clearance = [&](const Pose2D& p) {
      double best = std::numeric_limits<double>::infinity();
      for (const MovingObstacle& o : layer.obstacles())
        best = std::min(best, std::hypot(o.pose.x - p.x, o.pose.y - p.y) -
                                  o.shape.circumscribedRadius() - robot_.radius);
      return best;
    };
    CollisionOptions co;
    co.blocking = robot_.blocking;
    record();
    const int max_steps = static_cast<int>(std::ceil(opt_.max_time / opt_.dt));
    while (r.steps < max_steps) {
      const IrReadings ir = readIr(model_, layer.grid(), pose, robot_, rng);
      const int white = readWhiteLine(floor_, pose, opt_.white_line_noise, rng);
      const Pose2D t = target(pose);
      const double err = wrapAngle(std::atan2(t.y - pose.y, t.x - pose.x) - pose.yaw);
      const double now = r.steps * opt_.dt;
      const bool left = now - last_turn_t < opt_.side_memory ? turn_sign > 0.0 : err >= 0.0;
      FireBirdDecision d = decideFireBird(ir, white, thr_, left);
      if (!opt_.ir_rules && d.rule != FireBirdRule::kWhiteLine) d = FireBirdDecision();
      ++r.rule_steps[static_cast<int>(d.rule)];
      if (d.action == FireBirdAction::kStop) {
        r.status = FireBirdStatus::kReached;
        break;
      }
      FireBirdDecision d2 = d;
      if (bumped && d.rule == FireBirdRule::kNone) {  // handled like rule 5
        d2.action = left ? FireBirdAction::kTurnLeft : FireBirdAction::kTurnRight;
        if (mode != Mode::kTurning) ++r.bump_turns;
      }
      const bool turn = d2.action == FireBirdAction::kTurnLeft ||
                        d2.action == FireBirdAction::kTurnRight ||
                        d2.action == FireBirdAction::kTurnBack;
      if (turn && mode != Mode::kTurning) {
        mode = Mode::kTurning;
        turn_sign = d2.action == FireBirdAction::kTurnRight ? -1.0 : 1.0;
        turn_left = d2.action == FireBirdAction::kTurnBack ? kPi : opt_.turn_angle;
        last_turn_t = now;
        if (d.rule != FireBirdRule::kNone) ++r.rule_events[static_cast<int>(d.rule)];
      }
      Twist2D cmd;
      if (mode == Mode::kTurning) {
        cmd.wz = turn_sign * robot_.max_turn_rate;
        turn_left -= robot_.max_turn_rate * opt_.dt;
        if (turn_left <= 0.0 && !turn) mode = Mode::kDodge, dodge_left = opt_.dodge_distance;
      } else {
        const bool fast = d.action == FireBirdAction::kSpeedUp;
        if (fast) ++r.speed_up_steps;
        if (fast && !was_fast) ++r.rule_events[static_cast<int>(FireBirdRule::kBack)];
        was_fast = fast;
        if (mode == Mode::kDodge) {
          cmd.vx = fast ? robot_.max_speed : robot_.cruise_speed;
          dodge_left -= cmd.vx * opt_.dt;
          if (dodge_left <= 0.0) mode = Mode::kFollow;
        } else if (std::abs(err) > kPi / 3 && !fast) {
          cmd.wz = (err > 0 ? 1.0 : -1.0) * robot_.max_turn_rate;
        } else {
          cmd.vx = fast ? robot_.max_speed : robot_.cruise_speed * std::max(0.0, std::cos(err));
          cmd.wz = std::clamp(2.5 * err, -robot_.max_turn_rate, robot_.max_turn_rate);
        }
      }
      const Pose2D next = integrate(pose, cmd, opt_.dt);
      if (checkCollision(map_, footprint_, next, co).collides() || clearance(next) < 0.0) {
        ++r.bumps;
        bumped = true;
      } else {
        bumped = false;
        r.path_length_m += std::hypot(next.x - pose.x, next.y - pose.y);
        pose = next;
      }
      layer.step(opt_.dt, footprint_, pose);
      ++r.steps;
      r.min_obstacle_clearance_m = std::min(r.min_obstacle_clearance_m, clearance(pose));
      r.min_wall_clearance_m = std::min(r.min_wall_clearance_m, wallClearance(pose));
      record();
    }
    r.time_s = r.steps * opt_.dt;
    r.goal_error_m = std::hypot(pose.x - goal_.x, pose.y - goal_.y);
    return r;
  }

 private:
  // Distance from the body to the nearest wall cell: a fan of 72 rays from the centre, less the
  // radius.
  double wallClearance(const Pose2D& p) const {
    double best = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 72; ++k) {
      const RayResult ray =
          castRay(map_, p.x, p.y, k * kPi / 36, robot_.radius + 0.5, robot_.blocking);
      if (ray.status == RayStatus::kHit) best = std::min(best, ray.range - robot_.radius);
    }
    return best;
  }

  OccupancyGrid map_;
  Grid<double> dist_;
  Pose2D goal_;
  FireBirdOptions robot_;
  FireBirdThresholds thr_;
  FireBirdSimOptions opt_;
  IrModel model_;
  Footprint footprint_;
  Grid<std::uint8_t> floor_;
};

}  // namespace sim
}  // namespace harmonic_nav
