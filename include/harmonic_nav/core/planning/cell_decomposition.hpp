// Cell decomposition planners: the free space of a mask cut into cells, the cells' adjacency
// graph, Dijkstra over it, and a path through the portals (shared edges) of the cells.
//
//  - Trapezoidal (exact, vertical cell decomposition on the grid): each column's free runs
//    (maximal intervals of free cells); a run continues the cell of the run beside it in the
//    previous column when the two overlap one-to-one (each overlaps no other run), and starts a
//    new cell at every event where runs appear, vanish, split or merge - the grid version of the
//    vertical lines through the obstacle vertices. Each cell is x-monotone with one interval per
//    column (its floor and ceiling are staircases, so not convex). Cells cover the free cells
//    exactly and are disjoint.
//  - Quadtree (approximate, "mixed" cells): the map's bounding power-of-two square split in four
//    while it holds free and blocked cells; an all-free square is a free cell, an all-blocked one
//    is dropped, and a mixed square of side <= min_leaf is not split further and counts as
//    blocked (the approximation: min_leaf 1, the default, is exact on the grid).
// Portals: maximal runs of grid edges between two cells along one grid line, a run longer than
// portal_span cut into equal pieces (the midpoint of a long shared edge can be far from where a
// good path crosses it: on Willow one midpoint per run gives paths 2.2x the shortest); the
// graph's nodes are the portals (plus the start and the goal), joined when they border the same
// cell, with the distance between the portals' midpoints as the weight. The path: the start cell
// centre, the two cells across the middle of each portal, the goal; within a cell the straight
// segment when it is free on the grid (segmentFree of visibility.hpp), else a staircase walk inside
// the cell.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "harmonic_nav/core/grid.hpp"
#include "harmonic_nav/core/planning/common.hpp"

namespace harmonic_nav {
namespace planning {

enum class Decomposition { kTrapezoidal, kQuadtree };
const char* toString(Decomposition d);
Decomposition decompositionFromString(const std::string& s);  ///< "trapezoidal", "quadtree"

struct CellDecompositionOptions {
  Decomposition method = Decomposition::kTrapezoidal;
  /// quadtree: mixed squares of this side [cells] or less stay blocked (1..4096)
  int min_leaf = 1;
  /// [cells] a shared edge run longer than this is cut into equal pieces of at most this many
  /// edges, each a portal (a graph node); 0 = one portal per run (midpoints only)
  int portal_span = 16;
  void validate() const;  ///< throws std::invalid_argument naming the key and value
};

/// One cell: columns x0..x1, free rows lo[i]..hi[i] in column x0 + i.
struct DecompCell {
  int x0 = 0, x1 = -1;
  std::vector<int> lo, hi;
  bool contains(const Cell& c) const {
    return c.x >= x0 && c.x <= x1 && c.y >= lo[static_cast<std::size_t>(c.x - x0)] &&
           c.y <= hi[static_cast<std::size_t>(c.x - x0)];
  }
  std::size_t area() const;
};

/// A shared edge run between cells a and b; ca (in a) and cb (in b) face each other across its
/// middle edge.
struct Portal {
  int a = -1, b = -1;
  Cell ca, cb;
  int length = 0;  ///< [cells] edges in the run
};

struct CellDecomposition {
  Decomposition method = Decomposition::kTrapezoidal;
  std::vector<DecompCell> cells;
  Grid<int> cell_of;  ///< cell index; -1 blocked or in a mixed leaf
  std::vector<Portal> portals;
  std::vector<std::vector<int>> portals_of;  ///< per cell, the portals on its border
  std::size_t mixed_leaves = 0;              ///< quadtree: mixed squares left blocked
  std::size_t mixed_free_cells = 0;          ///< free cells lost in them
  double time_ms = 0.0;
  std::string summary() const;
};

CellDecomposition decompose(const Grid<std::uint8_t>& mask,
                            const CellDecompositionOptions& options = {});

struct CellPlan {
  PlanStatus status = PlanStatus::kUnreachable;
  std::string summary;
  std::vector<int> cells;       ///< decomposition cells passed, start's ... goal's
  std::vector<Cell> waypoints;  ///< cell centres of the path's turning points, start ... goal
  double length = 0.0;          ///< [cells] Euclidean length of the polyline
  double length_m = 0.0;
  std::size_t expansions = 0;  ///< graph nodes settled
  std::size_t graph_nodes = 0, graph_edges = 0;
  double time_ms = 0.0;
  bool found() const { return status == PlanStatus::kFound; }
};

/// Path from the centre of `start` to the centre of `goal` through the decomposition of `mask`.
CellPlan planCells(const CellDecomposition& dec, const Grid<std::uint8_t>& mask, const Cell& start,
                   const Cell& goal);

}  // namespace planning
}  // namespace harmonic_nav
