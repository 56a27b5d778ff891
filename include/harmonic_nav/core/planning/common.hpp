// Shared vocabulary of the global grid planners: connectivity, the move set (octile, no corner
// cutting), status values, the result of a grid plan, and the traversability mask the planners
// run on (built from a C-space, an occupancy grid or any free/blocked predicate).
//
// Conventions of every planner in include/harmonic_nav/core/planning/:
//  - Cells are Cell{x, y} of a Grid (row 0 at the bottom). A mask is a Grid<uint8_t>, nonzero
//    = traversable.
//  - 8-connected moves cost 1 (orthogonal) and sqrt(2) (diagonal), in cells; a diagonal move
//    needs both orthogonal cells it passes to be traversable (no corner cutting), as in the
//    MovingAI benchmarks. 4-connected: orthogonal moves only.
//  - Lengths are reported in cells (`length`) and metres (`length_m` = length * resolution).
#pragma once

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "harmonic_nav/core/occupancy.hpp"
#include "harmonic_nav/core/cspace.hpp"
#include "harmonic_nav/core/grid.hpp"

namespace harmonic_nav {
namespace planning {

constexpr double kSqrt2 = 1.41421356237309504880;

enum class Connectivity { kFour = 4, kEight = 8 };

inline const char* toString(Connectivity c) { return c == Connectivity::kFour ? "4" : "8"; }

/// Outcome of a plan.
enum class PlanStatus {
  kFound,         ///< a path from start to goal (or to the cell chosen within the tolerance)
  kUnreachable,   ///< start and goal valid, but not connected through traversable cells
  kInvalidStart,  ///< start outside the grid, or blocked (and clear_start off)
  kInvalidGoal,   ///< goal outside the grid, or blocked with no traversable cell in tolerance
};

inline const char* toString(PlanStatus s) {
  switch (s) {
    case PlanStatus::kFound: return "found";
    case PlanStatus::kUnreachable: return "unreachable";
    case PlanStatus::kInvalidStart: return "invalid_start";
    case PlanStatus::kInvalidGoal: return "invalid_goal";
  }
  return "unknown";
}

/// The result of a grid planner.
struct GridPlan {
  PlanStatus status = PlanStatus::kUnreachable;
  std::string summary;        ///< one line: what happened, or why not
  std::vector<Cell> cells;    ///< start ... goal (the goal actually used); empty unless found
  Cell goal_used;             ///< the goal, or the cell chosen within the goal tolerance
  double length = 0.0;  ///< [cells] octile length of `cells` (planner-specific cost in `cost`)
  double length_m = 0.0;      ///< [m] length * resolution
  double cost = 0.0;          ///< the planner's own path cost (= length for uniform grids)
  std::size_t expansions = 0; ///< cells settled / updated (planner specific, see its header)
  int passes = 0;             ///< raster passes (distance / path transform only)
  double time_ms = 0.0;       ///< wall time of the planning call

  bool found() const { return status == PlanStatus::kFound; }
};

/// The cost of one move (dx, dy) in cells: 1, sqrt(2), or the Euclidean length in general.
inline double stepLength(int dx, int dy) {
  const int ax = dx < 0 ? -dx : dx, ay = dy < 0 ? -dy : dy;
  if (ax + ay == 1) return 1.0;
  if (ax == 1 && ay == 1) return kSqrt2;
  return std::sqrt(static_cast<double>(ax * ax + ay * ay));
}

/// Whether the move from `a` to the 8-neighbour `b` is allowed on `mask` under `conn`: both
/// traversable, and for a diagonal both orthogonal cells traversable (no corner cutting).
/// `a` and `b` must differ by at most one in x and y.
inline bool moveAllowed(const Grid<std::uint8_t>& mask, const Cell& a, const Cell& b,
                        Connectivity conn) {
  const int dx = b.x - a.x, dy = b.y - a.y;
  if ((dx == 0 && dy == 0) || dx < -1 || dx > 1 || dy < -1 || dy > 1) return false;
  if (!mask.inBounds(a) || !mask.inBounds(b) || !mask[a] || !mask[b]) return false;
  if (dx != 0 && dy != 0) {
    if (conn == Connectivity::kFour) return false;
    return mask(a.x + dx, a.y) && mask(a.x, a.y + dy);
  }
  return true;
}

/// Octile length [cells] of a cell path (sum of the step lengths).
inline double pathLength(const std::vector<Cell>& cells) {
  double len = 0.0;
  for (std::size_t i = 1; i < cells.size(); ++i)
    len += stepLength(cells[i].x - cells[i - 1].x, cells[i].y - cells[i - 1].y);
  return len;
}

/// Number of orthogonal and diagonal moves of an 8-connected cell path (other steps ignored).
struct MoveCounts {
  std::size_t orthogonal = 0;
  std::size_t diagonal = 0;
  /// The length with sqrt(2) replaced by `sqrt2` (the older MovingAI files were computed with
  /// 1.41421, see docs/global_planning.md).
  double length(double sqrt2 = kSqrt2) const {
    return static_cast<double>(orthogonal) + static_cast<double>(diagonal) * sqrt2;
  }
};
inline MoveCounts countMoves(const std::vector<Cell>& cells) {
  MoveCounts m;
  for (std::size_t i = 1; i < cells.size(); ++i) {
    const int ax = std::abs(cells[i].x - cells[i - 1].x),
              ay = std::abs(cells[i].y - cells[i - 1].y);
    if (ax + ay == 1) ++m.orthogonal;
    else if (ax == 1 && ay == 1) ++m.diagonal;
  }
  return m;
}

/// Checks a cell path against the mask: consecutive cells are allowed moves. Returns an empty
/// string when valid, else a description of the first bad step.
inline std::string checkPath(const Grid<std::uint8_t>& mask, const std::vector<Cell>& cells,
                             Connectivity conn) {
  if (cells.empty()) return "empty path";
  for (std::size_t i = 0; i < cells.size(); ++i)
    if (!mask.inBounds(cells[i]) || !mask[cells[i]])
      return "cell " + std::to_string(i) + " (" + std::to_string(cells[i].x) + ", " +
             std::to_string(cells[i].y) + ") is not traversable";
  for (std::size_t i = 1; i < cells.size(); ++i)
    if (!moveAllowed(mask, cells[i - 1], cells[i], conn))
      return "step " + std::to_string(i) + " (" + std::to_string(cells[i - 1].x) + ", " +
             std::to_string(cells[i - 1].y) + ") -> (" + std::to_string(cells[i].x) + ", " +
             std::to_string(cells[i].y) + ") is not an allowed move";
  return "";
}

/// A mask from any predicate free(x, y) -> bool.
template <class Free>
Grid<std::uint8_t> makeMask(const GridInfo& info, Free&& free) {
  Grid<std::uint8_t> mask(info, 0);
  for (int y = 0; y < info.height; ++y)
    for (int x = 0; x < info.width; ++x) mask(x, y) = free(x, y) ? 1 : 0;
  return mask;
}

/// The C-space's free cells (cspace::kFree); `allow_unknown` adds cspace::kUnknown cells
/// (navfn's allow_unknown).
inline Grid<std::uint8_t> maskFromCSpace(const CSpace& cs, bool allow_unknown = false) {
  return makeMask(cs.cls.info(), [&](int x, int y) {
    const std::uint8_t c = cs.cls(x, y);
    return c == cspace::kFree || (allow_unknown && c == cspace::kUnknown);
  });
}

/// An occupancy grid's cells with 0 <= value < occupied_threshold (unknown -1 blocked unless
/// `allow_unknown`). MovingAI grids hold 0 / 100, so the default suits them.
inline Grid<std::uint8_t> maskFromOccupancy(const OccupancyGrid& grid,
                                            int occupied_threshold = occupancy::kOccupiedThreshold,
                                            bool allow_unknown = false) {
  return makeMask(grid.info(), [&](int x, int y) {
    const int v = grid(x, y);
    return v < 0 ? allow_unknown : v < occupied_threshold;
  });
}

/// A graded penalty grid from the costmap costs of a C-space, for the "graded cost" Dijkstra:
/// penalty = weight * cost / 252 for costs 0..252 (0 elsewhere; those cells are blocked in the
/// mask anyway). A move a->b then costs length * (1 + (penalty[a] + penalty[b]) / 2).
inline Grid<float> penaltyFromCostmap(const CSpace& cs, double weight) {
  if (!(weight >= 0.0) || !std::isfinite(weight))
    throw std::invalid_argument("penaltyFromCostmap: weight must be finite and >= 0 (got " +
                                std::to_string(weight) + ")");
  Grid<float> pen(cs.cost.info(), 0.0f);
  for (std::size_t i = 0; i < pen.size(); ++i) {
    const std::uint8_t c = cs.cost[i];
    pen[i] = c <= 252 ? static_cast<float>(weight * c / 252.0) : 0.0f;
  }
  return pen;
}

/// Milliseconds since `t0`.
inline double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace planning
}  // namespace harmonic_nav
