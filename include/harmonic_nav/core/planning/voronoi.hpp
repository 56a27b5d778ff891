// A Voronoi roadmap from the exact EDT (seed 001, "Voronoi Diagram"): the ridge of maximal
// clearance, i.e. the traversable cells where the nearest obstacle jumps between two
// neighbouring cells (the two nearest obstacle cells lie at least min_site_separation apart),
// as a weighted graph (8-adjacent ridge cells, octile weights, no corner cutting). A query
// joins the start and the goal to the ridge (shortest grid path to the nearest ridge cell) and
// searches the graph with Dijkstra (graphDijkstra).
//
//   VoronoiRoadmap rm = buildVoronoiRoadmap(mask);
//   GridPlan p = planVoronoi(rm, mask, start, goal);
//
// When the discrete ridge is broken between the start's and the goal's ridge cells (narrow
// gaps can break it) although the two are connected, planVoronoi falls back to the grid
// Dijkstra path and says so in the summary; kUnreachable means start and goal are not connected
// at all.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <string>
#include <utility>
#include <vector>

#include "harmonic_nav/core/edt.hpp"
#include "harmonic_nav/core/planning/common.hpp"
#include "harmonic_nav/core/planning/dijkstra.hpp"

namespace harmonic_nav {
namespace planning {

struct VoronoiOptions {
  /// [cells] a cell is on the ridge when a 4-neighbour's nearest obstacle cell lies at least
  /// this far from its own nearest obstacle cell (> 1, else plain wall cells would qualify).
  double min_site_separation = 2.0;
  /// ... and at least this multiple of the cell's own clearance [cells]: the two obstacle
  /// cells then subtend a wide angle at the cell (1.0: 60 degrees), which drops the spurs that
  /// bumps of a ragged wall grow, but also breaks the ridge at many junctions (Intel Lab:
  /// 58 of 145 test queries fell back to the grid path with 1.0, 1 with 0). 0 keeps every jump.
  double min_separation_ratio = 0.0;
  /// The map border counts as an obstacle (ridges then also run between walls and the border).
  bool border_is_obstacle = true;
  /// [m] ridge cells with less clearance (distance to the nearest blocked cell) are dropped.
  double min_clearance = 0.0;

  void validate() const {
    if (!(min_site_separation > 1.0) || !std::isfinite(min_site_separation))
      throw std::invalid_argument(
          "VoronoiOptions.min_site_separation must be finite and > 1 [cells] (got " +
          std::to_string(min_site_separation) + ")");
    if (!(min_separation_ratio >= 0.0) || !std::isfinite(min_separation_ratio))
      throw std::invalid_argument(
          "VoronoiOptions.min_separation_ratio must be finite and >= 0 (got " +
          std::to_string(min_separation_ratio) + ")");
    if (!(min_clearance >= 0.0) || !std::isfinite(min_clearance))
      throw std::invalid_argument("VoronoiOptions.min_clearance must be finite and >= 0 [m] (got " +
                                  std::to_string(min_clearance) + ")");
  }
};

struct VoronoiRoadmap {
  Grid<std::uint8_t> ridge;        ///< 1 on ridge cells
  Grid<float> clearance;  ///< [m] distance to the nearest blocked cell (border included if so set)
  WeightedGraph graph;             ///< one node per ridge cell
  Grid<std::int32_t> node;         ///< node id per cell, -1 off the ridge
  std::vector<Cell> cell_of_node;
  std::size_t edges = 0;
  double time_ms = 0.0;
};

inline VoronoiRoadmap buildVoronoiRoadmap(const Grid<std::uint8_t>& mask,
                                          const VoronoiOptions& opt = {}) {
  opt.validate();
  const auto t0 = std::chrono::steady_clock::now();
  VoronoiRoadmap rm;
  const int w = mask.width(), h = mask.height();
  // EDT on a grid one cell larger on every side, so that the border can be a site.
  GridInfo pi = mask.info();
  pi.width = w + 2;
  pi.height = h + 2;
  const int b = opt.border_is_obstacle ? 1 : 0;
  Grid<std::int32_t> nearest;
  const Grid<float> d = euclideanDistanceTransform(
      pi,
      [&](int x, int y) {
        if (x == 0 || y == 0 || x == w + 1 || y == h + 1) return b == 1;
        return mask(x - 1, y - 1) == 0;
      },
      &nearest);
  rm.clearance = Grid<float>(mask.info(), 0.0f);
  rm.ridge = Grid<std::uint8_t>(mask.info(), 0);
  rm.node = Grid<std::int32_t>(mask.info(), -1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) rm.clearance(x, y) = d(x + 1, y + 1);
  const double sep2 = opt.min_site_separation * opt.min_site_separation;
  auto site = [&](int x, int y) { return nearest(x + 1, y + 1); };
  const int pw = w + 2;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!mask(x, y) || rm.clearance(x, y) < opt.min_clearance) continue;
      const std::int32_t s = site(x, y);
      if (s < 0) continue;
      const double own = rm.clearance(x, y) / mask.resolution() * opt.min_separation_ratio;
      const double need2 = std::max(sep2, own * own);
      for (int j = 0; j < 4; ++j) {
        const int nx = x + kNeighbourDx[j], ny = y + kNeighbourDy[j];
        if (!mask.inBounds(nx, ny) || !mask(nx, ny)) continue;
        const std::int32_t t = site(nx, ny);
        if (t < 0 || t == s) continue;
        const double dx = s % pw - t % pw, dy = s / pw - t / pw;
        if (dx * dx + dy * dy >= need2) {
          rm.ridge(x, y) = 1;
          break;
        }
      }
    }
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (rm.ridge(x, y)) {
        rm.node(x, y) = rm.graph.addNode();
        rm.cell_of_node.push_back(Cell{x, y});
      }
  // Edges to the E, N, NE, NW neighbours (each pair once).
  const int dxs[4] = {1, 0, 1, -1}, dys[4] = {0, 1, 1, 1};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!rm.ridge(x, y)) continue;
      for (int j = 0; j < 4; ++j) {
        const Cell a{x, y}, n{x + dxs[j], y + dys[j]};
        if (!mask.inBounds(n) || !rm.ridge[n] || !moveAllowed(mask, a, n, Connectivity::kEight))
          continue;
        rm.graph.addEdge(rm.node[a], rm.node[n], stepLength(dxs[j], dys[j]));
        ++rm.edges;
      }
    }
  rm.time_ms = msSince(t0);
  return rm;
}

namespace detail {

/// Shortest 8-connected grid path from `from` to the first settled cell where stop(cell) is
/// true; empty when none is reachable.
template <class Stop>
std::vector<Cell> searchUntil(const Grid<std::uint8_t>& mask, const Cell& from, Stop&& stop) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> dist(mask.size(), inf);
  std::vector<std::int32_t> parent(mask.size(), -1);
  using Item = std::pair<double, std::int32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  const GridInfo& info = mask.info();
  const auto s = static_cast<std::int32_t>(info.index(from));
  dist[static_cast<std::size_t>(s)] = 0.0;
  open.push({0.0, s});
  while (!open.empty()) {
    const auto [dc, ci] = open.top();
    open.pop();
    if (dc > dist[static_cast<std::size_t>(ci)]) continue;
    const Cell c = info.cellOf(static_cast<std::size_t>(ci));
    if (stop(c)) {
      std::vector<Cell> path;
      for (std::int32_t p = ci; p >= 0; p = parent[static_cast<std::size_t>(p)])
        path.push_back(info.cellOf(static_cast<std::size_t>(p)));
      std::reverse(path.begin(), path.end());
      return path;
    }
    for (int j = 0; j < 8; ++j) {
      const Cell n{c.x + kNeighbourDx[j], c.y + kNeighbourDy[j]};
      if (!moveAllowed(mask, c, n, Connectivity::kEight)) continue;
      const std::size_t ni = info.index(n);
      const double nd = dc + stepLength(kNeighbourDx[j], kNeighbourDy[j]);
      if (nd < dist[ni]) {
        dist[ni] = nd;
        parent[ni] = ci;
        open.push({nd, static_cast<std::int32_t>(ni)});
      }
    }
  }
  return {};
}

}  // namespace detail

inline GridPlan planVoronoi(const VoronoiRoadmap& rm, const Grid<std::uint8_t>& mask,
                            const Cell& start, const Cell& goal) {
  const auto t0 = std::chrono::steady_clock::now();
  GridPlan r;
  r.goal_used = goal;
  auto fail = [&](PlanStatus s, const std::string& why) {
    r.status = s;
    r.summary = "voronoi: " + why;
    r.time_ms = msSince(t0);
    return r;
  };
  if (!mask.inBounds(start) || !mask[start])
    return fail(PlanStatus::kInvalidStart, "start cell is outside the grid or blocked");
  if (!mask.inBounds(goal) || !mask[goal])
    return fail(PlanStatus::kInvalidGoal, "goal cell is outside the grid or blocked");
  // Join the start to the ridge; the goal may come first (then the direct path is the plan).
  const std::vector<Cell> head =
      detail::searchUntil(mask, start, [&](const Cell& c) { return rm.ridge[c] || c == goal; });
  std::vector<Cell> cells;
  bool fallback = false;
  if (!head.empty() && head.back() == goal) {
    cells = head;
  } else {
    std::vector<Cell> tail;
    GraphPath gp;
    if (!head.empty()) {
      tail = detail::searchUntil(mask, goal, [&](const Cell& c) { return rm.ridge[c] != 0; });
      if (!tail.empty()) {
        gp = graphDijkstra(rm.graph, rm.node[head.back()], rm.node[tail.back()]);
        r.expansions = gp.expansions;
      }
    }
    if (!head.empty() && !tail.empty() && gp.status == PlanStatus::kFound) {
      cells = head;
      for (std::size_t i = 1; i < gp.nodes.size(); ++i)
        cells.push_back(rm.cell_of_node[static_cast<std::size_t>(gp.nodes[i])]);
      for (std::size_t i = tail.size() - 1; i-- > 0;) cells.push_back(tail[i]);
    } else {
      // No ridge route: are start and goal connected at all?
      GridSearch gs(mask);
      GridPlan direct = gs.dijkstra(start, goal);
      if (!direct.found())
        return fail(PlanStatus::kUnreachable, "goal not connected to the start");
      cells = std::move(direct.cells);
      fallback = true;
    }
  }
  r.cells = std::move(cells);
  r.status = PlanStatus::kFound;
  r.length = pathLength(r.cells);
  r.cost = r.length;
  r.length_m = r.length * mask.resolution();
  r.time_ms = msSince(t0);
  r.summary = "voronoi: found, " + std::to_string(r.cells.size()) + " cells, length " +
              std::to_string(r.length_m) + " m" +
              (fallback ? " (ridge broken between start and goal: grid Dijkstra path used)" : "");
  return r;
}

}  // namespace planning
}  // namespace harmonic_nav
