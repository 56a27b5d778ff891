// The global planner behind the global_planner node: one of the grid planners (Dijkstra, A*,
// distance transform, path transform) on the whole C-space map, with navfn's goal tolerance
// (a blocked or unreachable goal is replaced by the nearest reachable free cell within the
// tolerance) and the start cleared when the robot stands in the C-space margin.
//
//   navigation::GlobalPlanner gp(cspace, options);
//   GlobalPlanResult r = gp.plan(start_pose, goal_pose, tolerance);   // r.poses in the map frame
#pragma once

#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "harmonic_nav/core/cspace.hpp"
#include "harmonic_nav/core/grid.hpp"
#include "harmonic_nav/core/planning/common.hpp"
#include "harmonic_nav/core/planning/dijkstra.hpp"
#include "harmonic_nav/core/planning/distance_transform.hpp"
#include "harmonic_nav/core/planning/path_transform.hpp"

namespace harmonic_nav {
namespace navigation {

enum class GlobalMethod { kDijkstra, kAStar, kDistanceTransform, kPathTransform };
inline const char* toString(GlobalMethod m) {
  switch (m) {
    case GlobalMethod::kDijkstra: return "dijkstra";
    case GlobalMethod::kAStar: return "astar";
    case GlobalMethod::kDistanceTransform: return "distance_transform";
    case GlobalMethod::kPathTransform: return "path_transform";
  }
  return "?";
}
inline GlobalMethod globalMethodFromString(const std::string& s) {
  if (s == "dijkstra") return GlobalMethod::kDijkstra;
  if (s == "astar") return GlobalMethod::kAStar;
  if (s == "distance_transform" || s == "dt") return GlobalMethod::kDistanceTransform;
  if (s == "path_transform" || s == "pt") return GlobalMethod::kPathTransform;
  throw std::invalid_argument("planner must be dijkstra, astar, distance_transform or path_transform (got '" + s + "')");
}

struct GlobalPlannerOptions {
  GlobalMethod method = GlobalMethod::kDijkstra;
  double default_tolerance = 0.0;  ///< [m] goal tolerance when a request gives none, >= 0
  planning::PathTransformOptions path_transform;

  void validate() const {
    if (!(default_tolerance >= 0.0) || !std::isfinite(default_tolerance))
      throw std::invalid_argument("GlobalPlannerOptions.default_tolerance must be finite and >= 0 [m] (got " +
                                  std::to_string(default_tolerance) + ")");
    path_transform.validate();
  }
};

struct GlobalPlanResult {
  planning::GridPlan plan;    ///< status, cells, goal_used, length, time
  std::vector<Pose2D> poses;  ///< cell centres in the map frame, start to goal; the last has the goal's yaw
  bool found() const { return plan.found(); }
  const std::string& summary() const { return plan.summary; }
};

class GlobalPlanner {
 public:
  GlobalPlanner(const CSpace& cs, const GlobalPlannerOptions& options = {}) : options_(options) {
    options_.validate();
    setMap(cs);
  }
  void setMap(const CSpace& cs) {
    cs_ = cs;
    mask_ = planning::maskFromCSpace(cs_);
    search_ = std::make_unique<planning::GridSearch>(mask_);
  }
  /// Plans on `mask` (1 = free, the C-space's geometry) instead of the C-space's own, e.g. the
  /// C-space with laser hits; the transforms still take their clearance from the C-space.
  void setMask(const Grid<std::uint8_t>& mask) {
    if (mask.width() != mask_.width() || mask.height() != mask_.height())
      throw std::invalid_argument(
          "GlobalPlanner::setMask: the mask's size differs from the C-space's");
    mask_ = mask;
    search_->updateMask(mask_);
  }
  const CSpace& cspace() const { return cs_; }
  /// navfn's potential: the Dijkstra cost [cells] from every cell to `goal` over the planning
  /// mask, +infinity where not connected (all infinite when the goal cell is not free).
  Grid<double> potential(const Cell& goal) {
    search_->potential(goal);
    return search_->field();
  }
  const GlobalPlannerOptions& options() const { return options_; }

  /// Plans from `start` to `goal` (map frame). tolerance < 0: options.default_tolerance.
  GlobalPlanResult plan(const Pose2D& start, const Pose2D& goal, double tolerance = -1.0) {
    if (tolerance < 0.0) tolerance = options_.default_tolerance;
    const GridInfo& gi = mask_.info();
    GlobalPlanResult r;
    Cell s, g;
    if (!gi.worldToCell(start.x, start.y, s)) {
      r.plan.status = planning::PlanStatus::kInvalidStart;
      r.plan.summary = "the start is outside the map";
      return r;
    }
    if (!gi.worldToCell(goal.x, goal.y, g)) {
      r.plan.status = planning::PlanStatus::kInvalidGoal;
      r.plan.summary = "the goal is outside the map";
      return r;
    }
    planning::GridSearchOptions o;
    o.goal_tolerance = tolerance;
    o.clear_start = true;
    if (options_.method == GlobalMethod::kDijkstra || options_.method == GlobalMethod::kAStar) {
      r.plan = options_.method == GlobalMethod::kDijkstra ? search_->dijkstra(s, g, o) : search_->astar(s, g, o);
    } else {
      // The transforms need a free goal and start: take the goal Dijkstra would use within the
      // tolerance, and start from the nearest free cell when the robot is in the margin.
      planning::GridPlan probe = search_->dijkstra(s, g, o);
      if (!probe.found()) {
        r.plan = probe;
        return r;
      }
      const Cell gu = probe.goal_used;
      Cell su = s;
      if (!mask_[s] && probe.cells.size() > 1) su = probe.cells[1];
      if (options_.method == GlobalMethod::kDistanceTransform)
        r.plan = planning::planDistanceTransform(mask_, su, gu, options_.path_transform.transform);
      else
        r.plan = planning::planPathTransform(cs_, mask_, su, gu, options_.path_transform);
      if (r.plan.found() && !(su == s)) r.plan.cells.insert(r.plan.cells.begin(), s);
    }
    if (!r.plan.found()) return r;
    for (const Cell& c : r.plan.cells) r.poses.push_back(gi.cellCentre(c));
    for (std::size_t i = 0; i + 1 < r.poses.size(); ++i)
      r.poses[i].yaw = std::atan2(r.poses[i + 1].y - r.poses[i].y, r.poses[i + 1].x - r.poses[i].x);
    if (!r.poses.empty()) r.poses.back().yaw = goal.yaw;
    return r;
  }

 private:
  GlobalPlannerOptions options_;
  CSpace cs_;
  Grid<std::uint8_t> mask_;
  std::unique_ptr<planning::GridSearch> search_;
};

}  // namespace navigation
}  // namespace harmonic_nav
