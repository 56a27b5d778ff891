// The local window of the seed's navigation loop (seed 000): a square window of the C-space
// around the robot in which the harmonic field is solved, recentred when the robot nears its
// edge. Its goal is the navigation goal when that lies in the window, otherwise the global
// sub-goal: the cell where the global path (Dijkstra on the whole C-space plus the laser hits)
// leaves the window, which lies on the window's border ring. That cell is held at u = 1 (the
// goal of the harmonic problem); obstacles and the window border at u = 0. Laser hits are
// entered as obstacles grown by the C-space radius (kept across recentring, and in the global
// plan, which is redone when they block it). The field is solved anytime (solve(budget), warm
// started by updateMap when hits arrive inside the window); step(pose) gives the steering
// direction at the robot's pose from the interpolated-gradient follower (harmonic/descent.hpp)
// and a unicycle command within the velocity and acceleration limits.
//
// Steering (seeds 000 and 002, core/steering): `steering_law` steepest is the follower above;
// newton rolls the modified-Newton law (steering/modified_newton.hpp) out over the GridField of
// phi = -log u for `lookahead` and aims at its end. `approach` makes the goal's yaw the required
// heading of travel on arrival: the seed's strategy (steering::ApproachFilter) biases the
// direction at the robot only while the goal is in open space (in the window, within
// `sensor_range`, in line of sight over free window cells, and the robot at least
// `approach_clearance` beyond the C-space margin from the static obstacles), opposite first, then
// turned within `turning_radius`, always inside the descending cone; elsewhere the law steers.
// `bias` is the seed's whole-path preposition bias (N ... NW, LEFT, RIGHT) in the cone.
//
//   navigation::LocalWindow w(cspace, options);
//   w.setGoal(goal, robot_pose, t);                 // kUnreachable with a reason, or kRunning
//   loop: w.addHits(points); w.solve({0, 5.0}); NavStep s = w.step(pose, t, dt);  // s.cmd
//
// Not thread-safe: a caller running solve() in its own thread serialises the calls.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "harmonic_nav/core/cspace.hpp"
#include "harmonic_nav/core/fields/grid_field.hpp"
#include "harmonic_nav/core/grid.hpp"
#include "harmonic_nav/core/harmonic/descent.hpp"
#include "harmonic_nav/core/harmonic/solver.hpp"
#include "harmonic_nav/core/planning/dijkstra.hpp"
#include "harmonic_nav/core/sim/kinematics.hpp"
#include "harmonic_nav/core/steering/approach.hpp"
#include "harmonic_nav/core/steering/rollout.hpp"

namespace harmonic_nav {
namespace navigation {

struct LocalWindowOptions {
  double size = 2.0;               ///< [m] side of the square window, > 0
  double resolution = 0.0;         ///< [m/cell] window cells; 0 = the global map's, else > 0
  double recentre_margin = 0.5;    ///< [m] recentre when the robot is nearer the edge; [0, size/2)
  double xy_goal_tolerance = 0.1;  ///< [m] > 0
  double yaw_goal_tolerance = 0.1; ///< [rad] > 0
  double lookahead = 0.25;         ///< [m] steer at the point this far along the field's path, > 0
  double progress_distance = 0.1;  ///< [m] the remaining path must shrink by this ...
  double progress_timeout = 15.0;  ///< [s] ... within this time, else no progress; 0 = never
  /// [s] a laser-hit cell not seen again for this long is freed (moving obstacles leave no
  /// trail); 0 = hits stay until the map changes. >= 0.
  double hit_lifetime = 0.0;
  /// [m] laser hits are grown by this (the robot centre may not come nearer); 0 = the
  /// C-space's grow radius (robot radius + tolerance). >= 0.
  double hit_radius = 0.0;
  /// addScan: beams free the laser-hit cells they pass through (raytrace clearing, as
  /// costmap_2d's); false = hits are freed only by hit_lifetime.
  bool scan_clearing = true;
  double heading_gain = 2.0;       ///< [1/s] turn rate per heading error, > 0
  double turn_in_place_angle = 0.8;  ///< [rad] larger heading errors turn on the spot, in (0, pi]
  double slowdown_distance = 0.3;  ///< [m] speed ramps down within this of the goal, > 0
  double min_vel_theta = 0.2;      ///< [rad/s] smallest turn rate when turning to the goal yaw, >= 0
  sim::KinematicsOptions limits;   ///< max_vel_x, max_vel_theta, acc_lim_* (min_vel_x unused)
  /// kSteepestDescent: the interpolated-gradient follower; kModifiedNewton: the modified-Newton
  /// law rolled out for `lookahead` on phi = -log u (delta in `newton`).
  steering::Law steering_law = steering::Law::kSteepestDescent;
  steering::ModifiedNewtonOptions newton;
  bool approach = false;           ///< the goal's yaw is the required approach heading (seed 000)
  double turning_radius = 0.2;     ///< [m] approach: the bias turns at most distance / radius, > 0
  double sensor_range = 2.0;       ///< [m] approach: open space only with the goal this near, > 0
  /// [m] approach: open space only where the robot is at least this far beyond the C-space
  /// margin from the static obstacles (the seed's room-to-turn test), >= 0.
  double approach_clearance = 0.05;
  double cone_margin = 10.0 * harmonic::kPi / 180;  ///< [rad] kept from the equipotentials, [0, pi/2)
  steering::Preposition bias = steering::Preposition::kNone;  ///< whole-path bias; not with approach
  bool ignore_goal_yaw = false;    ///< reached on position alone (a task command without heading)
  /// approach: a pass beyond the goal along its heading restarts the strategy this many times,
  /// then the law steers without bias (so the goal is still reached), >= 0.
  int approach_retries = 1;
  harmonic::SolverOptions solver;
  harmonic::DescentOptions descent;

  steering::ApproachOptions approachOptions() const {
    steering::ApproachOptions a;
    a.cone_margin = cone_margin;
    a.turning_radius = turning_radius;
    a.lookahead = std::max(lookahead, turning_radius);
    return a;
  }

  /// Throws std::invalid_argument naming the bad field.
  void validate() const {
    auto bad = [](const std::string& f, double v, const std::string& why) {
      std::ostringstream s;
      s << "LocalWindowOptions." << f << " " << why << " (got " << v << ")";
      throw std::invalid_argument(s.str());
    };
    auto pos = [&](const char* f, double v) {
      if (!(v > 0.0) || !std::isfinite(v)) bad(f, v, "must be a finite number > 0");
    };
    pos("size", size);
    if (!(resolution >= 0.0) || !std::isfinite(resolution)) bad("resolution", resolution, "must be 0 or > 0 [m]");
    if (!(recentre_margin >= 0.0 && recentre_margin < size / 2))
      bad("recentre_margin", recentre_margin, "must be in [0, size/2) [m]");
    pos("xy_goal_tolerance", xy_goal_tolerance);
    pos("yaw_goal_tolerance", yaw_goal_tolerance);
    pos("lookahead", lookahead);
    pos("progress_distance", progress_distance);
    if (!(progress_timeout >= 0.0) || !std::isfinite(progress_timeout))
      bad("progress_timeout", progress_timeout, "must be >= 0 [s]");
    pos("heading_gain", heading_gain);
    if (!(turn_in_place_angle > 0.0 && turn_in_place_angle <= harmonic::kPi))
      bad("turn_in_place_angle", turn_in_place_angle, "must be in (0, pi] [rad]");
    pos("slowdown_distance", slowdown_distance);
    if (!(min_vel_theta >= 0.0)) bad("min_vel_theta", min_vel_theta, "must be >= 0 [rad/s]");
    if (!(hit_lifetime >= 0.0) || !std::isfinite(hit_lifetime)) bad("hit_lifetime", hit_lifetime, "must be >= 0 [s]");
    if (!(hit_radius >= 0.0) || !std::isfinite(hit_radius)) bad("hit_radius", hit_radius, "must be >= 0 [m]");
    pos("turning_radius", turning_radius);
    pos("sensor_range", sensor_range);
    if (!(approach_clearance >= 0.0) || !std::isfinite(approach_clearance))
      bad("approach_clearance", approach_clearance, "must be >= 0 [m]");
    if (!(cone_margin >= 0.0 && cone_margin < harmonic::kPi / 2))
      bad("cone_margin", cone_margin, "must be in [0, pi/2) [rad]");
    if (approach && bias != steering::Preposition::kNone)
      throw std::invalid_argument(std::string("LocalWindowOptions.approach and bias exclude each other (bias ") +
                                  steering::toString(bias) + ")");
    newton.validate();
    if (approach_retries < 0) bad("approach_retries", approach_retries, "must be >= 0");
    limits.validate();
    solver.validate();
    descent.validate();
  }
};

enum class NavStatus {
  kIdle,         ///< no goal
  kRunning,      ///< driving (cmd valid)
  kWaiting,      ///< the field does not reach the robot yet (cmd zero; solve more)
  kReached,      ///< within xy and yaw tolerance (cmd zero)
  kUnreachable,  ///< goal outside the map, blocked, or not connected to the robot
  kNoProgress,   ///< the remaining path did not shrink for progress_timeout
};
inline const char* toString(NavStatus s) {
  switch (s) {
    case NavStatus::kIdle: return "idle";
    case NavStatus::kRunning: return "running";
    case NavStatus::kWaiting: return "waiting";
    case NavStatus::kReached: return "reached";
    case NavStatus::kUnreachable: return "unreachable";
    case NavStatus::kNoProgress: return "no_progress";
  }
  return "?";
}

struct NavStep {
  NavStatus status = NavStatus::kIdle;
  sim::Twist2D cmd;            ///< body twist (vx, wz), within the limits
  double heading = 0.0;        ///< [rad] steering direction (map frame), when running
  double remaining = 0.0;      ///< [m] along the global path to the goal
  bool recentred = false;      ///< the window moved in this step
  bool replanned = false;      ///< the global path was recomputed in this step
  bool blocked_by_hits = false;  ///< kWaiting because laser hits block the way (base stopping)
  /// approach: the filter's phase (kNoBias while the goal is not in open space)
  steering::ApproachPhase approach_phase = steering::ApproachPhase::kNoBias;
  std::string summary;         ///< what happened, or why not
};

class LocalWindow {
 public:
  LocalWindow(const CSpace& cspace, const LocalWindowOptions& options = {}) : options_(options) {
    options_.validate();
    setMap(cspace);
  }

  const LocalWindowOptions& options() const { return options_; }
  /// Replaces the options (validated); a goal in progress keeps going with them.
  void setOptions(const LocalWindowOptions& o) {
    o.validate();
    const bool rebuild = o.size != options_.size || o.resolution != options_.resolution ||
                         o.solver.method != options_.solver.method;
    const bool refilter = o.approach != options_.approach || o.turning_radius != options_.turning_radius ||
                          o.cone_margin != options_.cone_margin || o.lookahead != options_.lookahead;
    options_ = o;
    if (rebuild) solver_.reset(), window_valid_ = false, ++map_version_;
    if (refilter) resetFilter();
  }

  /// A new global C-space (map change): laser hits are dropped, the goal is kept and replanned
  /// at the next step().
  void setMap(const CSpace& cspace) {
    if (cspace.cls.empty()) throw std::invalid_argument("LocalWindow: empty C-space map");
    cls_ = cspace.cls;
    clearance_ = cspace.clearance;
    grow_ = cspace.grow_radius;
    hit_blocked_ = Grid<std::uint8_t>(cls_.info(), 0);
    hit_time_ = Grid<double>(cls_.info(), 0.0);
    search_ = std::make_unique<planning::GridSearch>(mask());
    static_search_.reset();
    window_valid_ = false;
    solver_.reset();
    path_dirty_ = true;
  }

  /// Sets the goal; plans the global path from the robot. kUnreachable (with the reason in
  /// the summary) when the goal is outside the map or not connected to the robot.
  NavStep setGoal(const Pose2D& goal, const Pose2D& robot, double t) {
    goal_ = goal;
    has_goal_ = true;
    xy_latched_ = false;
    waiting_for_hits_ = false;
    last_cmd_ = sim::Twist2D{};
    resetFilter();
    NavStep s;
    if (!replan(robot, s)) {
      if (options_.hit_lifetime > 0.0 && hitCells() > 0 && staticallyReachable(robot)) {
        // Blocked only by expiring laser hits: step() waits for them to clear.
        path_dirty_ = true;
        waiting_for_hits_ = true;
        next_replan_ = t + 0.25;
        wait_reason_ = s.summary;
        best_remaining_ = std::numeric_limits<double>::infinity();
        best_time_ = t;
        s.status = NavStatus::kWaiting;
        s.summary = "blocked by laser hits, waiting for them to clear: " + wait_reason_;
        s.blocked_by_hits = true;
        return s;
      }
      has_goal_ = false;
      return s;
    }
    best_remaining_ = remainingAlongPath(robot);
    best_time_ = t;
    s.status = NavStatus::kRunning;
    s.remaining = best_remaining_;
    s.summary = "global path of " + std::to_string(path_.size()) + " cells";
    return s;
  }
  void cancel() {
    has_goal_ = false;
    last_cmd_ = sim::Twist2D{};
  }

  /// A global path from elsewhere (e.g. the global_planner node's ~plan; map-frame points,
  /// robot to goal) to follow instead of the window's own Dijkstra path. Accepted when it
  /// starts within `start_tolerance` [m] of the robot, ends within xy_goal_tolerance of the
  /// goal, its points are cells of the global map chained 8-connected (repeats dropped), and
  /// every cell is free in the C-space with the laser hits (cells within the C-space radius of
  /// the robot excepted: it may stand in a margin). Else false with the reason in `why`, and
  /// the current path stays. When hits block it later, the window replans with its own
  /// Dijkstra (externalPath() becomes false).
  bool setGlobalPath(const std::vector<Pose2D>& points, const Pose2D& robot, std::string& why,
                     double start_tolerance = 0.3) {
    auto fail = [&why](const std::string& m) {
      why = m;
      return false;
    };
    if (!has_goal_) return fail("no goal");
    if (points.empty()) return fail("empty path");
    const GridInfo& gi = cls_.info();
    std::vector<Cell> cells;
    for (const Pose2D& p : points) {
      Cell c;
      if (!gi.worldToCell(p.x, p.y, c)) return fail("a point is outside the map");
      if (!cells.empty() && cells.back() == c) continue;
      if (!cells.empty() && (std::abs(c.x - cells.back().x) > 1 || std::abs(c.y - cells.back().y) > 1))
        return fail("not an 8-connected chain of map cells");
      cells.push_back(c);
    }
    const Pose2D first = gi.cellCentre(cells.front()), last = gi.cellCentre(cells.back());
    if (std::hypot(first.x - robot.x, first.y - robot.y) > start_tolerance)
      return fail("starts " + std::to_string(std::hypot(first.x - robot.x, first.y - robot.y)) + " m from the robot");
    if (std::hypot(last.x - goal_.x, last.y - goal_.y) > options_.xy_goal_tolerance)
      return fail("ends " + std::to_string(std::hypot(last.x - goal_.x, last.y - goal_.y)) + " m from the goal");
    for (const Cell& c : cells) {
      const Pose2D w = gi.cellCentre(c);
      if (globalBlocked(c) && std::hypot(w.x - robot.x, w.y - robot.y) > grow_ + gi.resolution)
        return fail("crosses a blocked cell at (" + std::to_string(w.x) + ", " + std::to_string(w.y) + ")");
    }
    setPath(cells);
    external_path_ = true;
    waiting_for_hits_ = false;
    best_remaining_ = std::min(best_remaining_, remainingAlongPath(robot));
    return true;
  }
  /// Whether the path followed came from setGlobalPath (false: the window's own Dijkstra).
  bool externalPath() const { return external_path_; }
  bool hasGoal() const { return has_goal_; }
  const Pose2D& goal() const { return goal_; }

  /// Enters laser hits (map frame points [m]) as obstacles grown by the C-space radius. Hits on
  /// or next to a known obstacle (clearance <= one cell) are ignored. Returns the number of
  /// cells newly blocked. `t` [s]: when they were seen (for hit_lifetime).
  std::size_t addHits(const std::vector<Pose2D>& points, double t = 0.0) {
    if (options_.hit_lifetime > 0.0 && t - last_expiry_ >= 0.25) expireHits(t);
    const GridInfo& gi = cls_.info();
    const double res = gi.resolution;
    const double hr = options_.hit_radius > 0.0 ? options_.hit_radius : grow_;
    const int rc = static_cast<int>(std::ceil(hr / res));
    std::vector<harmonic::CellChange> changes;
    std::size_t added = 0;
    bool window_changed = false;
    for (const Pose2D& p : points) {
      Cell h;
      if (!gi.worldToCell(p.x, p.y, h)) continue;
      if (!(clearance_[h] > res * 1.01)) continue;  // a known obstacle
      for (int dy = -rc; dy <= rc; ++dy)
        for (int dx = -rc; dx <= rc; ++dx) {
          if (std::hypot(dx, dy) * res > hr) continue;
          const Cell c{h.x + dx, h.y + dy};
          if (!gi.inBounds(c)) continue;
          hit_time_[c] = t;
          if (hit_blocked_[c]) continue;
          hit_blocked_[c] = 1;
          ++added;
          if (cls_[c] != cspace::kFree) continue;
          path_dirty_ = path_dirty_ || onPath(c);
          if (window_valid_ && markWindow(c, changes)) window_changed = true;
        }
    }
    if (window_changed) ++map_version_;
    if (added) search_->updateMask(mask());
    if (solver_ && !changes.empty()) {
      solver_->updateMap(changes);
      solved_ = false;
    }
    return added;
  }
  /// What addScan did.
  struct ScanUpdate {
    std::size_t added = 0;    ///< hit cells newly blocked by this scan's returns
    std::size_t cleared = 0;  ///< hit cells freed by this scan's beams passing through them
  };
  /// A whole laser scan: `hits` are the returns (map frame points), entered as by addHits;
  /// `misses` are the ends of the beams without a return (at range_max). Then, when
  /// `scan_clearing` is on, every beam's ray from `origin` (the laser, map frame) to its return
  /// or its end frees the laser-hit cells it passes through (costmap_2d's raytrace clearing: a
  /// moving obstacle that left stops blocking at once, not after hit_lifetime), except the
  /// cell where the beam ends and cells within the hit radius of any of this scan's returns
  /// (the margin of what is still seen, known obstacles' returns included). The static map's
  /// obstacles and margins are never freed. Freed cells are freed in the window with a warm
  /// start and the global plan is redone at the next step(), as when hits expire.
  ScanUpdate addScan(const Pose2D& origin, const std::vector<Pose2D>& hits, const std::vector<Pose2D>& misses,
                     double t = 0.0) {
    ScanUpdate u;
    u.added = addHits(hits, t);
    if (!options_.scan_clearing) return u;
    const GridInfo& gi = cls_.info();
    const double res = gi.resolution;
    const double hr = options_.hit_radius > 0.0 ? options_.hit_radius : grow_;
    const int rc = static_cast<int>(std::ceil(hr / res));
    // Stamp the cells within hr of this scan's returns: they are kept.
    if (scan_stamp_.size() != cls_.size()) scan_stamp_ = Grid<std::uint32_t>(gi, 0);
    if (++scan_id_ == 0) scan_stamp_.fill(0), scan_id_ = 1;
    for (const Pose2D& p : hits) {
      Cell h;
      if (!gi.worldToCell(p.x, p.y, h)) continue;
      for (int dy = -rc; dy <= rc; ++dy)
        for (int dx = -rc; dx <= rc; ++dx) {
          const Cell c{h.x + dx, h.y + dy};
          if (gi.inBounds(c) && std::hypot(dx, dy) * res <= hr) scan_stamp_[c] = scan_id_;
        }
    }
    std::vector<Cell> freed;
    auto trace = [&](const Pose2D& end) {
      double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
      gi.worldToGrid(origin.x, origin.y, x0, y0);
      gi.worldToGrid(end.x, end.y, x1, y1);
      forEachCellOnRay(x0, y0, x1, y1, gi.width, gi.height, [&](const Cell& c) {
        if (cls_[c] == cspace::kObstacle && clearance_[c] <= 0.0f) return false;  // a wall: the beam stops
        if (hit_blocked_[c] && scan_stamp_[c] != scan_id_) {
          hit_blocked_[c] = 0;
          freed.push_back(c);
        }
        return true;
      });
    };
    for (const Pose2D& p : hits) trace(p);
    for (const Pose2D& p : misses) trace(p);
    u.cleared = freed.size();
    if (!freed.empty()) freeHitCells(freed);
    return u;
  }
  /// Forgets all laser hits (the global plan is redone at the next step()).
  void clearHits() {
    hit_blocked_.fill(0);
    search_->updateMask(mask());
    window_valid_ = false;
    path_dirty_ = true;
  }
  std::size_t hitCells() const {
    return static_cast<std::size_t>(std::count(hit_blocked_.begin(), hit_blocked_.end(), 1));
  }

  /// Runs the solver within the budget (anytime; nothing to do when there is no window yet or
  /// the field has converged since the last change).
  harmonic::SolveResult solve(const harmonic::Budget& budget = {}) {
    if (!solver_) {
      harmonic::SolveResult r;
      r.status = harmonic::SolveStatus::kInvalidGoal;
      return r;
    }
    if (solved_) return last_solve_;
    last_solve_ = solver_->solve(budget);
    if (last_solve_.converged()) solved_ = true;
    field_ = solver_->logField();
    phi_.reset();
    field_version_ = map_version_;
    return last_solve_;
  }
  bool converged() const { return solved_; }
  const harmonic::SolveResult& lastSolve() const { return last_solve_; }

  /// One control step at the robot's pose (time t [s], dt [s] since the last command, for the
  /// acceleration limits): replans when hits block the path, recentres the window when the
  /// robot nears its edge, moves the sub-goal, checks the tolerances and progress, and steers.
  NavStep step(const Pose2D& robot, double t, double dt) {
    NavStep s;
    if (!has_goal_) {
      s.summary = "no goal";
      return s;
    }
    const double dgoal = std::hypot(goal_.x - robot.x, goal_.y - robot.y);
    if (dgoal <= options_.xy_goal_tolerance) xy_latched_ = true;
    if (xy_latched_ && dgoal > 2.0 * options_.xy_goal_tolerance) xy_latched_ = false;
    if (xy_latched_) {
      const double e = sim::wrapAngle(goal_.yaw - robot.yaw);
      if (options_.ignore_goal_yaw || std::abs(e) <= options_.yaw_goal_tolerance) {
        s.status = NavStatus::kReached;
        s.summary = "goal reached: " + std::to_string(dgoal) + " m, heading error " + std::to_string(e) + " rad";
        last_cmd_ = sim::Twist2D{};
        return s;
      }
      sim::Twist2D c;
      double w = options_.heading_gain * e;
      if (std::abs(w) < options_.min_vel_theta) w = std::copysign(options_.min_vel_theta, e);
      c.wz = w;
      s.cmd = limit(c, dt);
      s.status = NavStatus::kRunning;
      s.summary = "turning to the goal heading";
      return s;
    }
    if (options_.hit_lifetime > 0.0 && t - last_expiry_ >= 0.25) expireHits(t);
    if (shorter_possible_ && t >= next_shorter_replan_) {
      shorter_possible_ = false;
      next_shorter_replan_ = t + 0.25;
      path_dirty_ = true;
    }
    if (path_dirty_) {
      // Blocked only by laser hits that will expire (a moving obstacle on the goal or in a
      // passage): stop and wait for them to clear (replanning every 0.25 s), up to
      // progress_timeout.
      auto wait = [&](const std::string& why) {
        const bool timed_out = options_.progress_timeout > 0.0 && t - best_time_ > options_.progress_timeout;
        s.status = timed_out ? NavStatus::kNoProgress : NavStatus::kWaiting;
        s.summary = (timed_out ? "no progress: blocked for " + std::to_string(options_.progress_timeout) +
                                     " s by laser hits: "
                               : std::string("blocked by laser hits, waiting for them to clear: ")) + why;
        if (timed_out) {
          has_goal_ = false;
          last_cmd_ = sim::Twist2D{};
        } else {
          s.cmd = limit(sim::Twist2D{}, dt);
          s.blocked_by_hits = true;
        }
        return s;
      };
      if (waiting_for_hits_ && t < next_replan_) return wait(wait_reason_);
      if (!replan(robot, s)) {
        if (options_.hit_lifetime > 0.0 && hitCells() > 0 && staticallyReachable(robot)) {
          waiting_for_hits_ = true;
          next_replan_ = t + 0.25;
          wait_reason_ = s.summary;
          return wait(wait_reason_);
        }
        has_goal_ = false;
        last_cmd_ = sim::Twist2D{};
        return s;
      }
      waiting_for_hits_ = false;
      s.replanned = true;
      best_remaining_ = remainingAlongPath(robot);
      best_time_ = t;
    }
    if (!window_valid_ || nearEdge(robot)) {
      recentre(robot);
      s.recentred = true;
    }
    s.remaining = remainingAlongPath(robot);
    if (s.remaining < best_remaining_ - options_.progress_distance) {
      best_remaining_ = s.remaining;
      best_time_ = t;
    } else if (options_.progress_timeout > 0.0 && t - best_time_ > options_.progress_timeout) {
      s.status = NavStatus::kNoProgress;
      s.summary = "no progress: the remaining path (" + std::to_string(s.remaining) + " m) did not shrink by " +
                  std::to_string(options_.progress_distance) + " m in " + std::to_string(options_.progress_timeout) + " s";
      has_goal_ = false;
      last_cmd_ = sim::Twist2D{};
      return s;
    }
    updateSubGoal();
    if (!solver_ || field_.empty()) {
      s.status = NavStatus::kWaiting;
      s.summary = "no field yet";
      s.cmd = limit(sim::Twist2D{}, dt);
      return s;
    }
    if (!steeringHeading(robot, s)) {
      s.status = NavStatus::kWaiting;
      s.summary = "the field does not reach the robot yet";
      s.cmd = limit(sim::Twist2D{}, dt);
      return s;
    }
    const double e = sim::wrapAngle(s.heading - robot.yaw);
    sim::Twist2D c;
    c.wz = options_.heading_gain * e;
    if (std::abs(e) < options_.turn_in_place_angle)
      c.vx = options_.limits.max_vel_x * std::cos(e) * std::min(1.0, dgoal / options_.slowdown_distance);
    s.cmd = limit(c, dt);
    s.status = NavStatus::kRunning;
    s.summary = "steering";
    return s;
  }

  // --- state for display and tests
  const Grid<std::uint8_t>& windowMap() const { return window_cls_; }  ///< cspace classes
  const GridInfo& windowInfo() const { return window_cls_.info(); }
  bool windowValid() const { return window_valid_; }
  const Grid<double>& logField() const { return field_; }  ///< empty until the first solve
  /// Incremented whenever the window's cells change (laser hits in it, expiring hits,
  /// recentring, a rebuild); fieldMapVersion() is the version the field was last solved on
  /// (so a change is in the field once fieldMapVersion() >= the version after it).
  std::uint64_t windowMapVersion() const { return map_version_; }
  std::uint64_t fieldMapVersion() const { return field_version_; }
  /// phi = -log u of the window as a Field (+inf where u = 0); null before the first field.
  const fields::GridField* potentialField() {
    if (field_.empty()) return nullptr;
    if (!phi_) {
      Grid<double> phi = field_;
      for (double& v : phi) v = v > harmonic::kNegInf ? -v : std::numeric_limits<double>::infinity();
      phi_ = std::make_unique<fields::GridField>(std::move(phi));
    }
    return phi_.get();
  }
  /// The unit descent direction of phi at a window point (zero where phi is flat or not
  /// reached), as the control law would take it without bias: -grad for steepest, -B grad for
  /// modified Newton.
  steering::Vec2 descentDirection(const steering::Vec2& q) {
    const fields::GridField* f = potentialField();
    if (!f) return steering::Vec2::Zero();
    Cell k;
    if (!window_cls_.info().worldToCell(q.x(), q.y(), k) || !(field_[k] > harmonic::kNegInf))
      return steering::Vec2::Zero();
    return steering::lawDirection(options_.steering_law, f->sample(q), options_.newton);
  }
  /// Whether the goal counts as in open space for the approach strategy seen from q (see the
  /// file comment). Once the strategy has started (a bias phase), the clearance test is dropped
  /// (hysteresis: line of sight and range only), so that skirting the margin does not toggle it.
  bool openSpace(const steering::Vec2& q) const {
    if (!has_goal_) return false;
    const steering::Vec2 g(goal_.x, goal_.y);
    const double d = (g - q).norm();
    if (d > options_.sensor_range) return false;
    const GridInfo& gi = cls_.info();
    Cell c;
    const double need = filter_ && filter_->phase() != steering::ApproachPhase::kNoBias ? 0.0 : options_.approach_clearance;
    if (!gi.worldToCell(q.x(), q.y(), c) || !(clearance_[c] - grow_ >= need)) return false;
    const int n = std::max(1, static_cast<int>(std::ceil(d / (0.5 * gi.resolution))));
    for (int i = 0; i <= n; ++i) {
      const steering::Vec2 p = q + (g - q) * (static_cast<double>(i) / n);
      Cell k;
      if (!gi.worldToCell(p.x(), p.y(), k) || globalBlocked(k)) return false;
    }
    return true;
  }
  /// The ray traversal addScan uses (for tests): f(cell) for the grid cells the segment
  /// (x0, y0)-(x1, y1) [grid coordinates] passes through, clipped, the end cell excluded.
  template <class F>
  static void forEachCellOnRayForTest(double x0, double y0, double x1, double y1, int width, int height, F&& f) {
    forEachCellOnRay(x0, y0, x1, y1, width, height, std::forward<F>(f));
  }
  Cell subGoal() const { return subgoal_; }                ///< window cell held at u = 1
  bool subGoalIsGoal() const { return subgoal_is_goal_; }
  const std::vector<Cell>& globalPath() const { return path_; }  ///< global cells, robot to goal
  const GridInfo& globalInfo() const { return cls_.info(); }
  /// The global map with the laser hits: 0 free, else blocked.
  bool globalBlocked(const Cell& c) const { return cls_[c] != cspace::kFree || hit_blocked_[c]; }
  /// The field's path from the robot to the sub-goal (map frame points).
  std::vector<Pose2D> localPlan(const Pose2D& robot) const {
    std::vector<Pose2D> out;
    if (field_.empty()) return out;
    double gx = 0.0, gy = 0.0;
    window_cls_.info().worldToGrid(robot.x, robot.y, gx, gy);
    const harmonic::DescentResult d = harmonic::followGradient(field_, subgoal_, {gx, gy}, options_.descent);
    for (const auto& p : d.points) {
      Pose2D q;
      window_cls_.info().gridToWorld(p.x, p.y, q.x, q.y);
      out.push_back(q);
    }
    return out;
  }

 private:
  Grid<std::uint8_t> mask() const {
    Grid<std::uint8_t> m(cls_.info(), 0);
    for (std::size_t i = 0; i < m.size(); ++i) m[i] = cls_[i] == cspace::kFree && !hit_blocked_[i];
    return m;
  }
  // Frees the hit cells not seen for hit_lifetime; the window's cells there are freed with a
  // warm start (the global plan is redone: a shorter way may have opened).
  void expireHits(double t) {
    last_expiry_ = t;
    std::vector<Cell> freed;
    for (std::size_t i = 0; i < hit_blocked_.size(); ++i)
      if (hit_blocked_[i] && t - hit_time_[i] > options_.hit_lifetime) {
        hit_blocked_[i] = 0;
        freed.push_back(cls_.info().cellOf(i));
      }
    if (freed.empty()) return;
    freeHitCells(freed);
  }
  // Calls f(cell) for the cells of the global grid a segment passes through, from (x0, y0) to
  // (x1, y1) in grid coordinates (Amanatides-Woo traversal), clipped to the grid, the start
  // cell included and the end cell not (the beam's return is there); stops when f is false.
  template <class F>
  static void forEachCellOnRay(double x0, double y0, double x1, double y1, int width, int height, F&& f) {
    if (!std::isfinite(x0) || !std::isfinite(y0) || !std::isfinite(x1) || !std::isfinite(y1)) return;
    const double dx = x1 - x0, dy = y1 - y0;
    // Clip the parameter range [0, 1] to the grid (Liang-Barsky).
    double t0 = 0.0, t1 = 1.0;
    auto clip = [&](double p, double q) {
      if (p == 0.0) return q >= 0.0;
      const double r = q / p;
      if (p < 0.0) {
        if (r > t1) return false;
        if (r > t0) t0 = r;
      } else {
        if (r < t0) return false;
        if (r < t1) t1 = r;
      }
      return true;
    };
    if (!clip(-dx, x0) || !clip(dx, width - x0) || !clip(-dy, y0) || !clip(dy, height - y0)) return;
    const double sx = x0 + t0 * dx, sy = y0 + t0 * dy;
    auto cellAt = [&](double v, int n) { return std::min(n - 1, std::max(0, static_cast<int>(std::floor(v)))); };
    int cx = cellAt(sx, width), cy = cellAt(sy, height);
    const int ex = static_cast<int>(std::floor(x1)), ey = static_cast<int>(std::floor(y1));
    const int stepx = dx > 0 ? 1 : (dx < 0 ? -1 : 0), stepy = dy > 0 ? 1 : (dy < 0 ? -1 : 0);
    const double inf = std::numeric_limits<double>::infinity();
    const double tdx = stepx ? std::abs(1.0 / dx) : inf, tdy = stepy ? std::abs(1.0 / dy) : inf;
    double tmx = stepx > 0 ? t0 + (cx + 1 - sx) * tdx : (stepx < 0 ? t0 + (sx - cx) * tdx : inf);
    double tmy = stepy > 0 ? t0 + (cy + 1 - sy) * tdy : (stepy < 0 ? t0 + (sy - cy) * tdy : inf);
    const long max_cells = static_cast<long>(width) + height + 2;
    for (long n = 0; n <= max_cells; ++n) {
      if (cx == ex && cy == ey) return;  // the end cell: not passed through
      if (cx < 0 || cy < 0 || cx >= width || cy >= height) return;
      if (!f(Cell{cx, cy})) return;
      if (tmx < tmy) {
        if (tmx > t1) return;
        tmx += tdx;
        cx += stepx;
      } else {
        if (tmy > t1) return;
        tmy += tdy;
        cy += stepy;
      }
    }
  }
  // Hit cells just freed (hit_blocked_ already 0): the window's cells there are freed with a
  // warm start. A wait for hits replans at the next step() (ending its 0.25 s pause); the
  // window's own path is redone (a shorter way may have opened) at most every 0.25 s; a path
  // from setGlobalPath stays (freeing cells cannot block it).
  void freeHitCells(const std::vector<Cell>& freed) {
    search_->updateMask(mask());
    if (waiting_for_hits_) {
      path_dirty_ = true;
      next_replan_ = -std::numeric_limits<double>::infinity();
    } else if (!external_path_) {
      shorter_possible_ = true;
    }
    if (!window_valid_) return;
    std::vector<harmonic::CellChange> changes;
    const GridInfo& wi = window_cls_.info();
    for (const Cell& c : freed) {
      const Pose2D w = cls_.info().cellCentre(c);
      Cell k, g;
      if (!wi.worldToCell(w.x, w.y, k) || window_cls_[k] == cspace::kFree) continue;
      const Pose2D kc = wi.cellCentre(k);
      if (!cls_.info().worldToCell(kc.x, kc.y, g) || globalBlocked(g)) continue;
      window_cls_[k] = cspace::kFree;
      changes.push_back({k, false});
    }
    if (!changes.empty()) ++map_version_;
    if (solver_ && !changes.empty()) {
      solver_->updateMap(changes);
      solved_ = false;
    }
  }
  // Whether the goal is connected to the robot on the map without the laser hits.
  bool staticallyReachable(const Pose2D& robot) {
    Cell r, g;
    const GridInfo& gi = cls_.info();
    if (!gi.worldToCell(robot.x, robot.y, r) || !gi.worldToCell(goal_.x, goal_.y, g)) return false;
    if (!static_search_) {
      Grid<std::uint8_t> m(gi, 0);
      for (std::size_t i = 0; i < m.size(); ++i) m[i] = cls_[i] == cspace::kFree;
      static_search_ = std::make_unique<planning::GridSearch>(m);
    }
    planning::GridSearchOptions o;
    o.clear_start = true;
    return static_search_->dijkstra(r, g, o).found();
  }
  bool onPath(const Cell& c) const {
    for (const Cell& p : path_)
      if (p == c) return true;
    return false;
  }
  sim::Twist2D limit(const sim::Twist2D& c, double dt) {
    sim::KinematicsOptions k = options_.limits;
    k.model = sim::DriveModel::kDifferential;
    k.min_vel_x = 0.0;
    last_cmd_ = sim::limitTwist(c, last_cmd_, k, dt);
    return last_cmd_;
  }

  bool replan(const Pose2D& robot, NavStep& s) {
    const GridInfo& gi = cls_.info();
    Cell g, r;
    s.status = NavStatus::kUnreachable;
    if (!gi.worldToCell(goal_.x, goal_.y, g)) {
      s.summary = "unreachable: the goal is outside the map";
      return false;
    }
    if (!gi.worldToCell(robot.x, robot.y, r)) {
      s.summary = "unreachable: the robot is outside the map";
      return false;
    }
    if (cls_[g] != cspace::kFree) {
      s.summary = "unreachable: the goal is in an obstacle or its margin (C-space radius " + std::to_string(grow_) + " m)";
      return false;
    }
    planning::GridSearchOptions o;
    o.clear_start = true;
    planning::GridPlan p = search_->dijkstra(r, g, o);
    if (!p.found() && hitCells() > 0) {
      // The robot may stand inside the grown margin of hits (an obstacle that stopped beside
      // it): plan once more without the hit cells within one margin of the robot, so that the
      // global path leads away; the window's field still keeps the robot off them.
      Grid<std::uint8_t> m = mask();
      const double res = gi.resolution;
      const int rc = static_cast<int>(std::ceil((grow_ + 2.0 * res) / res));
      for (int dy = -rc; dy <= rc; ++dy)
        for (int dx = -rc; dx <= rc; ++dx) {
          const Cell c{r.x + dx, r.y + dy};
          if (gi.inBounds(c) && hit_blocked_[c] && cls_[c] == cspace::kFree &&
              std::hypot(dx, dy) * res <= grow_ + 2.0 * res)
            m[c] = 1;
        }
      search_->updateMask(m);
      p = search_->dijkstra(r, g, o);
      search_->updateMask(mask());
    }
    if (!p.found()) {
      s.summary = std::string("unreachable: the goal is not connected to the robot in the C-space map") +
                  (hitCells() ? " (with " + std::to_string(hitCells()) + " laser-hit cells)" : "") + ": " + p.summary;
      return false;
    }
    setPath(p.cells);
    external_path_ = false;
    return true;
  }

  void setPath(const std::vector<Cell>& cells) {
    path_ = cells;
    cum_.assign(path_.size(), 0.0);
    for (std::size_t i = path_.size() - 1; i-- > 0;)
      cum_[i] = cum_[i + 1] + std::hypot(path_[i + 1].x - path_[i].x, path_[i + 1].y - path_[i].y) * cls_.info().resolution;
    path_index_ = 0;
    path_dirty_ = false;
    shorter_possible_ = false;
  }

  double remainingAlongPath(const Pose2D& robot) {
    const GridInfo& gi = cls_.info();
    double best = std::numeric_limits<double>::infinity();
    std::size_t bi = path_index_;
    for (std::size_t i = path_index_; i < path_.size(); ++i) {
      const Pose2D c = gi.cellCentre(path_[i]);
      const double d = std::hypot(c.x - robot.x, c.y - robot.y);
      if (d <= best) best = d, bi = i;
      if (d > best + 2.0 * options_.size) break;  // far past the robot
    }
    path_index_ = bi;
    return best + cum_[bi];
  }

  bool nearEdge(const Pose2D& robot) const {
    const GridInfo& wi = window_cls_.info();
    double gx = 0.0, gy = 0.0;
    wi.worldToGrid(robot.x, robot.y, gx, gy);
    const double m = options_.recentre_margin / wi.resolution;
    return gx < m || gy < m || gx > wi.width - m || gy > wi.height - m;
  }

  // The window cell containing the centre of global cell c becomes blocked.
  // Returns whether the window changed.
  bool markWindow(const Cell& c, std::vector<harmonic::CellChange>& changes) {
    const Pose2D w = cls_.info().cellCentre(c);
    Cell k;
    if (!window_cls_.info().worldToCell(w.x, w.y, k) || window_cls_[k] != cspace::kFree) return false;
    window_cls_[k] = cspace::kObstacle;
    if (k == subgoal_) {  // the sub-goal itself: rebuild with a new one
      solver_.reset();
      return true;
    }
    changes.push_back({k, true});
    return true;
  }

  void recentre(const Pose2D& robot) {
    const GridInfo& gi = cls_.info();
    const double res = options_.resolution > 0.0 ? options_.resolution : gi.resolution;
    const int n = std::max(3, static_cast<int>(std::lround(options_.size / res)));
    double gx = 0.0, gy = 0.0;
    gi.worldToGrid(robot.x, robot.y, gx, gy);
    // Lower-left corner on a global cell corner, the robot near the centre.
    const double half = 0.5 * n * res / gi.resolution;
    const double ox = std::floor(gx - half + 0.5), oy = std::floor(gy - half + 0.5);
    GridInfo wi;
    wi.width = n;
    wi.height = n;
    wi.resolution = res;
    gi.gridToWorld(ox, oy, wi.origin.x, wi.origin.y);
    wi.origin.yaw = gi.origin.yaw;
    window_cls_ = Grid<std::uint8_t>(wi, cspace::kObstacle);
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const Pose2D w = wi.cellCentre(Cell{x, y});
        Cell c;
        if (gi.worldToCell(w.x, w.y, c) && !globalBlocked(c)) window_cls_(x, y) = cspace::kFree;
      }
    window_valid_ = true;
    solver_.reset();
    field_ = Grid<double>();
    phi_.reset();
    ++map_version_;
  }

  // The goal's window cell when it lies inside, else where the global path leaves the window,
  // on the border ring; (re)builds the solver when it changed.
  void updateSubGoal() {
    const GridInfo& wi = window_cls_.info();
    const GridInfo& gi = cls_.info();
    Cell target;
    bool is_goal = wi.worldToCell(goal_.x, goal_.y, target);
    if (!is_goal) {
      std::size_t j = path_index_;
      Cell last;
      bool have = false;
      for (; j < path_.size(); ++j) {
        const Pose2D c = gi.cellCentre(path_[j]);
        Cell k;
        if (!wi.worldToCell(c.x, c.y, k)) break;
        last = k;
        have = true;
      }
      if (!have) {  // the robot's path cell is outside the window (should not happen): centre
        target = Cell{wi.width / 2, wi.height / 2};
      } else {
        target = last;
        if (j < path_.size() && j > 0) {
          // A window coarser than the map: push the cell outward along the exit step until it
          // is on the border ring (with equal resolutions it already is).
          const int sx = (path_[j].x > path_[j - 1].x) - (path_[j].x < path_[j - 1].x);
          const int sy = (path_[j].y > path_[j - 1].y) - (path_[j].y < path_[j - 1].y);
          auto onRing = [&](const Cell& c) {
            return c.x == 0 || c.y == 0 || c.x == wi.width - 1 || c.y == wi.height - 1;
          };
          while (!onRing(target) && window_cls_(target.x + sx, target.y + sy) == cspace::kFree) {
            target.x += sx;
            target.y += sy;
          }
        }
      }
    }
    if (window_cls_[target] != cspace::kFree) target = nearestFree(target);
    if (solver_ && target == subgoal_) return;
    subgoal_ = target;
    subgoal_is_goal_ = is_goal;
    solver_ = std::make_unique<harmonic::HarmonicSolver>(window_cls_, subgoal_, options_.solver);
    solved_ = false;
    field_ = solver_->logField();
    phi_.reset();
  }

  Cell nearestFree(const Cell& c) const {
    const GridInfo& wi = window_cls_.info();
    Cell best = c;
    double bd = std::numeric_limits<double>::infinity();
    for (int y = 0; y < wi.height; ++y)
      for (int x = 0; x < wi.width; ++x)
        if (window_cls_(x, y) == cspace::kFree) {
          const double d = std::hypot(x - c.x, y - c.y);
          if (d < bd) bd = d, best = Cell{x, y};
        }
    return best;
  }

  void resetFilter() {
    filter_.reset();
    have_last_robot_ = false;
    approach_tries_ = 0;
  }

  // The heading to steer (map frame) into s.heading; s.approach_phase. False when the field does
  // not reach the robot.
  bool steeringHeading(const Pose2D& robot, NavStep& s) {
    const double moved = have_last_robot_ ? std::hypot(robot.x - last_robot_.x, robot.y - last_robot_.y) : 0.0;
    last_robot_ = robot;
    have_last_robot_ = true;
    double hx = 0.0, hy = 0.0;
    const bool newton = options_.steering_law == steering::Law::kModifiedNewton;
    if (!(newton ? newtonPoint(robot, hx, hy) : steeringPoint(robot, hx, hy))) return false;
    s.heading = std::atan2(hy - robot.y, hx - robot.x);
    if (!options_.approach && options_.bias == steering::Preposition::kNone) return true;
    const fields::GridField* f = potentialField();
    const steering::Vec2 q(robot.x, robot.y);
    Cell k;
    if (!f || !window_cls_.info().worldToCell(robot.x, robot.y, k) || !(field_[k] > harmonic::kNegInf))
      return true;  // on a margin cell: back onto the field first
    const steering::Vec2 g = f->sample(q).gradient;
    if (options_.bias != steering::Preposition::kNone) {
      steering::BiasOptions bo;
      bo.cone_margin = options_.cone_margin;
      const steering::Vec2 d = steering::biasedDirection(g, options_.bias, bo);
      if (d.norm() > 0.0) s.heading = steering::headingOf(d);
      return true;
    }
    if (approach_tries_ > options_.approach_retries) return true;  // given up: the law steers
    if (filter_) s.approach_phase = filter_->phase();
    if (!openSpace(q)) return true;  // no bias: the law steers (the filter keeps its phase)
    if (filter_ && (filter_->phase() == steering::ApproachPhase::kTurning ||
                    filter_->phase() == steering::ApproachPhase::kAligned)) {
      // Missed: past the goal along the approach line (more than the xy tolerance) without
      // reaching it. Start the strategy again, at most approach_retries times, then no bias.
      const steering::Vec2 u = steering::unitAt(goal_.yaw);
      if (u.dot(q - steering::Vec2(goal_.x, goal_.y)) > options_.xy_goal_tolerance) {
        filter_.reset();
        if (++approach_tries_ > options_.approach_retries) {
          s.approach_phase = steering::ApproachPhase::kNoBias;
          return true;
        }
      }
    }
    if (!filter_)
      filter_ = std::make_unique<steering::ApproachFilter>(steering::Vec2(goal_.x, goal_.y), goal_.yaw,
                                                           options_.approachOptions());
    const steering::Vec2 d = filter_->direction(q, g, moved);
    s.approach_phase = filter_->phase();
    if (d.norm() > 0.0) s.heading = steering::headingOf(d);
    return true;
  }

  // Modified Newton: the law rolled out from the robot over phi for `lookahead` (half-cell
  // steps, on cells the field reaches); its end point. Off the field: as steeringPoint.
  bool newtonPoint(const Pose2D& robot, double& hx, double& hy) {
    const GridInfo& wi = window_cls_.info();
    const fields::GridField* f = potentialField();
    Cell k;
    if (!f || !wi.worldToCell(robot.x, robot.y, k) || !(field_[k] > harmonic::kNegInf))
      return steeringPoint(robot, hx, hy);
    steering::RolloutOptions ro;
    ro.law = steering::Law::kModifiedNewton;
    ro.newton = options_.newton;
    ro.step = 0.5 * wi.resolution;
    ro.goal_tolerance = 0.5 * wi.resolution;
    ro.max_steps = std::max(1, static_cast<int>(std::ceil(options_.lookahead / ro.step)));
    const Pose2D sg = wi.cellCentre(subgoal_);
    const Grid<double>& field = field_;
    const steering::RolloutResult r = steering::rollout(
        *f, steering::Vec2(robot.x, robot.y), steering::Vec2(sg.x, sg.y), ro, [&wi, &field](const steering::Vec2& p) {
          Cell c;
          return wi.worldToCell(p.x(), p.y(), c) && field[c] > harmonic::kNegInf;
        });
    if (r.path.size() < 2) return steeringPoint(robot, hx, hy);
    hx = r.path.back().x();
    hy = r.path.back().y();
    return true;
  }

  // The point `lookahead` along the field's path from the robot (map frame). When the robot's
  // cell is outside the field (a margin cell), the nearest cell the field reaches.
  bool steeringPoint(const Pose2D& robot, double& hx, double& hy) const {
    const GridInfo& wi = window_cls_.info();
    double gx = 0.0, gy = 0.0;
    wi.worldToGrid(robot.x, robot.y, gx, gy);
    const int cx = static_cast<int>(std::floor(gx)), cy = static_cast<int>(std::floor(gy));
    if (!(harmonic::detail::logAt(field_, cx, cy) > harmonic::kNegInf)) {
      double bd = std::numeric_limits<double>::infinity();
      for (int dy = -3; dy <= 3; ++dy)
        for (int dx = -3; dx <= 3; ++dx)
          if (harmonic::detail::logAt(field_, cx + dx, cy + dy) > harmonic::kNegInf && std::hypot(dx, dy) < bd) {
            bd = std::hypot(dx, dy);
            wi.gridToWorld(cx + dx + 0.5, cy + dy + 0.5, hx, hy);
          }
      return std::isfinite(bd);
    }
    harmonic::DescentOptions o = options_.descent;
    const double cells = options_.lookahead / wi.resolution;
    o.max_steps = std::max(1L, static_cast<long>(std::ceil(cells / o.step)) * 2);
    const harmonic::DescentResult d = harmonic::followGradient(field_, subgoal_, {gx, gy}, o);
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

  LocalWindowOptions options_;
  Grid<std::uint8_t> cls_;
  Grid<float> clearance_;
  double grow_ = 0.0;
  Grid<std::uint8_t> hit_blocked_;
  Grid<double> hit_time_;
  Grid<std::uint32_t> scan_stamp_;  // addScan: cells within the hit radius of scan scan_id_'s returns
  std::uint32_t scan_id_ = 0;
  double last_expiry_ = -std::numeric_limits<double>::infinity();
  std::unique_ptr<planning::GridSearch> search_, static_search_;
  double next_replan_ = -std::numeric_limits<double>::infinity();
  bool shorter_possible_ = false;  // hit cells were freed: the own path may shorten
  double next_shorter_replan_ = -std::numeric_limits<double>::infinity();
  bool waiting_for_hits_ = false;
  std::string wait_reason_;
  Pose2D goal_;
  bool has_goal_ = false, xy_latched_ = false, path_dirty_ = true, external_path_ = false;
  std::vector<Cell> path_;
  std::vector<double> cum_;
  std::size_t path_index_ = 0;
  double best_remaining_ = 0.0, best_time_ = 0.0;
  Grid<std::uint8_t> window_cls_;
  bool window_valid_ = false;
  Cell subgoal_;
  bool subgoal_is_goal_ = false;
  std::unique_ptr<harmonic::HarmonicSolver> solver_;
  bool solved_ = false;
  harmonic::SolveResult last_solve_;
  Grid<double> field_;
  std::unique_ptr<fields::GridField> phi_;  // -log u of field_, built on demand
  std::uint64_t map_version_ = 0, field_version_ = 0;
  std::unique_ptr<steering::ApproachFilter> filter_;
  int approach_tries_ = 0;
  Pose2D last_robot_;
  bool have_last_robot_ = false;
  sim::Twist2D last_cmd_;
};

}  // namespace navigation
}  // namespace harmonic_nav
