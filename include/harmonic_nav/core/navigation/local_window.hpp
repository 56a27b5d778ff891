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
#include "harmonic_nav/core/navigation/hit_layer.hpp"
#include "harmonic_nav/core/navigation/steering_controller.hpp"
#include "harmonic_nav/core/navigation/window_field.hpp"
#include "harmonic_nav/core/planning/dijkstra.hpp"
#include "harmonic_nav/core/kinematics.hpp"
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
  double min_vel_theta = 0.2;  ///< [rad/s] smallest turn rate when turning to the goal yaw, >= 0
  KinematicsOptions limits;   ///< max_vel_x, max_vel_theta, acc_lim_* (min_vel_x unused)
  /// kSteepestDescent: the interpolated-gradient follower; kModifiedNewton: the modified-Newton
  /// law rolled out for `lookahead` on phi = -log u (delta in `newton`).
  steering::Law steering_law = steering::Law::kSteepestDescent;
  steering::ModifiedNewtonOptions newton;
  bool approach = false;           ///< the goal's yaw is the required approach heading (seed 000)
  /// [m] approach: the bias turns at most distance / radius, > 0
  double turning_radius = steering::ApproachOptions::kDefaultTurningRadius;
  double sensor_range = 2.0;       ///< [m] approach: open space only with the goal this near, > 0
  /// [m] approach: open space only where the robot is at least this far beyond the C-space
  /// margin from the static obstacles (the seed's room-to-turn test), >= 0.
  double approach_clearance = 0.05;
  double cone_margin =
      10.0 * harmonic::kPi / 180;  ///< [rad] kept from the equipotentials, [0, pi/2)
  steering::Preposition bias =
      steering::Preposition::kNone;  ///< whole-path bias; not with approach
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
    if (!(resolution >= 0.0) || !std::isfinite(resolution))
      bad("resolution", resolution, "must be 0 or > 0 [m]");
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
    if (!(hit_lifetime >= 0.0) || !std::isfinite(hit_lifetime))
      bad("hit_lifetime", hit_lifetime, "must be >= 0 [s]");
    if (!(hit_radius >= 0.0) || !std::isfinite(hit_radius))
      bad("hit_radius", hit_radius, "must be >= 0 [m]");
    pos("turning_radius", turning_radius);
    pos("sensor_range", sensor_range);
    if (!(approach_clearance >= 0.0) || !std::isfinite(approach_clearance))
      bad("approach_clearance", approach_clearance, "must be >= 0 [m]");
    if (!(cone_margin >= 0.0 && cone_margin < harmonic::kPi / 2))
      bad("cone_margin", cone_margin, "must be in [0, pi/2) [rad]");
    if (approach && bias != steering::Preposition::kNone)
      throw std::invalid_argument(
          std::string("LocalWindowOptions.approach and bias exclude each other (bias ") +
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
  Twist2D cmd;            ///< body twist (vx, wz), within the limits
  double heading = 0.0;        ///< [rad] steering direction (map frame), when running
  double remaining = 0.0;      ///< [m] along the global path to the goal
  bool recentred = false;      ///< the window moved in this step
  bool replanned = false;      ///< the global path was recomputed in this step
  bool blocked_by_hits = false;  ///< kWaiting because laser hits block the way (base stopping)
  /// approach: the filter's phase (kNoBias while the goal is not in open space)
  steering::ApproachPhase approach_phase = steering::ApproachPhase::kNoBias;
  std::string summary;         ///< what happened, or why not
};

// The coordinator: the parts it holds, each with one job, are
//   HitLayer (hit_layer.hpp): the laser hits in the global grid, ray clearing and expiry;
//   WindowField (window_field.hpp): the window, its sub-goal and the harmonic solver's field;
//   SteeringController (steering_controller.hpp): steering, twist limits and goal checks;
// and it keeps the global path itself (Dijkstra on the global map with the hits, replanned when
// hits block it, or a path from setGlobalPath) and the wait for expiring hits.
class LocalWindow {
 public:
  LocalWindow(const CSpace& cspace, const LocalWindowOptions& options = {}) : options_(options) {
    options_.validate();
    applyOptions();
    setMap(cspace);
  }

  const LocalWindowOptions& options() const { return options_; }
  /// Replaces the options (validated); a goal in progress keeps going with them.
  void setOptions(const LocalWindowOptions& o) {
    o.validate();
    const bool rebuild = o.size != options_.size || o.resolution != options_.resolution ||
                         o.solver.method != options_.solver.method ||
                         o.solver.kernel != options_.solver.kernel;
    const bool refilter =
        o.approach != options_.approach || o.turning_radius != options_.turning_radius ||
        o.cone_margin != options_.cone_margin || o.lookahead != options_.lookahead;
    options_ = o;
    applyOptions();
    if (rebuild) field_.rebuild();
    if (refilter) ctl_.resetFilter();
  }

  /// A new global C-space (map change): laser hits are dropped, the goal is kept and replanned
  /// at the next step().
  void setMap(const CSpace& cspace) {
    if (cspace.cls.empty()) throw std::invalid_argument("LocalWindow: empty C-space map");
    hits_.setMap(cspace);
    search_ = std::make_unique<planning::GridSearch>(hits_.mask());
    static_search_.reset();
    field_.drop();
    path_dirty_ = true;
  }

  /// Sets the goal; plans the global path from the robot. kUnreachable (with the reason in
  /// the summary) when the goal is outside the map or not connected to the robot.
  NavStep setGoal(const Pose2D& goal, const Pose2D& robot, double t) {
    goal_ = goal;
    has_goal_ = true;
    waiting_for_hits_ = false;
    ctl_.reset();
    NavStep s;
    if (!replan(robot, s)) {
      if (options_.hit_lifetime > 0.0 && hitCells() > 0 && staticallyReachable(robot)) {
        // Blocked only by expiring laser hits: step() waits for them to clear.
        path_dirty_ = true;
        waiting_for_hits_ = true;
        next_replan_ = t + 0.25;
        wait_reason_ = s.summary;
        ctl_.restartProgress(std::numeric_limits<double>::infinity(), t);
        s.status = NavStatus::kWaiting;
        s.summary = "blocked by laser hits, waiting for them to clear: " + wait_reason_;
        s.blocked_by_hits = true;
        return s;
      }
      has_goal_ = false;
      return s;
    }
    s.remaining = remainingAlongPath(robot);
    ctl_.restartProgress(s.remaining, t);
    s.status = NavStatus::kRunning;
    s.summary = "global path of " + std::to_string(path_.size()) + " cells";
    return s;
  }
  void cancel() {
    has_goal_ = false;
    ctl_.stop();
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
    const GridInfo& gi = hits_.info();
    std::vector<Cell> cells;
    for (const Pose2D& p : points) {
      Cell c;
      if (!gi.worldToCell(p.x, p.y, c)) return fail("a point is outside the map");
      if (!cells.empty() && cells.back() == c) continue;
      if (!cells.empty() &&
          (std::abs(c.x - cells.back().x) > 1 || std::abs(c.y - cells.back().y) > 1))
        return fail("not an 8-connected chain of map cells");
      cells.push_back(c);
    }
    const Pose2D first = gi.cellCentre(cells.front()), last = gi.cellCentre(cells.back());
    if (std::hypot(first.x - robot.x, first.y - robot.y) > start_tolerance)
      return fail("starts " + std::to_string(std::hypot(first.x - robot.x, first.y - robot.y)) +
                  " m from the robot");
    if (std::hypot(last.x - goal_.x, last.y - goal_.y) > options_.xy_goal_tolerance)
      return fail("ends " + std::to_string(std::hypot(last.x - goal_.x, last.y - goal_.y)) +
                  " m from the goal");
    for (const Cell& c : cells) {
      const Pose2D w = gi.cellCentre(c);
      if (globalBlocked(c) &&
          std::hypot(w.x - robot.x, w.y - robot.y) > hits_.growRadius() + gi.resolution)
        return fail("crosses a blocked cell at (" + std::to_string(w.x) + ", " +
                    std::to_string(w.y) + ")");
    }
    setPath(cells);
    external_path_ = true;
    waiting_for_hits_ = false;
    ctl_.notePath(remainingAlongPath(robot));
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
    expireHits(t);
    const HitLayer::Added a = hits_.add(points, t);
    std::vector<Pose2D> centres;
    for (const Cell& c : a.cells) {
      path_dirty_ = path_dirty_ || onPath(c);
      centres.push_back(hits_.info().cellCentre(c));
    }
    field_.blockAt(centres);
    if (a.count) search_->updateMask(hits_.mask());
    return a.count;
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
  ScanUpdate addScan(const Pose2D& origin, const std::vector<Pose2D>& hits,
                     const std::vector<Pose2D>& misses, double t = 0.0) {
    ScanUpdate u;
    u.added = addHits(hits, t);
    const std::vector<Cell> freed = hits_.clearAlongBeams(origin, hits, misses);
    u.cleared = freed.size();
    if (!freed.empty()) freeHitCells(freed);
    return u;
  }
  /// Forgets all laser hits (the global plan is redone at the next step()).
  void clearHits() {
    hits_.clear();
    search_->updateMask(hits_.mask());
    field_.invalidate();
    path_dirty_ = true;
  }
  /// Frees the laser hits outside the square of side `side` [m] centred on `centre` (a
  /// recovery's reset_distance); returns how many cells it freed.
  std::size_t clearHitsOutside(const Pose2D& centre, double side) {
    const std::vector<Cell> freed = hits_.clearOutside(centre.x, centre.y, side);
    if (!freed.empty()) freeHitCells(freed), path_dirty_ = true;
    return freed.size();
  }
  /// Whether the current goal is connected to the robot on the map without the laser hits (a
  /// failure that clearing them could mend).
  bool reachableWithoutHits(const Pose2D& robot) { return staticallyReachable(robot); }
  std::size_t hitCells() const { return hits_.count(); }
  const HitLayer& hitLayer() const { return hits_; }  ///< the C-space with the laser hits

  /// Runs the solver within the budget (anytime; nothing to do when there is no window yet or
  /// the field has converged since the last change).
  harmonic::SolveResult solve(const harmonic::Budget& budget = {}) { return field_.solve(budget); }
  bool converged() const { return field_.converged(); }
  const harmonic::SolveResult& lastSolve() const { return field_.lastSolve(); }

  /// One control step at the robot's pose (time t [s], dt [s] since the last command, for the
  /// acceleration limits): replans when hits block the path, recentres the window when the
  /// robot nears its edge, moves the sub-goal, checks the tolerances and progress, and steers.
  NavStep step(const Pose2D& robot, double t, double dt) {
    NavStep s;
    if (!has_goal_) {
      s.summary = "no goal";
      return s;
    }
    const SteeringController::Arrival a = ctl_.arrive(goal_, robot, dt);
    if (a.at_goal) {
      if (a.reached) {
        s.status = NavStatus::kReached;
        s.summary = "goal reached: " + std::to_string(a.distance) + " m, heading error " +
                    std::to_string(a.yaw_error) + " rad";
        return s;
      }
      s.cmd = a.cmd;
      s.status = NavStatus::kRunning;
      s.summary = "turning to the goal heading";
      return s;
    }
    expireHits(t);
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
        const bool timed_out = ctl_.timedOut(t);
        s.status = timed_out ? NavStatus::kNoProgress : NavStatus::kWaiting;
        s.summary =
            (timed_out ? "no progress: blocked for " + std::to_string(options_.progress_timeout) +
                             " s by laser hits: "
                       : std::string("blocked by laser hits, waiting for them to clear: ")) +
            why;
        if (timed_out) {
          has_goal_ = false;
          ctl_.stop();
        } else {
          s.cmd = ctl_.limit(Twist2D{}, dt);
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
        ctl_.stop();
        return s;
      }
      waiting_for_hits_ = false;
      s.replanned = true;
      ctl_.restartProgress(remainingAlongPath(robot), t);
    }
    if (!field_.valid() || field_.nearEdge(robot)) {
      field_.recentre(robot, hits_.info(), BlockedAt{hits_});
      s.recentred = true;
    }
    s.remaining = remainingAlongPath(robot);
    if (!ctl_.progress(s.remaining, t)) {
      s.status = NavStatus::kNoProgress;
      s.summary = "no progress: the remaining path (" + std::to_string(s.remaining) +
                  " m) did not shrink by " + std::to_string(options_.progress_distance) + " m in " +
                  std::to_string(options_.progress_timeout) + " s";
      has_goal_ = false;
      ctl_.stop();
      return s;
    }
    field_.setSubGoal(goal_, path_, path_index_, hits_.info());
    if (!field_.hasSolver() || field_.logField().empty()) {
      s.status = NavStatus::kWaiting;
      s.summary = "no field yet";
      s.cmd = ctl_.limit(Twist2D{}, dt);
      return s;
    }
    const SteeringController::Steer st = ctl_.steer(goal_, robot, field_, hits_, dt);
    s.cmd = st.cmd;
    if (!st.reaches) {
      s.status = NavStatus::kWaiting;
      s.summary = "the field does not reach the robot yet";
      return s;
    }
    s.heading = st.heading;
    s.approach_phase = st.approach_phase;
    s.status = NavStatus::kRunning;
    s.summary = "steering";
    return s;
  }

  // --- state for display and tests
  const Grid<std::uint8_t>& windowMap() const { return field_.map(); }  ///< cspace classes
  const GridInfo& windowInfo() const { return field_.info(); }
  bool windowValid() const { return field_.valid(); }
  const Grid<double>& logField() const {
    return field_.logField();
  }  ///< empty until the first solve
  /// Incremented whenever the window's cells change (laser hits in it, expiring hits,
  /// recentring, a rebuild); fieldMapVersion() is the version the field was last solved on
  /// (so a change is in the field once fieldMapVersion() >= the version after it).
  std::uint64_t windowMapVersion() const { return field_.mapVersion(); }
  std::uint64_t fieldMapVersion() const { return field_.fieldVersion(); }
  /// phi = -log u of the window as a Field (+inf where u = 0); null before the first field.
  const fields::GridField* potentialField() { return field_.potentialField(); }
  /// The unit descent direction of phi at a window point (zero where phi is flat or not
  /// reached), as the control law would take it without bias: -grad for steepest, -B grad for
  /// modified Newton.
  steering::Vec2 descentDirection(const steering::Vec2& q) { return field_.descentDirection(q); }
  /// Whether the goal counts as in open space for the approach strategy seen from q (see the
  /// file comment). Once the strategy has started (a bias phase), the clearance test is dropped
  /// (hysteresis: line of sight and range only), so that skirting the margin does not toggle it.
  bool openSpace(const steering::Vec2& q) const {
    return has_goal_ && ctl_.openSpace(goal_, q, hits_);
  }
  Cell subGoal() const { return field_.subGoal(); }  ///< window cell held at u = 1
  bool subGoalIsGoal() const { return field_.subGoalIsGoal(); }
  const std::vector<Cell>& globalPath() const { return path_; }  ///< global cells, robot to goal
  const GridInfo& globalInfo() const { return hits_.info(); }
  /// The global map with the laser hits: 0 free, else blocked.
  bool globalBlocked(const Cell& c) const { return hits_.blocked(c); }
  /// The field's path from the robot to the sub-goal (map frame points).
  std::vector<Pose2D> localPlan(const Pose2D& robot) const { return field_.localPlan(robot); }

 private:
  // The parts' options from options_.
  void applyOptions() {
    const LocalWindowOptions& o = options_;
    HitLayerOptions h;
    h.hit_lifetime = o.hit_lifetime;
    h.hit_radius = o.hit_radius;
    h.scan_clearing = o.scan_clearing;
    hits_.setOptions(h);
    WindowFieldOptions f;
    f.size = o.size;
    f.resolution = o.resolution;
    f.recentre_margin = o.recentre_margin;
    f.solver = o.solver;
    f.descent = o.descent;
    f.steering_law = o.steering_law;
    f.newton = o.newton;
    field_.setOptions(f);
    SteeringControllerOptions c;
    c.xy_goal_tolerance = o.xy_goal_tolerance;
    c.yaw_goal_tolerance = o.yaw_goal_tolerance;
    c.ignore_goal_yaw = o.ignore_goal_yaw;
    c.progress_distance = o.progress_distance;
    c.progress_timeout = o.progress_timeout;
    c.lookahead = o.lookahead;
    c.heading_gain = o.heading_gain;
    c.turn_in_place_angle = o.turn_in_place_angle;
    c.slowdown_distance = o.slowdown_distance;
    c.min_vel_theta = o.min_vel_theta;
    c.limits = o.limits;
    c.steering_law = o.steering_law;
    c.newton = o.newton;
    c.descent = o.descent;
    c.approach = o.approach;
    c.approach_options = o.approachOptions();
    c.sensor_range = o.sensor_range;
    c.approach_clearance = o.approach_clearance;
    c.approach_retries = o.approach_retries;
    c.bias = o.bias;
    ctl_.setOptions(c);
  }
  // The global map with the hits at a map point (outside: blocked), for the window's cells.
  struct BlockedAt {
    const HitLayer& hits;
    bool operator()(double x, double y) const { return hits.blockedAt(x, y); }
  };
  // The hit cells not seen for hit_lifetime are freed (every 0.25 s).
  void expireHits(double t) {
    const std::vector<Cell> freed = hits_.expireDue(t);
    if (!freed.empty()) freeHitCells(freed);
  }
  // Hit cells just freed: the window's cells there are freed with a warm start. A wait for
  // hits replans at the next step() (ending its 0.25 s pause); the window's own path is redone
  // (a shorter way may have opened) at most every 0.25 s; a path from setGlobalPath stays
  // (freeing cells cannot block it).
  void freeHitCells(const std::vector<Cell>& freed) {
    search_->updateMask(hits_.mask());
    if (waiting_for_hits_) {
      path_dirty_ = true;
      next_replan_ = -std::numeric_limits<double>::infinity();
    } else if (!external_path_) {
      shorter_possible_ = true;
    }
    if (!field_.valid()) return;
    std::vector<Pose2D> centres;
    for (const Cell& c : freed) centres.push_back(hits_.info().cellCentre(c));
    field_.freeAt(centres, BlockedAt{hits_});
  }
  // Whether the goal is connected to the robot on the map without the laser hits.
  bool staticallyReachable(const Pose2D& robot) {
    Cell r, g;
    const GridInfo& gi = hits_.info();
    if (!gi.worldToCell(robot.x, robot.y, r) || !gi.worldToCell(goal_.x, goal_.y, g)) return false;
    if (!static_search_)
      static_search_ = std::make_unique<planning::GridSearch>(hits_.staticMask());
    planning::GridSearchOptions o;
    o.clear_start = true;
    return static_search_->dijkstra(r, g, o).found();
  }
  bool onPath(const Cell& c) const {
    for (const Cell& p : path_)
      if (p == c) return true;
    return false;
  }

  bool replan(const Pose2D& robot, NavStep& s) {
    const GridInfo& gi = hits_.info();
    const double grow = hits_.growRadius();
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
    if (hits_.staticClasses()[g] != cspace::kFree) {
      s.summary = "unreachable: the goal is in an obstacle or its margin (C-space radius " +
                  std::to_string(grow) + " m)";
      return false;
    }
    planning::GridSearchOptions o;
    o.clear_start = true;
    planning::GridPlan p = search_->dijkstra(r, g, o);
    if (!p.found() && hitCells() > 0) {
      // The robot may stand inside the grown margin of hits (an obstacle that stopped beside
      // it): plan once more without the hit cells within one margin of the robot, so that the
      // global path leads away; the window's field still keeps the robot off them.
      Grid<std::uint8_t> m = hits_.mask();
      const double res = gi.resolution;
      const int rc = static_cast<int>(std::ceil((grow + 2.0 * res) / res));
      for (int dy = -rc; dy <= rc; ++dy)
        for (int dx = -rc; dx <= rc; ++dx) {
          const Cell c{r.x + dx, r.y + dy};
          if (gi.inBounds(c) && hits_.isHit(c) && hits_.staticClasses()[c] == cspace::kFree &&
              std::hypot(dx, dy) * res <= grow + 2.0 * res)
            m[c] = 1;
        }
      search_->updateMask(m);
      p = search_->dijkstra(r, g, o);
      search_->updateMask(hits_.mask());
    }
    if (!p.found()) {
      s.summary =
          std::string("unreachable: the goal is not connected to the robot in the C-space map") +
          (hitCells() ? " (with " + std::to_string(hitCells()) + " laser-hit cells)" : "") + ": " +
          p.summary;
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
      cum_[i] = cum_[i + 1] + std::hypot(path_[i + 1].x - path_[i].x, path_[i + 1].y - path_[i].y) *
                                  hits_.info().resolution;
    path_index_ = 0;
    path_dirty_ = false;
    shorter_possible_ = false;
  }

  double remainingAlongPath(const Pose2D& robot) {
    const GridInfo& gi = hits_.info();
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

  LocalWindowOptions options_;
  HitLayer hits_;             // the laser hits in the global map
  WindowField field_;         // the window, its sub-goal and field
  SteeringController ctl_;    // steering, limits, goal checks
  std::unique_ptr<planning::GridSearch> search_, static_search_;
  double next_replan_ = -std::numeric_limits<double>::infinity();
  bool shorter_possible_ = false;  // hit cells were freed: the own path may shorten
  double next_shorter_replan_ = -std::numeric_limits<double>::infinity();
  bool waiting_for_hits_ = false;
  std::string wait_reason_;
  Pose2D goal_;
  bool has_goal_ = false, path_dirty_ = true, external_path_ = false;
  std::vector<Cell> path_;
  std::vector<double> cum_;
  std::size_t path_index_ = 0;
};

}  // namespace navigation
}  // namespace harmonic_nav
