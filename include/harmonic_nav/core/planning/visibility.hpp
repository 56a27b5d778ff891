// Any-angle shortest paths on a grid by the reduced visibility graph of its obstacle polygons.
//
// The model (exact on the grid): obstacles are the union of the blocked cells of a mask (the
// C-space's, so they are already grown by the robot radius + tolerance; cells outside the map
// are blocked) as closed unit squares. A path is a polyline through the closure of the free
// cells: it may touch a blocked square but not enter its interior, and it may not squeeze
// through a point where two blocked cells touch diagonally (a "pinch"), as the 8-connected grid
// planners allow no corner cutting. Every 8-connected cell path is such a path, so the shortest
// one here is at most as long as grid Dijkstra's.
//
// The method:
//  1. Contour tracing: the boundary between blocked and free cells as closed rings of grid
//     corners (free space on the left), collinear corners dropped: rectilinear polygons.
//  2. Simplification: Douglas-Peucker (boost::geometry::simplify) of each ring's convex corners
//     with the tolerance [m]. It keeps a subset of those corners, so the obstacles the path is
//     checked against never change; tolerance 0 (the default) keeps every corner and the result
//     is the exact optimum, a tolerance > 0 drops corners of staircases (fewer graph nodes,
//     the path can get longer or, in the worst case, not be found).
//  3. Nodes: the kept convex obstacle corners (grid corners with exactly one blocked cell of
//     four, and the pinch corners, one node per free side) - the only places a shortest path
//     turns. Edges are bitangent: the line through both ends leaves the obstacles on one side at
//     each end, and the segment is free on the grid (segmentFree, exact integer arithmetic).
//  4. A* (Dijkstra with the consistent Euclidean heuristic) on that graph with the start and
//     goal cell centres, edges found lazily at each settled node; only taut continuations
//     (turning around the corner's blocked cell) are tried, which loses no shortest path.
// The points returned are the nodes and every convex corner a segment touches on its way, each
// nudged 1e-4 cells off its corner into the free cell opposite (a reader that maps a point to
// its cell sees free space, and the nudged segments keep off the corners).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "harmonic_nav/core/grid.hpp"
#include "harmonic_nav/core/planning/common.hpp"

namespace harmonic_nav {
namespace planning {

struct VisibilityOptions {
  /// [m] Douglas-Peucker tolerance of the ring simplification; 0 = exact (every corner kept).
  double simplify_tolerance = 0.0;
  void validate() const;  ///< throws std::invalid_argument naming the key and value
};

/// A point in half-cell units: corner (X, Y) of the grid is (2X, 2Y), the centre of cell (x, y)
/// is (2x + 1, 2y + 1). Integers, so the segment tests are exact.
struct HalfPoint {
  std::int64_t x = 0, y = 0;
};

/// The obstacle polygons of a mask (nonzero = free).
struct ObstacleRings {
  std::vector<std::vector<Cell>> rings;  ///< corners (X, Y) of each ring, free space on the left
  std::size_t corners = 0;               ///< ring corners after the collinear ones are dropped
  std::size_t kept = 0;                  ///< ring corners after simplification (convex only if > 0)
};
ObstacleRings traceObstacleRings(const Grid<std::uint8_t>& mask, double tolerance_cells = 0.0);

/// Whether the segment a-b stays in the closure of the free cells of `mask`: it meets no
/// blocked cell's interior, runs along no edge between two blocked cells, and passes (strictly
/// between its ends) through no pinch corner (two blocked cells touching diagonally).
bool segmentFree(const Grid<std::uint8_t>& mask, const HalfPoint& a, const HalfPoint& b);

struct VisibilityPlan {
  PlanStatus status = PlanStatus::kUnreachable;
  std::string summary;
  std::vector<double> xs, ys;     ///< path points [cells, grid frame], start ... goal, nudged
  std::vector<HalfPoint> points;  ///< the same, exact (corners and the two cell centres)
  double length = 0.0;            ///< [cells] exact length of `points`
  double length_m = 0.0;
  std::size_t rings = 0, ring_corners = 0, kept_corners = 0;
  std::size_t nodes = 0;          ///< graph nodes (kept convex corners, pinch sides twice)
  std::size_t expansions = 0;     ///< nodes settled by A*
  std::size_t segment_tests = 0;  ///< segmentFree calls (edges examined)
  std::size_t edges_visible = 0;  ///< of those, free
  double time_ms = 0.0;
  bool found() const { return status == PlanStatus::kFound; }
};

/// Shortest path from the centre of `start` to the centre of `goal` (both free in `mask`).
VisibilityPlan planVisibility(const Grid<std::uint8_t>& mask, const Cell& start, const Cell& goal,
                              const VisibilityOptions& options = {});

}  // namespace planning
}  // namespace harmonic_nav
