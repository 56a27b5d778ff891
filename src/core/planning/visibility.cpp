// The reduced visibility graph planner (include/harmonic_nav/core/planning/visibility.hpp).
#include "harmonic_nav/core/planning/visibility.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <unordered_set>
#include <utility>

#include <boost/geometry.hpp>
#include <boost/geometry/geometries/linestring.hpp>
#include <boost/geometry/geometries/point_xy.hpp>

namespace harmonic_nav {
namespace planning {

namespace {

namespace bg = boost::geometry;
using BgPoint = bg::model::d2::point_xy<double>;
using BgLine = bg::model::linestring<BgPoint>;

constexpr double kNudge = 1e-4;  // [cells] output points off the corners, into free space

bool blocked(const Grid<std::uint8_t>& m, std::int64_t x, std::int64_t y) {
  return x < 0 || y < 0 || x >= m.width() || y >= m.height() ||
         !m(static_cast<int>(x), static_cast<int>(y));
}

// The four cells around corner (X, Y): bit 0 (-,-), bit 1 (+,-), bit 2 (-,+), bit 3 (+,+).
int quadrants(const Grid<std::uint8_t>& m, std::int64_t X, std::int64_t Y) {
  return (blocked(m, X - 1, Y - 1) ? 1 : 0) | (blocked(m, X, Y - 1) ? 2 : 0) |
         (blocked(m, X - 1, Y) ? 4 : 0) | (blocked(m, X, Y) ? 8 : 0);
}

// A convex obstacle corner (one blocked cell of four) or a pinch (a diagonal pair).
bool isCornerOrPinch(int q) {
  return q == 1 || q == 2 || q == 4 || q == 8 || q == 9 || q == 6;
}

std::int64_t floorDiv2(double v) {
  return static_cast<std::int64_t>(std::floor(v / 2.0));
}

struct Node {
  HalfPoint p;
  int kind;    // 0 convex corner (q = blocked side), 1 pinch side (q = free side), 2 start/goal
  int qx, qy;  // quadrant signs
};

// Whether a segment leaving node n in direction (dx, dy) is tangent to the obstacles there.
bool tangentAt(const Node& n, std::int64_t dx, std::int64_t dy) {
  if (n.kind == 0) {
    const std::int64_t a = n.qx * dx, b = n.qy * dy;
    return !((a > 0 && b > 0) || (a < 0 && b < 0));
  }
  if (n.kind == 1) return n.qx * dx >= 0 && n.qy * dy >= 0;
  return true;
}

double dist(const HalfPoint& a, const HalfPoint& b) {
  return 0.5 * std::hypot(static_cast<double>(b.x - a.x), static_cast<double>(b.y - a.y));
}

// Calls f(X, Y) for each grid corner strictly inside segment a-b (half-cell units), exactly.
template <class F>
void forCornersInside(const HalfPoint& a, const HalfPoint& b, F&& f) {
  const std::int64_t dx = b.x - a.x, dy = b.y - a.y;
  auto evenAbove = [](std::int64_t v) { return (v % 2 == 0) ? v + 2 : v + 1; };  // v >= 0
  const std::int64_t x0 = std::min(a.x, b.x), x1 = std::max(a.x, b.x);
  const std::int64_t y0 = std::min(a.y, b.y), y1 = std::max(a.y, b.y);
  if (dx != 0) {
    for (std::int64_t X = evenAbove(x0); X < x1; X += 2) {
      const std::int64_t num = dy * (X - a.x);
      if (num % dx != 0) continue;
      const std::int64_t Y = a.y + num / dx;
      if (Y % 2 == 0) f(X / 2, Y / 2);
    }
  } else if (a.x % 2 == 0) {
    for (std::int64_t Y = evenAbove(y0); Y < y1; Y += 2) f(a.x / 2, Y / 2);
  }
}

}  // namespace

void VisibilityOptions::validate() const {
  if (!(simplify_tolerance >= 0.0) || !std::isfinite(simplify_tolerance))
    throw std::invalid_argument(
        "VisibilityOptions.simplify_tolerance must be finite and >= 0 [m] (got " +
        std::to_string(simplify_tolerance) + ")");
}

ObstacleRings traceObstacleRings(const Grid<std::uint8_t>& mask, double tolerance_cells) {
  ObstacleRings out;
  const std::int64_t W = mask.width(), H = mask.height(), V = W + 1;
  struct Edge {
    std::int64_t from, to;
    int dx, dy;
  };
  std::vector<Edge> edges;
  auto vid = [&](std::int64_t X, std::int64_t Y) { return Y * V + X; };
  // Boundary edges between a free cell and a blocked one (or the map border), free on the left.
  for (std::int64_t y = 0; y < H; ++y)
    for (std::int64_t x = 0; x < W; ++x) {
      if (blocked(mask, x, y)) continue;
      if (blocked(mask, x, y - 1)) edges.push_back({vid(x, y), vid(x + 1, y), 1, 0});
      if (blocked(mask, x + 1, y)) edges.push_back({vid(x + 1, y), vid(x + 1, y + 1), 0, 1});
      if (blocked(mask, x, y + 1)) edges.push_back({vid(x + 1, y + 1), vid(x, y + 1), -1, 0});
      if (blocked(mask, x - 1, y)) edges.push_back({vid(x, y + 1), vid(x, y), 0, -1});
    }
  std::sort(edges.begin(), edges.end(),
            [](const Edge& a, const Edge& b) { return a.from < b.from; });
  std::vector<std::uint8_t> used(edges.size(), 0);
  // The successor of an edge: the edge leaving its end, the left turn at a pinch (two leave),
  // which keeps the two free sides of a pinch in separate rings.
  auto next = [&](std::size_t e) {
    auto lo = std::lower_bound(edges.begin(), edges.end(), edges[e].to,
                               [](const Edge& a, std::int64_t v) { return a.from < v; });
    std::size_t best = static_cast<std::size_t>(lo - edges.begin());
    for (auto it = lo; it != edges.end() && it->from == edges[e].to; ++it) {
      const int cross = edges[e].dx * it->dy - edges[e].dy * it->dx;
      if (cross > 0) best = static_cast<std::size_t>(it - edges.begin());
    }
    return best;
  };
  for (std::size_t s = 0; s < edges.size(); ++s) {
    if (used[s]) continue;
    std::vector<Cell> ring;
    std::size_t e = s;
    do {
      used[e] = 1;
      const std::size_t n = next(e);
      if (edges[n].dx != edges[e].dx || edges[n].dy != edges[e].dy)
        ring.push_back(Cell{static_cast<int>(edges[e].to % V), static_cast<int>(edges[e].to / V)});
      e = n;
    } while (e != s && !used[e]);
    out.corners += ring.size();
    if (tolerance_cells > 0.0 && ring.size() > 3) {
      // Douglas-Peucker over the ring's convex corners (the only ones a path turns at), so a
      // staircase keeps its two ends rather than some concave step corner.
      std::vector<Cell> convex;
      for (const Cell& c : ring)
        if (isCornerOrPinch(quadrants(mask, c.x, c.y))) convex.push_back(c);
      ring = std::move(convex);
    }
    if (tolerance_cells > 0.0 && ring.size() > 3) {
      BgLine line, simple;
      for (const Cell& c : ring) line.push_back(BgPoint(c.x, c.y));
      line.push_back(BgPoint(ring[0].x, ring[0].y));
      bg::simplify(line, simple, tolerance_cells);
      std::vector<Cell> kept;
      for (std::size_t i = 0; i + 1 < simple.size(); ++i)
        kept.push_back(Cell{static_cast<int>(std::lround(simple[i].x())),
                            static_cast<int>(std::lround(simple[i].y()))});
      ring = std::move(kept);
    }
    out.kept += ring.size();
    out.rings.push_back(std::move(ring));
  }
  return out;
}

bool segmentFree(const Grid<std::uint8_t>& m, const HalfPoint& a, const HalfPoint& b) {
  const std::int64_t dx = b.x - a.x, dy = b.y - a.y;
  if (dx == 0 && dy == 0) {
    if ((a.x & 1) && (a.y & 1)) return !blocked(m, (a.x - 1) / 2, (a.y - 1) / 2);
    return true;
  }
  auto isPinch = [&](std::int64_t X, std::int64_t Y) {
    const int q = quadrants(m, X, Y);
    return q == 6 || q == 9;
  };
  // Along a grid line: blocked only between two blocked cells; no pinch on the way.
  if ((dx == 0 && a.x % 2 == 0) || (dy == 0 && a.y % 2 == 0)) {
    const bool vertical = dx == 0;
    const std::int64_t line = (vertical ? a.x : a.y) / 2;
    const std::int64_t lo = vertical ? std::min(a.y, b.y) : std::min(a.x, b.x);
    const std::int64_t hi = vertical ? std::max(a.y, b.y) : std::max(a.x, b.x);
    for (std::int64_t c = floorDiv2(double(lo)); 2 * c < hi; ++c) {
      if (2 * c + 2 <= lo) continue;
      const bool both = vertical ? blocked(m, line - 1, c) && blocked(m, line, c)
                                 : blocked(m, c, line - 1) && blocked(m, c, line);
      if (both) return false;
      if (2 * c > lo && (vertical ? isPinch(line, c) : isPinch(c, line))) return false;
    }
    return true;
  }
  // Otherwise walk the cells in order (exact integer comparisons of the crossing parameters),
  // stopping at the first blocked one.
  const std::int64_t sx = dx > 0 ? 1 : (dx < 0 ? -1 : 0), sy = dy > 0 ? 1 : (dy < 0 ? -1 : 0);
  const std::int64_t adx = dx * sx, ady = dy * sy;
  auto startCell = [](std::int64_t v, std::int64_t s) {
    if (v % 2 != 0) return (v - 1) / 2;  // inside a cell (v >= 0)
    return s > 0 ? v / 2 : v / 2 - 1;    // on a line: the cell the segment goes into
  };
  std::int64_t cx = startCell(a.x, sx), cy = startCell(a.y, sy);
  // Next grid lines ahead (half units) and the distances to them along each axis.
  std::int64_t X = sx > 0 ? 2 * (cx + 1) : 2 * cx, Y = sy > 0 ? 2 * (cy + 1) : 2 * cy;
  for (;;) {
    if (blocked(m, cx, cy)) return false;
    const std::int64_t nx = (X - a.x) * sx, ny = (Y - a.y) * sy;  // >= 0
    // t_x = nx / adx, t_y = ny / ady (infinite when the axis does not move)
    const bool x_ends = sx == 0 || nx >= adx, y_ends = sy == 0 || ny >= ady;
    if (x_ends && y_ends) return true;  // the segment ends in (or on the border of) this cell
    int step;                           // 1 x, 2 y, 3 both (through a corner)
    if (x_ends)
      step = 2;
    else if (y_ends)
      step = 1;
    else {
      const std::int64_t l = nx * ady, r = ny * adx;
      step = l < r ? 1 : (l > r ? 2 : 3);
    }
    if (step == 3 && isPinch(X / 2, Y / 2)) return false;
    if (step & 1) {
      cx += sx;
      X += 2 * sx;
    }
    if (step & 2) {
      cy += sy;
      Y += 2 * sy;
    }
  }
}

VisibilityPlan planVisibility(const Grid<std::uint8_t>& mask, const Cell& start, const Cell& goal,
                              const VisibilityOptions& options) {
  options.validate();
  const auto t0 = std::chrono::steady_clock::now();
  VisibilityPlan r;
  if (!mask.inBounds(start) || !mask[start]) {
    r.status = PlanStatus::kInvalidStart;
    r.summary = "start cell is outside the map or blocked";
    return r;
  }
  if (!mask.inBounds(goal) || !mask[goal]) {
    r.status = PlanStatus::kInvalidGoal;
    r.summary = "goal cell is outside the map or blocked";
    return r;
  }
  const double tol_cells = options.simplify_tolerance / mask.info().resolution;
  const ObstacleRings rings = traceObstacleRings(mask, tol_cells);
  r.rings = rings.rings.size();
  r.ring_corners = rings.corners;
  r.kept_corners = rings.kept;
  std::unordered_set<std::int64_t> kept;
  const std::int64_t V = mask.width() + 1;
  for (const auto& ring : rings.rings)
    for (const Cell& c : ring) kept.insert(static_cast<std::int64_t>(c.y) * V + c.x);

  std::vector<Node> nodes;
  for (const std::int64_t id : kept) {
    const std::int64_t X = id % V, Y = id / V;
    const int q = quadrants(mask, X, Y);
    const HalfPoint p{2 * X, 2 * Y};
    switch (q) {
      case 1:
        nodes.push_back({p, 0, -1, -1});
        break;
      case 2:
        nodes.push_back({p, 0, 1, -1});
        break;
      case 4:
        nodes.push_back({p, 0, -1, 1});
        break;
      case 8:
        nodes.push_back({p, 0, 1, 1});
        break;
      case 9:  // (-,-) and (+,+) blocked: free sides (+,-) and (-,+)
        nodes.push_back({p, 1, 1, -1});
        nodes.push_back({p, 1, -1, 1});
        break;
      case 6:
        nodes.push_back({p, 1, 1, 1});
        nodes.push_back({p, 1, -1, -1});
        break;
      default:
        break;  // a corner of a concave turn or a straight wall: never a turning point
    }
  }
  // Deterministic order (the hash set's is not).
  std::sort(nodes.begin(), nodes.end(), [](const Node& a, const Node& b) {
    return std::make_tuple(a.p.y, a.p.x, a.qx, a.qy) < std::make_tuple(b.p.y, b.p.x, b.qx, b.qy);
  });
  r.nodes = nodes.size();
  const int S = static_cast<int>(nodes.size()), G = S + 1;
  nodes.push_back({HalfPoint{2 * start.x + 1, 2 * start.y + 1}, 2, 0, 0});
  nodes.push_back({HalfPoint{2 * goal.x + 1, 2 * goal.y + 1}, 2, 0, 0});
  const std::size_t N = nodes.size();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> g(N, inf);
  std::vector<int> parent(N, -1);
  std::vector<std::uint8_t> closed(N, 0);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  g[static_cast<std::size_t>(S)] = 0.0;
  open.push({dist(nodes[static_cast<std::size_t>(S)].p, nodes[static_cast<std::size_t>(G)].p), S});
  while (!open.empty()) {
    const int u = open.top().second;
    open.pop();
    const std::size_t uu = static_cast<std::size_t>(u);
    if (closed[uu]) continue;
    closed[uu] = 1;
    ++r.expansions;
    if (u == G) break;
    const Node& nu = nodes[uu];
    // Taut paths only: at a convex corner reached from p, the path turns around the corner's
    // blocked cell (towards it) or goes straight on. A turn the other way can be shortened, so
    // the end of such a step is reached more cheaply through other nodes.
    std::int64_t inx = 0, iny = 0, side = 0;
    if (nu.kind == 0 && parent[uu] >= 0) {
      const Node& np = nodes[static_cast<std::size_t>(parent[uu])];
      inx = nu.p.x - np.p.x;
      iny = nu.p.y - np.p.y;
      side = inx * nu.qy - iny * nu.qx;  // cross(in, blocked direction)
    }
    for (std::size_t w = 0; w < N; ++w) {
      if (closed[w] || static_cast<int>(w) == S) continue;
      const Node& nw = nodes[w];
      const std::int64_t dx = nw.p.x - nu.p.x, dy = nw.p.y - nu.p.y;
      if (dx == 0 && dy == 0 && static_cast<int>(w) != G) continue;  // a pinch's other side
      if (side != 0) {
        const std::int64_t turn = inx * dy - iny * dx;
        if ((turn > 0 && side < 0) || (turn < 0 && side > 0)) continue;
      }
      if (!tangentAt(nu, dx, dy) || !tangentAt(nw, -dx, -dy)) continue;
      const double nd = g[uu] + dist(nu.p, nw.p);
      if (!(nd < g[w] - 1e-12)) continue;
      // No use for a node whose best path to the goal cannot beat the goal's tentative cost.
      if (!(nd + dist(nw.p, nodes[static_cast<std::size_t>(G)].p) < g[static_cast<std::size_t>(G)]))
        continue;
      ++r.segment_tests;
      if (!segmentFree(mask, nu.p, nw.p)) continue;
      ++r.edges_visible;
      g[w] = nd;
      parent[w] = u;
      open.push({nd + dist(nw.p, nodes[static_cast<std::size_t>(G)].p), static_cast<int>(w)});
    }
  }
  r.time_ms = msSince(t0);
  std::ostringstream s;
  s << r.rings << " rings, " << r.ring_corners << " corners (" << r.kept_corners << " kept), "
    << r.nodes << " nodes, " << r.expansions << " settled, " << r.segment_tests << " segment tests";
  if (!closed[static_cast<std::size_t>(G)]) {
    r.status = PlanStatus::kUnreachable;
    r.summary = "goal not reachable in the visibility graph: " + s.str();
    return r;
  }
  std::vector<int> seq;
  for (int v = G; v >= 0; v = parent[static_cast<std::size_t>(v)]) seq.push_back(v);
  std::reverse(seq.begin(), seq.end());
  // The path's points: the nodes, and the convex corners a segment touches on its way (each a
  // point where the path touches an obstacle, so each is nudged off it like the nodes).
  std::vector<Node> path;
  for (std::size_t i = 0; i < seq.size(); ++i) {
    const Node& n = nodes[static_cast<std::size_t>(seq[i])];
    if (i > 0) {
      const HalfPoint a = path.back().p;
      std::vector<std::pair<std::int64_t, Node>> touch;
      forCornersInside(a, n.p, [&](std::int64_t X, std::int64_t Y) {
        const int q = quadrants(mask, X, Y);
        if (q != 1 && q != 2 && q != 4 && q != 8) return;
        const int qx = (q == 2 || q == 8) ? 1 : -1, qy = (q == 4 || q == 8) ? 1 : -1;
        const std::int64_t t = std::abs(2 * X - a.x) + std::abs(2 * Y - a.y);  // order along it
        touch.push_back({t, Node{HalfPoint{2 * X, 2 * Y}, 0, qx, qy}});
      });
      std::sort(touch.begin(), touch.end(),
                [](const auto& u, const auto& v) { return u.first < v.first; });
      for (const auto& t : touch) path.push_back(t.second);
    }
    path.push_back(n);
  }
  for (const Node& n : path) {
    r.points.push_back(n.p);
    double x = 0.5 * static_cast<double>(n.p.x), y = 0.5 * static_cast<double>(n.p.y);
    if (n.kind == 0) {
      x -= kNudge * n.qx;
      y -= kNudge * n.qy;
    } else if (n.kind == 1) {
      x += kNudge * n.qx;
      y += kNudge * n.qy;
    }
    r.xs.push_back(x);
    r.ys.push_back(y);
  }
  for (std::size_t i = 1; i < r.points.size(); ++i) r.length += dist(r.points[i - 1], r.points[i]);
  r.length_m = r.length * mask.info().resolution;
  r.status = PlanStatus::kFound;
  s << ", path of " << r.points.size() << " points, " << r.length << " cells";
  r.summary = "found: " + s.str();
  return r;
}

}  // namespace planning
}  // namespace harmonic_nav
