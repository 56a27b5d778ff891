// The local window's controller (core/navigation/local_window.hpp): from the window's field
// (navigation::WindowField) to a unicycle command. Steering (seeds 000 and 002, core/steering):
// `steering_law` steepest follows the interpolated gradient of log u (harmonic/descent.hpp) for
// `lookahead` and aims at that point; newton rolls the modified-Newton law out over phi = -log u
// and aims at its end. `approach` makes the goal's yaw the required heading of travel on arrival
// (steering::ApproachFilter, only while the goal is in open space: see openSpace); `bias` is the
// seed's whole-path preposition bias in the descending cone. The command turns toward the
// heading (on the spot beyond turn_in_place_angle), slows within slowdown_distance of the goal,
// and keeps within the velocity and acceleration limits. Goal checks: arrival within the xy
// tolerance (latched until twice as far), then the turn to the goal's yaw; progress: the
// remaining path must shrink by progress_distance within progress_timeout.
//
//   navigation::SteeringController c(options);
//   c.reset();                                        // a new goal
//   Arrival a = c.arrive(goal, robot, dt);            // a.at_goal: reached, or turning (a.cmd)
//   Steer s = c.steer(goal, robot, field, hits, dt);  // s.cmd, s.heading
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "harmonic_nav/core/grid.hpp"
#include "harmonic_nav/core/harmonic/descent.hpp"
#include "harmonic_nav/core/navigation/hit_layer.hpp"
#include "harmonic_nav/core/navigation/window_field.hpp"
#include "harmonic_nav/core/kinematics.hpp"
#include "harmonic_nav/core/steering/approach.hpp"
#include "harmonic_nav/core/steering/rollout.hpp"

namespace harmonic_nav {
namespace navigation {

/// The fields mean what LocalWindowOptions' of the same names mean (validated there).
struct SteeringControllerOptions {
  double xy_goal_tolerance = 0.1;   ///< [m]
  double yaw_goal_tolerance = 0.1;  ///< [rad]
  bool ignore_goal_yaw = false;     ///< reached on position alone
  double progress_distance = 0.1;   ///< [m] the remaining path must shrink by this ...
  double progress_timeout = 15.0;   ///< [s] ... within this time; 0 = never
  double lookahead = 0.25;          ///< [m]
  double heading_gain = 2.0;        ///< [1/s]
  double turn_in_place_angle = 0.8;  ///< [rad]
  double slowdown_distance = 0.3;   ///< [m]
  double min_vel_theta = 0.2;       ///< [rad/s] when turning to the goal yaw
  KinematicsOptions limits;    ///< max_vel_x, max_vel_theta, acc_lim_* (min_vel_x unused)
  steering::Law steering_law = steering::Law::kSteepestDescent;
  steering::ModifiedNewtonOptions newton;
  harmonic::DescentOptions descent;
  bool approach = false;
  steering::ApproachOptions approach_options;  ///< its cone_margin also bounds the bias
  double sensor_range = 2.0;                   ///< [m]
  double approach_clearance = 0.05;            ///< [m]
  int approach_retries = 1;
  steering::Preposition bias = steering::Preposition::kNone;
};

class SteeringController {
 public:
  explicit SteeringController(const SteeringControllerOptions& options = {}) : options_(options) {}

  const SteeringControllerOptions& options() const { return options_; }
  /// Replaces the options (the approach filter stays: resetFilter where it depends on them).
  void setOptions(const SteeringControllerOptions& o) { options_ = o; }

  /// A new goal: the arrival latch, the last command and the approach filter are reset.
  void reset() {
    xy_latched_ = false;
    last_cmd_ = Twist2D{};
    resetFilter();
  }
  /// The approach strategy starts again (phase, retries, the robot's last pose).
  void resetFilter() {
    filter_.reset();
    have_last_robot_ = false;
    approach_tries_ = 0;
  }
  /// The base stops: the next command's acceleration limits start from rest.
  void stop() { last_cmd_ = Twist2D{}; }
  /// c within the velocity limits and the acceleration limits from the last command (dt [s]
  /// since it), differential drive, no reversing; it becomes the last command.
  Twist2D limit(const Twist2D& c, double dt) {
    KinematicsOptions k = options_.limits;
    k.model = DriveModel::kDifferential;
    k.min_vel_x = 0.0;
    last_cmd_ = limitTwist(c, last_cmd_, k, dt);
    return last_cmd_;
  }
  const Twist2D& lastCommand() const { return last_cmd_; }

  /// What arrive found.
  struct Arrival {
    bool at_goal = false;  ///< within the xy tolerance (latched until 2x as far)
    bool reached = false;  ///< at_goal and within the yaw tolerance (or ignore_goal_yaw): stopped
    double distance = 0.0;   ///< [m] to the goal
    double yaw_error = 0.0;  ///< [rad] goal yaw - robot yaw, wrapped
    Twist2D cmd;        ///< at_goal, not reached: the turn on the spot to the goal's yaw
  };
  Arrival arrive(const Pose2D& goal, const Pose2D& robot, double dt) {
    Arrival a;
    a.distance = std::hypot(goal.x - robot.x, goal.y - robot.y);
    if (a.distance <= options_.xy_goal_tolerance) xy_latched_ = true;
    if (xy_latched_ && a.distance > 2.0 * options_.xy_goal_tolerance) xy_latched_ = false;
    if (!xy_latched_) return a;
    a.at_goal = true;
    a.yaw_error = wrapAngle(goal.yaw - robot.yaw);
    if (options_.ignore_goal_yaw || std::abs(a.yaw_error) <= options_.yaw_goal_tolerance) {
      a.reached = true;
      stop();
      return a;
    }
    Twist2D c;
    double w = options_.heading_gain * a.yaw_error;
    if (std::abs(w) < options_.min_vel_theta)
      w = std::copysign(options_.min_vel_theta, a.yaw_error);
    c.wz = w;
    a.cmd = limit(c, dt);
    return a;
  }

  /// Progress starts again from `remaining` [m] at t [s].
  void restartProgress(double remaining, double t) {
    best_remaining_ = remaining;
    best_time_ = t;
  }
  /// A new path: the best remaining distance is at most `remaining` (the clock runs on).
  void notePath(double remaining) { best_remaining_ = std::min(best_remaining_, remaining); }
  /// Whether progress_timeout has passed at t since the last progress.
  bool timedOut(double t) const {
    return options_.progress_timeout > 0.0 && t - best_time_ > options_.progress_timeout;
  }
  /// The remaining path at t: progress when it shrank by progress_distance; false when it did
  /// not for progress_timeout (no progress).
  bool progress(double remaining, double t) {
    if (remaining < best_remaining_ - options_.progress_distance) {
      restartProgress(remaining, t);
      return true;
    }
    return !timedOut(t);
  }

  /// What steer found.
  struct Steer {
    bool reaches = false;  ///< the field reaches the robot (else cmd brakes to zero)
    double heading = 0.0;  ///< [rad] steering direction (map frame), when it reaches
    steering::ApproachPhase approach_phase = steering::ApproachPhase::kNoBias;
    Twist2D cmd;  ///< within the limits
  };
  /// The steering heading at the robot from the field toward the sub-goal (with the approach
  /// strategy or the bias), and the command toward it.
  Steer steer(const Pose2D& goal, const Pose2D& robot, WindowField& field, const HitLayer& hits,
              double dt) {
    Steer s;
    if (!steeringHeading(goal, robot, field, hits, s)) {
      s.cmd = limit(Twist2D{}, dt);
      return s;
    }
    s.reaches = true;
    const double dgoal = std::hypot(goal.x - robot.x, goal.y - robot.y);
    const double e = wrapAngle(s.heading - robot.yaw);
    Twist2D c;
    c.wz = options_.heading_gain * e;
    if (std::abs(e) < options_.turn_in_place_angle)
      c.vx = options_.limits.max_vel_x * std::cos(e) *
             std::min(1.0, dgoal / options_.slowdown_distance);
    s.cmd = limit(c, dt);
    return s;
  }

  /// Whether the goal counts as in open space for the approach strategy seen from q: within
  /// sensor_range, in line of sight over cells free with the hits, and q at least
  /// approach_clearance beyond the C-space margin from the static obstacles. Once the strategy
  /// has started (a bias phase), the clearance test is dropped (hysteresis: line of sight and
  /// range only), so that skirting the margin does not toggle it.
  bool openSpace(const Pose2D& goal, const steering::Vec2& q, const HitLayer& hits) const {
    const steering::Vec2 g(goal.x, goal.y);
    const double d = (g - q).norm();
    if (d > options_.sensor_range) return false;
    const GridInfo& gi = hits.info();
    Cell c;
    const double need = filter_ && filter_->phase() != steering::ApproachPhase::kNoBias
                            ? 0.0
                            : options_.approach_clearance;
    if (!gi.worldToCell(q.x(), q.y(), c) || !(hits.clearance()[c] - hits.growRadius() >= need))
      return false;
    // Line of sight as the CLI's test has it (steering::lineOfSightOpenSpace), over the cells
    // free with the hits, sampled every half cell.
    auto free = [&gi, &hits](const steering::Vec2& p) {
      Cell k;
      return gi.worldToCell(p.x(), p.y(), k) && !hits.blocked(k);
    };
    return steering::lineOfSightOpenSpace(g, options_.sensor_range, free, 0.5 * gi.resolution)(q);
  }

 private:
  // The heading to steer (map frame) into s.heading; s.approach_phase. False when the field does
  // not reach the robot.
  bool steeringHeading(const Pose2D& goal, const Pose2D& robot, WindowField& field,
                       const HitLayer& hits, Steer& s) {
    const double moved =
        have_last_robot_ ? std::hypot(robot.x - last_robot_.x, robot.y - last_robot_.y) : 0.0;
    last_robot_ = robot;
    have_last_robot_ = true;
    double hx = 0.0, hy = 0.0;
    const bool newton = options_.steering_law == steering::Law::kModifiedNewton;
    if (!(newton ? newtonPoint(robot, field, hx, hy) : steeringPoint(robot, field, hx, hy)))
      return false;
    s.heading = std::atan2(hy - robot.y, hx - robot.x);
    if (!options_.approach && options_.bias == steering::Preposition::kNone) return true;
    const fields::GridField* f = field.potentialField();
    const steering::Vec2 q(robot.x, robot.y);
    if (!f || !field.reaches(robot.x, robot.y))
      return true;  // on a margin cell: back onto the field first
    const steering::Vec2 g = f->sample(q).gradient;
    if (options_.bias != steering::Preposition::kNone) {
      steering::BiasOptions bo;
      bo.cone_margin = options_.approach_options.cone_margin;
      const steering::Vec2 d = steering::biasedDirection(g, options_.bias, bo);
      if (d.norm() > 0.0) s.heading = steering::headingOf(d);
      return true;
    }
    if (approach_tries_ > options_.approach_retries) return true;  // given up: the law steers
    if (filter_) s.approach_phase = filter_->phase();
    if (!openSpace(goal, q, hits))
      return true;  // no bias: the law steers (the filter keeps its phase)
    if (filter_ && (filter_->phase() == steering::ApproachPhase::kTurning ||
                    filter_->phase() == steering::ApproachPhase::kAligned)) {
      // Missed: past the goal along the approach line (more than the xy tolerance) without
      // reaching it. Start the strategy again, at most approach_retries times, then no bias.
      const steering::Vec2 u = steering::unitAt(goal.yaw);
      if (u.dot(q - steering::Vec2(goal.x, goal.y)) > options_.xy_goal_tolerance) {
        filter_.reset();
        if (++approach_tries_ > options_.approach_retries) {
          s.approach_phase = steering::ApproachPhase::kNoBias;
          return true;
        }
      }
    }
    if (!filter_)
      filter_ = std::make_unique<steering::ApproachFilter>(steering::Vec2(goal.x, goal.y), goal.yaw,
                                                           options_.approach_options);
    const steering::Vec2 d = filter_->direction(q, g, moved);
    s.approach_phase = filter_->phase();
    if (d.norm() > 0.0) s.heading = steering::headingOf(d);
    return true;
  }

  // Modified Newton: the law rolled out from the robot over phi for `lookahead` (half-cell
  // steps, on cells the field reaches); its end point. Off the field: as steeringPoint.
  bool newtonPoint(const Pose2D& robot, WindowField& field, double& hx, double& hy) const {
    const GridInfo& wi = field.info();
    const fields::GridField* f = field.potentialField();
    if (!f || !field.reaches(robot.x, robot.y)) return steeringPoint(robot, field, hx, hy);
    steering::RolloutOptions ro;
    ro.law = steering::Law::kModifiedNewton;
    ro.newton = options_.newton;
    ro.step = 0.5 * wi.resolution;
    ro.goal_tolerance = 0.5 * wi.resolution;
    ro.max_steps = std::max(1, static_cast<int>(std::ceil(options_.lookahead / ro.step)));
    const Pose2D sg = wi.cellCentre(field.subGoal());
    const steering::RolloutResult r = steering::rollout(
        *f, steering::Vec2(robot.x, robot.y), steering::Vec2(sg.x, sg.y), ro,
        [&field](const steering::Vec2& p) { return field.reaches(p.x(), p.y()); });
    if (r.path.size() < 2) return steeringPoint(robot, field, hx, hy);
    hx = r.path.back().x();
    hy = r.path.back().y();
    return true;
  }

  // The point `lookahead` along the field's path from the robot (map frame). When the robot's
  // cell is outside the field (a margin cell), the nearest cell the field reaches.
  bool steeringPoint(const Pose2D& robot, const WindowField& field, double& hx, double& hy) const {
    const GridInfo& wi = field.info();
    const Grid<double>& lf = field.logField();
    double gx = 0.0, gy = 0.0;
    wi.worldToGrid(robot.x, robot.y, gx, gy);
    const int cx = static_cast<int>(std::floor(gx)), cy = static_cast<int>(std::floor(gy));
    if (!(harmonic::detail::logAt(lf, cx, cy) > harmonic::kNegInf)) {
      double bd = std::numeric_limits<double>::infinity();
      for (int dy = -3; dy <= 3; ++dy)
        for (int dx = -3; dx <= 3; ++dx)
          if (harmonic::detail::logAt(lf, cx + dx, cy + dy) > harmonic::kNegInf &&
              std::hypot(dx, dy) < bd) {
            bd = std::hypot(dx, dy);
            wi.gridToWorld(cx + dx + 0.5, cy + dy + 0.5, hx, hy);
          }
      return std::isfinite(bd);
    }
    harmonic::DescentOptions o = options_.descent;
    const double cells = options_.lookahead / wi.resolution;
    o.max_steps = std::max(1L, static_cast<long>(std::ceil(cells / o.step)) * 2);
    const harmonic::DescentResult d = harmonic::followGradient(lf, field.subGoal(), {gx, gy}, o);
    if (d.points.size() < 2) return false;
    // Walk to the lookahead distance.
    double acc = 0.0;
    harmonic::Point2 p = d.points.back();
    for (std::size_t i = 1; i < d.points.size(); ++i) {
      acc += std::hypot(d.points[i].x - d.points[i - 1].x, d.points[i].y - d.points[i - 1].y);
      if (acc >= cells) {
        p = d.points[i];
        break;
      }
    }
    wi.gridToWorld(p.x, p.y, hx, hy);
    return true;
  }

  SteeringControllerOptions options_;
  bool xy_latched_ = false;
  double best_remaining_ = 0.0, best_time_ = 0.0;
  std::unique_ptr<steering::ApproachFilter> filter_;
  int approach_tries_ = 0;
  Pose2D last_robot_;
  bool have_last_robot_ = false;
  Twist2D last_cmd_;
};

}  // namespace navigation
}  // namespace harmonic_nav
