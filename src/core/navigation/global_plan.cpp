// navigation::GlobalPlanner: the dispatcher and the start/goal rule (see global_plan.hpp).
#include "harmonic_nav/core/navigation/global_plan.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "harmonic_nav/core/error.hpp"
#include "harmonic_nav/core/planning/distance_transform.hpp"
#include "harmonic_nav/core/planning/wavefront.hpp"

namespace harmonic_nav {
namespace navigation {

const char* toString(GlobalMethod m) {
  switch (m) {
    case GlobalMethod::kDijkstra: return "dijkstra";
    case GlobalMethod::kAStar: return "astar";
    case GlobalMethod::kDistanceTransform: return "distance_transform";
    case GlobalMethod::kPathTransform: return "path_transform";
    case GlobalMethod::kWavefront: return "wavefront";
    case GlobalMethod::kVoronoi: return "voronoi";
  }
  return "?";
}

GlobalMethod globalMethodFromString(const std::string& s) {
  if (s == "dijkstra") return GlobalMethod::kDijkstra;
  if (s == "astar") return GlobalMethod::kAStar;
  if (s == "distance_transform" || s == "dt") return GlobalMethod::kDistanceTransform;
  if (s == "path_transform" || s == "pt") return GlobalMethod::kPathTransform;
  if (s == "wavefront") return GlobalMethod::kWavefront;
  if (s == "voronoi") return GlobalMethod::kVoronoi;
  throw std::invalid_argument(
      "planner must be dijkstra, astar, distance_transform, path_transform, wavefront or voronoi "
      "(got '" +
      s + "')");
}

void GlobalPlannerOptions::validate() const {
  if (!(default_tolerance >= 0.0) || !std::isfinite(default_tolerance))
    throw std::invalid_argument(
        "GlobalPlannerOptions.default_tolerance must be finite and >= 0 [m] (got " +
        showNumber(default_tolerance) + ")");
  if (connectivity != planning::Connectivity::kFour &&
      connectivity != planning::Connectivity::kEight)
    throw std::invalid_argument("GlobalPlannerOptions.connectivity must be 4 or 8");
  if (!(cost_weight >= 0.0) || !std::isfinite(cost_weight))
    throw std::invalid_argument("GlobalPlannerOptions.cost_weight must be finite and >= 0 (got " +
                                showNumber(cost_weight) + ")");
  if (!(weight >= 1.0) || !std::isfinite(weight))
    throw std::invalid_argument("GlobalPlannerOptions.weight must be finite and >= 1 (got " +
                                showNumber(weight) + ")");
  path_transform.validate();
  voronoi.validate();
}

GlobalPlanner::GlobalPlanner(const CSpace& cs, const GlobalPlannerOptions& options)
    : options_(options) {
  options_.validate();
  setMap(cs);
}

GlobalPlanner::~GlobalPlanner() = default;

void GlobalPlanner::setMap(const CSpace& cs) {
  cs_ = cs;
  mask_ = planning::maskFromCSpace(cs_);
  const bool graded = options_.cost_weight > 0.0;
  if (graded) penalty_ = planning::penaltyFromCostmap(cs_, options_.cost_weight);
  search_ = std::make_unique<planning::GridSearch>(mask_, graded ? &penalty_ : nullptr);
  roadmap_.reset();
}

void GlobalPlanner::setMask(const Grid<std::uint8_t>& mask) {
  if (mask.width() != mask_.width() || mask.height() != mask_.height())
    throw std::invalid_argument(
        "GlobalPlanner::setMask: the mask's size differs from the C-space's");
  mask_ = mask;
  search_->updateMask(mask_);
  roadmap_.reset();
}

Grid<double> GlobalPlanner::potential(const Cell& goal) {
  search_->potential(goal);
  return search_->field();
}

GlobalPlanResult GlobalPlanner::plan(const Pose2D& start, const Pose2D& goal, double tolerance,
                                     bool with_field) {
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
  r = planCells(s, g, tolerance, with_field);
  if (!r.plan.found()) return r;
  for (const Cell& c : r.plan.cells) r.poses.push_back(gi.cellCentre(c));
  for (std::size_t i = 0; i + 1 < r.poses.size(); ++i)
    r.poses[i].yaw = std::atan2(r.poses[i + 1].y - r.poses[i].y, r.poses[i + 1].x - r.poses[i].x);
  if (!r.poses.empty()) r.poses.back().yaw = goal.yaw;
  return r;
}

GlobalPlanResult GlobalPlanner::planCells(const Cell& s, const Cell& g, double tolerance,
                                          bool with_field) {
  namespace pl = planning;
  GlobalPlanResult r;
  pl::GridSearchOptions o;
  o.goal_tolerance = tolerance;
  o.clear_start = options_.clear_start;
  o.connectivity = options_.connectivity;
  const GlobalMethod m = options_.method;
  if (m == GlobalMethod::kDijkstra) {
    r.plan = search_->dijkstra(s, g, o);
    if (with_field) r.field = search_->field();
    return r;
  }
  if (m == GlobalMethod::kAStar) {
    o.weight = options_.weight;
    r.plan = search_->astar(s, g, o);
    if (with_field) r.field = search_->field();
    return r;
  }
  // The other methods need a free, connected goal and a free start: take the goal Dijkstra
  // uses within the tolerance, and, when the robot is in the margin, the first free cell of
  // Dijkstra's path as the start.
  const pl::GridPlan probe = search_->dijkstra(s, g, o);
  if (!probe.found()) {
    r.plan = probe;
    return r;
  }
  const Cell gu = probe.goal_used;
  Cell su = s;
  if (!mask_[s] && probe.cells.size() > 1) su = probe.cells[1];
  const double inf = std::numeric_limits<double>::infinity();
  switch (m) {
    case GlobalMethod::kDistanceTransform: {
      pl::DistanceTransform dt =
          pl::distanceTransform(mask_, {gu}, options_.path_transform.transform);
      r.plan = pl::descendTransform(dt, mask_, su);
      r.plan.passes = dt.passes;
      if (with_field) r.field = std::move(dt.value);
      break;
    }
    case GlobalMethod::kPathTransform: {
      const Grid<double> cost = pl::pathTransformCellCost(cs_, options_.path_transform);
      pl::DistanceTransform pt =
          pl::pathTransform(mask_, {gu}, cost, options_.path_transform.transform);
      r.plan = pl::descendPathTransform(pt, mask_, cost, su);
      r.plan.passes = pt.passes;
      if (with_field) r.field = std::move(pt.value);
      break;
    }
    case GlobalMethod::kWavefront: {
      pl::WavefrontOptions wo;
      wo.connectivity = options_.connectivity;
      const pl::Wavefront wf = pl::computeWavefront(mask_, gu, wo);
      r.plan = pl::descendWavefront(wf, mask_, su);
      if (with_field) {
        r.field = Grid<double>(wf.number.info(), inf);
        for (std::size_t i = 0; i < r.field.size(); ++i)
          if (wf.number[i] >= 0) r.field[i] = wf.number[i];
      }
      break;
    }
    case GlobalMethod::kVoronoi: {
      if (!roadmap_)
        roadmap_ =
            std::make_unique<pl::VoronoiRoadmap>(pl::buildVoronoiRoadmap(mask_, options_.voronoi));
      r.plan = pl::planVoronoi(*roadmap_, mask_, su, gu);
      r.stats.ridge_nodes = roadmap_->graph.size();
      r.stats.ridge_edges = roadmap_->edges;
      r.stats.roadmap_ms = roadmap_->time_ms;
      if (with_field) {
        r.field = Grid<double>(roadmap_->clearance.info(), inf);
        for (std::size_t i = 0; i < r.field.size(); ++i)
          if (roadmap_->ridge[i]) r.field[i] = roadmap_->clearance[i];
      }
      break;
    }
    default: break;
  }
  if (r.plan.found() && !(su == s)) r.plan.cells.insert(r.plan.cells.begin(), s);
  return r;
}

}  // namespace navigation
}  // namespace harmonic_nav
