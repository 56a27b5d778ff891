// Jarvis's distance transform for path planning (seed 003): distances propagated from the goal
// through free space by a forward raster scan and an inverse raster scan, repeated until
// nothing changes; the path is the steepest descent from the start, and a start on a plateau
// (no downhill neighbour, value infinite) is unreachable.
//
//   DistanceTransformOptions o;  o.metric = DistanceMetric::kOctile;
//   DistanceTransform dt = distanceTransform(mask, {goal}, o);      // values in cells
//   GridPlan p = descendTransform(dt, mask, start);                 // or planDistanceTransform
//
// Metrics (values always reported in cells, i.e. divided by the orthogonal weight):
//   kOctile       1, sqrt 2                 (equals Dijkstra's octile lengths, see tests)
//   kChamfer34    3, 4          (/ 3)
//   kChamfer5711  5, 7, 11      (/ 5)       adds the 8 knight moves (2, 1); needs 8-connectivity
// Diagonal moves obey the no-corner-cutting rule (both orthogonal cells traversable); a knight
// move (2, 1) needs the two cells its segment crosses, (1, 0) and (1, 1), traversable.
// 4-connectivity uses the orthogonal moves only (any metric then is the 4-connected length).
//
// The same raster engine computes Zelinsky's path transform (path_transform.hpp): each cell
// may carry an extra cost paid when the path leaves it.
#pragma once

#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "harmonic_nav/core/planning/common.hpp"

namespace harmonic_nav {
namespace planning {

enum class DistanceMetric { kOctile, kChamfer34, kChamfer5711 };

inline const char* toString(DistanceMetric m) {
  switch (m) {
    case DistanceMetric::kOctile: return "octile";
    case DistanceMetric::kChamfer34: return "chamfer34";
    case DistanceMetric::kChamfer5711: return "chamfer5711";
  }
  return "unknown";
}
/// "octile", "chamfer34" or "chamfer5711"; std::invalid_argument otherwise.
inline DistanceMetric distanceMetricFromString(const std::string& s) {
  if (s == "octile") return DistanceMetric::kOctile;
  if (s == "chamfer34") return DistanceMetric::kChamfer34;
  if (s == "chamfer5711") return DistanceMetric::kChamfer5711;
  throw std::invalid_argument("distance metric must be octile, chamfer34 or chamfer5711 (got '" +
                              s + "')");
}

struct DistanceTransformOptions {
  DistanceMetric metric = DistanceMetric::kOctile;
  Connectivity connectivity = Connectivity::kEight;
  int max_passes = 100000;  ///< forward+inverse scan pairs before giving up (> 0)

  void validate() const {
    if (connectivity != Connectivity::kFour && connectivity != Connectivity::kEight)
      throw std::invalid_argument("DistanceTransformOptions.connectivity must be 4 or 8");
    if (metric == DistanceMetric::kChamfer5711 && connectivity != Connectivity::kEight)
      throw std::invalid_argument(
          "DistanceTransformOptions.metric chamfer5711 needs connectivity 8 (it adds knight "
          "moves)");
    if (max_passes <= 0)
      throw std::invalid_argument("DistanceTransformOptions.max_passes must be > 0 (got " +
                                  std::to_string(max_passes) + ")");
  }
};

/// The transform: value[c] = cost from c to the nearest goal [cells]; infinity on blocked
/// cells and cells not connected to a goal.
struct DistanceTransform {
  Grid<double> value;
  DistanceMetric metric = DistanceMetric::kOctile;
  Connectivity connectivity = Connectivity::kEight;
  int passes = 0;            ///< scan pairs run (the last one changed nothing, if converged)
  std::size_t updates = 0;   ///< cell values lowered, over all passes
  bool converged = false;    ///< false only when max_passes ran out
  std::size_t goals_used = 0;  ///< goals that were traversable
  double time_ms = 0.0;
};

namespace detail {

/// One move of the raster engine.
struct RasterMove {
  int dx, dy;
  double w;  ///< [cells]
};

/// The move set of a metric: orthogonal first, then diagonals, then knight moves.
inline std::vector<RasterMove> rasterMoves(DistanceMetric metric, Connectivity conn) {
  std::vector<RasterMove> m = {{1, 0, 1.0}, {0, 1, 1.0}, {-1, 0, 1.0}, {0, -1, 1.0}};
  if (conn == Connectivity::kFour) return m;
  double diag = kSqrt2, knight = 0.0;
  if (metric == DistanceMetric::kChamfer34) diag = 4.0 / 3.0;
  if (metric == DistanceMetric::kChamfer5711) {
    diag = 7.0 / 5.0;
    knight = 11.0 / 5.0;
  }
  for (int sy = -1; sy <= 1; sy += 2)
    for (int sx = -1; sx <= 1; sx += 2) m.push_back({sx, sy, diag});
  if (knight > 0.0)
    for (int sy = -1; sy <= 1; sy += 2)
      for (int sx = -1; sx <= 1; sx += 2) {
        m.push_back({2 * sx, sy, knight});
        m.push_back({sx, 2 * sy, knight});
      }
  return m;
}

/// Whether move (dx, dy) from (x, y) is allowed: target in bounds and traversable, and the
/// cells the move passes traversable (no corner cutting). (x, y) itself is not checked.
inline bool rasterMoveOk(const Grid<std::uint8_t>& mask, int x, int y, int dx, int dy) {
  const int nx = x + dx, ny = y + dy;
  if (!mask.inBounds(nx, ny) || !mask(nx, ny)) return false;
  const int ax = dx < 0 ? -dx : dx, ay = dy < 0 ? -dy : dy;
  const int sx = dx > 0 ? 1 : (dx < 0 ? -1 : 0), sy = dy > 0 ? 1 : (dy < 0 ? -1 : 0);
  if (ax == 1 && ay == 1) return mask(x + sx, y) && mask(x, y + sy);
  if (ax == 2) return mask(x + sx, y) && mask(x + sx, y + sy);
  if (ay == 2) return mask(x, y + sy) && mask(x + sx, y + sy);
  return true;
}

/// Raster transform: v[goal] = cell_cost[goal]; v[c] = min over moves of v[c + m] + m.w +
/// cell_cost[c]. cell_cost may be null (all 0). Forward scans read the neighbours that the
/// scan has already visited (rows below, cells to the left), inverse scans the mirror.
inline DistanceTransform rasterTransform(const Grid<std::uint8_t>& mask,
                                         const std::vector<Cell>& goals,
                                         const DistanceTransformOptions& opt,
                                         const Grid<double>* cell_cost) {
  opt.validate();
  const auto t0 = std::chrono::steady_clock::now();
  const double inf = std::numeric_limits<double>::infinity();
  DistanceTransform r;
  r.metric = opt.metric;
  r.connectivity = opt.connectivity;
  r.value = Grid<double>(mask.info(), inf);
  const int w = mask.width(), h = mask.height();
  auto cc = [&](int x, int y) { return cell_cost ? (*cell_cost)(x, y) : 0.0; };
  for (const Cell& g : goals)
    if (mask.inBounds(g) && mask[g]) {
      r.value[g] = cc(g.x, g.y);
      ++r.goals_used;
    }
  if (r.goals_used == 0) {
    r.converged = true;
    r.time_ms = msSince(t0);
    return r;
  }
  const std::vector<RasterMove> all = rasterMoves(opt.metric, opt.connectivity);
  // Padded copies (2 blocked cells around the map, the reach of a knight move), so the scans
  // need no bounds checks. A move is allowed when its target and the cells it passes (for a
  // diagonal both orthogonals, for a knight move (2, 1) the cells (1, 0) and (1, 1)) are
  // traversable -- the rule of rasterMoveOk.
  const int pw = w + 4;
  const std::size_t pn = static_cast<std::size_t>(pw) * static_cast<std::size_t>(h + 4);
  auto pidx = [pw](int x, int y) { return static_cast<std::int64_t>(y + 2) * pw + (x + 2); };
  std::vector<std::uint8_t> pm(pn, 0);
  std::vector<double> pv(pn, inf), pc(cell_cost ? pn : 0, 0.0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::int64_t q = pidx(x, y);
      pm[static_cast<std::size_t>(q)] = mask(x, y) ? 1 : 0;
      pv[static_cast<std::size_t>(q)] = r.value(x, y);
      if (cell_cost) pc[static_cast<std::size_t>(q)] = (*cell_cost)(x, y);
    }
  struct PMove {
    std::int64_t off, g1, g2;
    int gates;
    double w;
  };
  // Forward scan (y up, x up) reads moves pointing to already-visited cells: dy < 0, or
  // dy == 0 and dx < 0. The inverse scan reads the others.
  std::vector<PMove> fwd, bwd;
  for (const RasterMove& m : all) {
    const int ax = m.dx < 0 ? -m.dx : m.dx, ay = m.dy < 0 ? -m.dy : m.dy;
    const int sx = m.dx > 0 ? 1 : (m.dx < 0 ? -1 : 0), sy = m.dy > 0 ? 1 : (m.dy < 0 ? -1 : 0);
    PMove pm_{static_cast<std::int64_t>(m.dy) * pw + m.dx, 0, 0, 0, m.w};
    if (ax == 1 && ay == 1) {
      pm_.g1 = sx;
      pm_.g2 = static_cast<std::int64_t>(sy) * pw;
      pm_.gates = 2;
    } else if (ax == 2) {
      pm_.g1 = sx;
      pm_.g2 = static_cast<std::int64_t>(sy) * pw + sx;
      pm_.gates = 2;
    } else if (ay == 2) {
      pm_.g1 = static_cast<std::int64_t>(sy) * pw;
      pm_.g2 = static_cast<std::int64_t>(sy) * pw + sx;
      pm_.gates = 2;
    }
    ((m.dy < 0 || (m.dy == 0 && m.dx < 0)) ? fwd : bwd).push_back(pm_);
  }
  const std::uint8_t* M = pm.data();
  double* V = pv.data();
  const bool costs = cell_cost != nullptr;
  auto relax = [&](std::int64_t q, const std::vector<PMove>& moves) {
    if (!M[q]) return false;
    double best = V[q];
    const double own = costs ? pc[static_cast<std::size_t>(q)] : 0.0;
    for (const PMove& m : moves) {
      if (!M[q + m.off]) continue;
      if (m.gates && !(M[q + m.g1] && M[q + m.g2])) continue;
      const double cand = V[q + m.off] + m.w + own;
      if (cand < best) best = cand;
    }
    if (best < V[q]) {
      V[q] = best;
      return true;
    }
    return false;
  };
  while (r.passes < opt.max_passes) {
    ++r.passes;
    std::size_t changed = 0;
    for (int y = 0; y < h; ++y) {
      const std::int64_t row = pidx(0, y);
      for (int x = 0; x < w; ++x) changed += relax(row + x, fwd) ? 1 : 0;
    }
    for (int y = h - 1; y >= 0; --y) {
      const std::int64_t row = pidx(0, y);
      for (int x = w - 1; x >= 0; --x) changed += relax(row + x, bwd) ? 1 : 0;
    }
    r.updates += changed;
    if (changed == 0) {
      r.converged = true;
      break;
    }
  }
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) r.value(x, y) = V[pidx(x, y)];
  r.time_ms = msSince(t0);
  return r;
}

/// Steepest descent on a converged transform: at each cell the allowed move m minimising
/// value[c + m] + m.w (the exact Bellman predecessor; for the distance transform this is the
/// neighbour that drops the value most per step cost). Stops at a goal (the value equals the
/// cell's own cost there).
inline GridPlan descendRaster(const DistanceTransform& t, const Grid<std::uint8_t>& mask,
                              const Cell& start, const Grid<double>* cell_cost, const char* name) {
  const auto t0 = std::chrono::steady_clock::now();
  GridPlan r;
  r.passes = t.passes;
  r.expansions = t.updates;
  if (!mask.inBounds(start) || !mask[start]) {
    r.status = PlanStatus::kInvalidStart;
    r.summary = std::string(name) + ": start cell is outside the grid or blocked";
    return r;
  }
  if (t.goals_used == 0) {
    r.status = PlanStatus::kInvalidGoal;
    r.summary = std::string(name) + ": no goal cell is traversable";
    return r;
  }
  const double inf = std::numeric_limits<double>::infinity();
  if (!(t.value[start] < inf)) {
    r.status = PlanStatus::kUnreachable;
    r.summary = std::string(name) + ": start lies on a plateau (value infinite): goal unreachable";
    r.time_ms = t.time_ms + msSince(t0);
    return r;
  }
  const std::vector<RasterMove> moves = rasterMoves(t.metric, t.connectivity);
  Cell c = start;
  r.cells.push_back(c);
  const std::size_t limit = mask.size() + 1;
  while (r.cells.size() <= limit) {
    const double own = cell_cost ? (*cell_cost)[c] : 0.0;
    if (t.value[c] <= own) break;  // a goal: nothing lower to reach
    double best = inf;
    Cell bn = c;
    for (const RasterMove& m : moves) {
      if (!rasterMoveOk(mask, c.x, c.y, m.dx, m.dy)) continue;
      const Cell n{c.x + m.dx, c.y + m.dy};
      if (!(t.value[n] < t.value[c])) continue;
      const double cand = t.value[n] + m.w;
      if (cand < best) {
        best = cand;
        bn = n;
      }
    }
    if (bn == c) {
      r.cells.clear();
      r.status = PlanStatus::kUnreachable;
      r.summary = std::string(name) + ": descent met a plateau before the goal";
      r.time_ms = t.time_ms + msSince(t0);
      return r;
    }
    c = bn;
    r.cells.push_back(c);
  }
  r.goal_used = c;
  r.status = PlanStatus::kFound;
  r.cost = t.value[start];
  r.length = pathLength(r.cells);
  r.length_m = r.length * mask.resolution();
  r.time_ms = t.time_ms + msSince(t0);
  r.summary = std::string(name) + " (" + toString(t.metric) + ", " + toString(t.connectivity) +
              "-connected): found, " + std::to_string(r.cells.size()) + " cells, length " +
              std::to_string(r.length_m) + " m, " + std::to_string(t.passes) + " passes, " +
              std::to_string(r.time_ms) + " ms";
  return r;
}

}  // namespace detail

/// Jarvis's distance transform from `goals` over the traversable cells of `mask`.
inline DistanceTransform distanceTransform(const Grid<std::uint8_t>& mask,
                                           const std::vector<Cell>& goals,
                                           const DistanceTransformOptions& opt = {}) {
  return detail::rasterTransform(mask, goals, opt, nullptr);
}

/// The path from `start` by steepest descent on `dt` (computed on the same mask).
inline GridPlan descendTransform(const DistanceTransform& dt, const Grid<std::uint8_t>& mask,
                                 const Cell& start) {
  return detail::descendRaster(dt, mask, start, nullptr, "distance transform");
}

/// distanceTransform from the goal, then descent from the start. The goal outside the grid or
/// blocked is kInvalidGoal; a start on a plateau is kUnreachable.
inline GridPlan planDistanceTransform(const Grid<std::uint8_t>& mask, const Cell& start,
                                      const Cell& goal, const DistanceTransformOptions& opt = {}) {
  opt.validate();
  if (!mask.inBounds(goal) || !mask[goal]) {
    GridPlan r;
    r.status = PlanStatus::kInvalidGoal;
    r.summary = "distance transform: goal cell is outside the grid or blocked";
    return r;
  }
  if (!mask.inBounds(start) || !mask[start]) {
    GridPlan r;
    r.status = PlanStatus::kInvalidStart;
    r.summary = "distance transform: start cell is outside the grid or blocked";
    return r;
  }
  const DistanceTransform dt = distanceTransform(mask, {goal}, opt);
  return descendTransform(dt, mask, start);
}

}  // namespace planning
}  // namespace harmonic_nav
