// The local window's harmonic field (core/navigation/local_window.hpp): a square window of the
// C-space around the robot (recentred when the robot nears its edge), its cells' C-space
// classes taken from the global map with the laser hits, the sub-goal held at u = 1 (the goal
// when it lies in the window, else the cell where the global path leaves it, on the border
// ring), and the HarmonicSolver's lifecycle on it: built when the sub-goal moves, warm started
// (updateMap) when cells are blocked or freed, solved anytime. The field is log u; phi = -log u
// as a fields::GridField and the descent direction of the steering law on it.
//
//   navigation::WindowField f(options);
//   f.recentre(robot, global_info, blocked_at);       // blocked_at(x, y): the global map
//   f.setSubGoal(goal, path, path_index, global_info);
//   f.solve({0, 5.0});  f.logField();  f.descentDirection(q);
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "harmonic_nav/core/cspace.hpp"
#include "harmonic_nav/core/fields/grid_field.hpp"
#include "harmonic_nav/core/grid.hpp"
#include "harmonic_nav/core/harmonic/descent.hpp"
#include "harmonic_nav/core/harmonic/solver.hpp"
#include "harmonic_nav/core/steering/rollout.hpp"

namespace harmonic_nav {
namespace navigation {

struct WindowFieldOptions {
  double size = 2.0;             ///< [m] side of the square window, > 0
  double resolution = 0.0;       ///< [m/cell] window cells; 0 = the global map's
  double recentre_margin = 0.5;  ///< [m] nearEdge within this of the edge
  harmonic::SolverOptions solver;
  harmonic::DescentOptions descent;  ///< localPlan's follower
  /// descentDirection: -grad phi (steepest) or -B grad phi (modified Newton, delta in `newton`)
  steering::Law steering_law = steering::Law::kSteepestDescent;
  steering::ModifiedNewtonOptions newton;
};

class WindowField {
 public:
  explicit WindowField(const WindowFieldOptions& options = {}) : options_(options) {}

  const WindowFieldOptions& options() const { return options_; }
  /// Replaces the options; a new size, resolution or solver method needs rebuild().
  void setOptions(const WindowFieldOptions& o) { options_ = o; }

  /// Whether the window has cells (recentre was called since the last invalidate / drop).
  bool valid() const { return valid_; }
  /// The window is rebuilt at the next recentre; solver and field stay until then.
  void invalidate() { valid_ = false; }
  /// As invalidate, and the solver goes (a new global map).
  void drop() {
    solver_.reset();
    valid_ = false;
  }
  /// As drop, and the map version moves on (new window geometry or solver).
  void rebuild() {
    drop();
    ++map_version_;
  }

  /// Whether the robot is within recentre_margin of the window's edge.
  bool nearEdge(const Pose2D& robot) const {
    const GridInfo& wi = cls_.info();
    double gx = 0.0, gy = 0.0;
    wi.worldToGrid(robot.x, robot.y, gx, gy);
    const double m = options_.recentre_margin / wi.resolution;
    return gx < m || gy < m || gx > wi.width - m || gy > wi.height - m;
  }

  /// A new window of `size` around the robot, its lower-left corner on a corner of the global
  /// grid `gi`; a cell is free where blocked_at(x, y) [map point, m] is false at its centre. The
  /// solver and field go (setSubGoal builds them).
  template <class BlockedAt>
  void recentre(const Pose2D& robot, const GridInfo& gi, BlockedAt&& blocked_at) {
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
    cls_ = Grid<std::uint8_t>(wi, cspace::kObstacle);
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const Pose2D w = wi.cellCentre(Cell{x, y});
        if (!blocked_at(w.x, w.y)) cls_(x, y) = cspace::kFree;
      }
    valid_ = true;
    solver_.reset();
    field_ = Grid<double>();
    phi_.reset();
    ++map_version_;
  }

  /// The window cells containing `points` (map frame) become blocked, warm starting the
  /// solver; a blocked sub-goal drops the solver (setSubGoal picks a new one). Nothing while
  /// the window is not valid. Returns whether the window changed.
  bool blockAt(const std::vector<Pose2D>& points) {
    if (!valid_) return false;
    std::vector<harmonic::CellChange> changes;
    bool changed = false;
    for (const Pose2D& w : points) {
      Cell k;
      if (!cls_.info().worldToCell(w.x, w.y, k) || cls_[k] != cspace::kFree) continue;
      cls_[k] = cspace::kObstacle;
      changed = true;
      if (k == subgoal_) {  // the sub-goal itself: rebuild with a new one
        solver_.reset();
        continue;
      }
      changes.push_back({k, true});
    }
    if (changed) ++map_version_;
    warmStart(changes);
    return changed;
  }
  /// The blocked window cells containing `points` (map frame) become free where blocked_at is
  /// false at the cell's centre, warm starting the solver. Nothing while the window is not valid.
  template <class BlockedAt>
  void freeAt(const std::vector<Pose2D>& points, BlockedAt&& blocked_at) {
    if (!valid_) return;
    std::vector<harmonic::CellChange> changes;
    const GridInfo& wi = cls_.info();
    for (const Pose2D& w : points) {
      Cell k;
      if (!wi.worldToCell(w.x, w.y, k) || cls_[k] == cspace::kFree) continue;
      const Pose2D kc = wi.cellCentre(k);
      if (blocked_at(kc.x, kc.y)) continue;
      cls_[k] = cspace::kFree;
      changes.push_back({k, false});
    }
    if (!changes.empty()) ++map_version_;
    warmStart(changes);
  }

  /// The sub-goal: the goal's window cell when it lies inside, else where the global path
  /// (cells of `gi`, followed from index `from`) leaves the window, on the border ring; the
  /// nearest free cell where that is blocked. (Re)builds the solver when it moved or there is
  /// none.
  void setSubGoal(const Pose2D& goal, const std::vector<Cell>& path, std::size_t from,
                  const GridInfo& gi) {
    const GridInfo& wi = cls_.info();
    Cell target;
    bool is_goal = wi.worldToCell(goal.x, goal.y, target);
    if (!is_goal) {
      std::size_t j = from;
      Cell last;
      bool have = false;
      for (; j < path.size(); ++j) {
        const Pose2D c = gi.cellCentre(path[j]);
        Cell k;
        if (!wi.worldToCell(c.x, c.y, k)) break;
        last = k;
        have = true;
      }
      if (!have) {  // the robot's path cell is outside the window (should not happen): centre
        target = Cell{wi.width / 2, wi.height / 2};
      } else {
        target = last;
        if (j < path.size() && j > 0) {
          // A window coarser than the map: push the cell outward along the exit step until it
          // is on the border ring (with equal resolutions it already is).
          const int sx = (path[j].x > path[j - 1].x) - (path[j].x < path[j - 1].x);
          const int sy = (path[j].y > path[j - 1].y) - (path[j].y < path[j - 1].y);
          auto onRing = [&](const Cell& c) {
            return c.x == 0 || c.y == 0 || c.x == wi.width - 1 || c.y == wi.height - 1;
          };
          while (!onRing(target) && cls_(target.x + sx, target.y + sy) == cspace::kFree) {
            target.x += sx;
            target.y += sy;
          }
        }
      }
    }
    if (cls_[target] != cspace::kFree) target = nearestFree(target);
    if (solver_ && target == subgoal_) return;
    subgoal_ = target;
    subgoal_is_goal_ = is_goal;
    solver_ = std::make_unique<harmonic::HarmonicSolver>(cls_, subgoal_, options_.solver);
    solved_ = false;
    field_ = solver_->logField();
    phi_.reset();
  }

  /// Runs the solver within the budget (anytime; kInvalidGoal without a solver, the last
  /// result once converged since the last change).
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
  bool hasSolver() const { return solver_ != nullptr; }

  const Grid<std::uint8_t>& map() const { return cls_; }  ///< the window's C-space classes
  const GridInfo& info() const { return cls_.info(); }
  const Grid<double>& logField() const { return field_; }  ///< log u; empty until a solver
  Cell subGoal() const { return subgoal_; }
  bool subGoalIsGoal() const { return subgoal_is_goal_; }
  /// Incremented whenever the window's cells change; fieldVersion() is the version the field
  /// was last solved on.
  std::uint64_t mapVersion() const { return map_version_; }
  std::uint64_t fieldVersion() const { return field_version_; }

  /// Whether the field reaches the window cell at the map point q (u > 0 there).
  bool reaches(double x, double y) const {
    Cell k;
    return !field_.empty() && cls_.info().worldToCell(x, y, k) && field_[k] > harmonic::kNegInf;
  }
  /// phi = -log u as a Field (+inf where u = 0); null before the first field.
  const fields::GridField* potentialField() {
    if (field_.empty()) return nullptr;
    if (!phi_) {
      Grid<double> phi = field_;
      for (double& v : phi)
        v = v > harmonic::kNegInf ? -v : std::numeric_limits<double>::infinity();
      phi_ = std::make_unique<fields::GridField>(std::move(phi));
    }
    return phi_.get();
  }
  /// The unit descent direction of phi at a map point (zero where phi is flat or not reached):
  /// -grad for steepest, -B grad for modified Newton.
  steering::Vec2 descentDirection(const steering::Vec2& q) {
    const fields::GridField* f = potentialField();
    if (!f || !reaches(q.x(), q.y())) return steering::Vec2::Zero();
    return steering::lawDirection(options_.steering_law, f->sample(q), options_.newton);
  }
  /// The field's path from the robot to the sub-goal (map frame points; empty without a field).
  std::vector<Pose2D> localPlan(const Pose2D& robot) const {
    std::vector<Pose2D> out;
    if (field_.empty()) return out;
    double gx = 0.0, gy = 0.0;
    cls_.info().worldToGrid(robot.x, robot.y, gx, gy);
    const harmonic::DescentResult d =
        harmonic::followGradient(field_, subgoal_, {gx, gy}, options_.descent);
    for (const auto& p : d.points) {
      Pose2D q;
      cls_.info().gridToWorld(p.x, p.y, q.x, q.y);
      out.push_back(q);
    }
    return out;
  }

 private:
  void warmStart(const std::vector<harmonic::CellChange>& changes) {
    if (!solver_ || changes.empty()) return;
    solver_->updateMap(changes);
    solved_ = false;
  }

  Cell nearestFree(const Cell& c) const {
    const GridInfo& wi = cls_.info();
    Cell best = c;
    double bd = std::numeric_limits<double>::infinity();
    for (int y = 0; y < wi.height; ++y)
      for (int x = 0; x < wi.width; ++x)
        if (cls_(x, y) == cspace::kFree) {
          const double d = std::hypot(x - c.x, y - c.y);
          if (d < bd) bd = d, best = Cell{x, y};
        }
    return best;
  }

  WindowFieldOptions options_;
  Grid<std::uint8_t> cls_;
  bool valid_ = false;
  Cell subgoal_;
  bool subgoal_is_goal_ = false;
  std::unique_ptr<harmonic::HarmonicSolver> solver_;
  bool solved_ = false;
  harmonic::SolveResult last_solve_;
  Grid<double> field_;
  std::unique_ptr<fields::GridField> phi_;  // -log u of field_, built on demand
  std::uint64_t map_version_ = 0, field_version_ = 0;
};

}  // namespace navigation
}  // namespace harmonic_nav
