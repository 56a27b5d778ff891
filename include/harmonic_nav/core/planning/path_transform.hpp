// Zelinsky's path transform (seed 003, Eq. 1):
//   PT(c) = min over paths p from c to the goal of  length(p) + alpha * sum_{c_i in p}
//   obstacle(c_i)
// computed with the distance transform's raster scans (each cell's obstacle cost paid once when
// the path passes it, the goal's included), followed by steepest descent. alpha = 0 is the
// distance transform exactly.
//
// The obstacle term is a decreasing function of the clearance d [m] (distance from the cell
// centre to the nearest map obstacle, CSpace::clearance) with an influence distance d0:
//   kLinear     max(0, 1 - d / d0)
//   kQuadratic  max(0, 1 - d / d0)^2
//   kCostmap    costmap_2d's inflation cost / 252 (CSpace::cost, i.e. cost_scaling_factor and
//               inflation_radius of the CSpaceOptions); d0 unused
// Units: length in cells, obstacle in [0, 1] per cell, so alpha is "cells of detour a cell of
// full obstacle cost is worth".
#pragma once

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "harmonic_nav/core/cspace.hpp"
#include "harmonic_nav/core/planning/distance_transform.hpp"

namespace harmonic_nav {
namespace planning {

enum class ObstacleTerm { kLinear, kQuadratic, kCostmap };

inline const char* toString(ObstacleTerm t) {
  switch (t) {
    case ObstacleTerm::kLinear: return "linear";
    case ObstacleTerm::kQuadratic: return "quadratic";
    case ObstacleTerm::kCostmap: return "costmap";
  }
  return "unknown";
}
inline ObstacleTerm obstacleTermFromString(const std::string& s) {
  if (s == "linear") return ObstacleTerm::kLinear;
  if (s == "quadratic") return ObstacleTerm::kQuadratic;
  if (s == "costmap") return ObstacleTerm::kCostmap;
  throw std::invalid_argument("obstacle term must be linear, quadratic or costmap (got '" + s +
                              "')");
}

struct PathTransformOptions {
  double alpha = 10.0;               ///< weight of the obstacle term [cells per unit], >= 0
  ObstacleTerm term = ObstacleTerm::kQuadratic;
  double influence_distance = 1.0;   ///< [m] d0: no obstacle cost beyond it (> 0)
  DistanceTransformOptions transform;  ///< metric, connectivity, max_passes

  void validate() const {
    if (!(alpha >= 0.0) || !std::isfinite(alpha))
      throw std::invalid_argument("PathTransformOptions.alpha must be finite and >= 0 (got " +
                                  std::to_string(alpha) + ")");
    if (!(influence_distance > 0.0) || !std::isfinite(influence_distance))
      throw std::invalid_argument(
          "PathTransformOptions.influence_distance must be finite and > 0 [m] (got " +
          std::to_string(influence_distance) + ")");
    transform.validate();
  }
};

/// The obstacle term of one cell for clearance `d` [m] (kLinear / kQuadratic).
inline double obstacleTerm(double d, ObstacleTerm term, double d0) {
  if (!(d < d0)) return 0.0;
  const double u = 1.0 - (d > 0.0 ? d : 0.0) / d0;
  return term == ObstacleTerm::kQuadratic ? u * u : u;
}

/// alpha * obstacle(c) for every cell of the C-space.
inline Grid<double> pathTransformCellCost(const CSpace& cs, const PathTransformOptions& opt) {
  opt.validate();
  Grid<double> c(cs.cls.info(), 0.0);
  for (std::size_t i = 0; i < c.size(); ++i) {
    double o = 0.0;
    if (opt.term == ObstacleTerm::kCostmap) {
      const std::uint8_t k = cs.cost[i];
      o = k <= 252 ? k / 252.0 : 1.0;
    } else {
      o = obstacleTerm(cs.clearance[i], opt.term, opt.influence_distance);
    }
    c[i] = opt.alpha * o;
  }
  return c;
}

/// The path transform from `goal`, with per-cell costs from pathTransformCellCost (or any
/// non-negative grid of the mask's size).
inline DistanceTransform pathTransform(const Grid<std::uint8_t>& mask,
                                       const std::vector<Cell>& goals,
                                       const Grid<double>& cell_cost,
                                       const DistanceTransformOptions& opt = {}) {
  if (cell_cost.width() != mask.width() || cell_cost.height() != mask.height())
    throw std::invalid_argument("pathTransform: cell_cost size differs from the mask");
  for (std::size_t i = 0; i < cell_cost.size(); ++i)
    if (!(cell_cost[i] >= 0.0) || !std::isfinite(cell_cost[i]))
      throw std::invalid_argument("pathTransform: cell_cost must be finite and >= 0 (index " +
                                  std::to_string(i) + ")");
  return detail::rasterTransform(mask, goals, opt, &cell_cost);
}

inline GridPlan descendPathTransform(const DistanceTransform& pt, const Grid<std::uint8_t>& mask,
                                     const Grid<double>& cell_cost, const Cell& start) {
  return detail::descendRaster(pt, mask, start, &cell_cost, "path transform");
}

/// Path transform on the C-space's free cells (`mask`, usually maskFromCSpace(cs)) from goal
/// to start. GridPlan::cost is the PT value of the start, GridPlan::length the octile length.
inline GridPlan planPathTransform(const CSpace& cs, const Grid<std::uint8_t>& mask,
                                  const Cell& start, const Cell& goal,
                                  const PathTransformOptions& opt = {}) {
  opt.validate();
  GridPlan r;
  if (!mask.inBounds(goal) || !mask[goal]) {
    r.status = PlanStatus::kInvalidGoal;
    r.summary = "path transform: goal cell is outside the grid or blocked";
    return r;
  }
  if (!mask.inBounds(start) || !mask[start]) {
    r.status = PlanStatus::kInvalidStart;
    r.summary = "path transform: start cell is outside the grid or blocked";
    return r;
  }
  const Grid<double> cost = pathTransformCellCost(cs, opt);
  const DistanceTransform pt = pathTransform(mask, {goal}, cost, opt.transform);
  return descendPathTransform(pt, mask, cost, start);
}

}  // namespace planning
}  // namespace harmonic_nav
