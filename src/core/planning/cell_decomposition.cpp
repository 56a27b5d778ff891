// Trapezoidal and quadtree cell decompositions and their planner
// (include/harmonic_nav/core/planning/cell_decomposition.hpp).
#include "harmonic_nav/core/planning/cell_decomposition.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

#include "harmonic_nav/core/planning/dijkstra.hpp"
#include "harmonic_nav/core/planning/visibility.hpp"

namespace harmonic_nav {
namespace planning {

const char* toString(Decomposition d) {
  return d == Decomposition::kQuadtree ? "quadtree" : "trapezoidal";
}

Decomposition decompositionFromString(const std::string& s) {
  if (s == "trapezoidal") return Decomposition::kTrapezoidal;
  if (s == "quadtree") return Decomposition::kQuadtree;
  throw std::invalid_argument("decomposition must be trapezoidal or quadtree (got '" + s + "')");
}

void CellDecompositionOptions::validate() const {
  if (min_leaf < 1 || min_leaf > 4096)
    throw std::invalid_argument(
        "CellDecompositionOptions.min_leaf must be in 1..4096 [cells] (got " +
        std::to_string(min_leaf) + ")");
  if (portal_span < 0)
    throw std::invalid_argument("CellDecompositionOptions.portal_span must be >= 0 [cells] (got " +
                                std::to_string(portal_span) + ")");
}

std::size_t DecompCell::area() const {
  std::size_t a = 0;
  for (std::size_t i = 0; i < lo.size(); ++i) a += static_cast<std::size_t>(hi[i] - lo[i] + 1);
  return a;
}

std::string CellDecomposition::summary() const {
  std::ostringstream s;
  s << toString(method) << ": " << cells.size() << " cells, " << portals.size() << " portals";
  if (method == Decomposition::kQuadtree)
    s << ", " << mixed_leaves << " mixed leaves (" << mixed_free_cells << " free cells lost)";
  s << ", " << time_ms << " ms";
  return s.str();
}

namespace {

struct Run {
  int lo, hi, cell;
};

void trapezoidal(const Grid<std::uint8_t>& mask, CellDecomposition& d) {
  const int W = mask.width(), H = mask.height();
  std::vector<Run> prev, cur;
  for (int x = 0; x < W; ++x) {
    cur.clear();
    for (int y = 0; y < H;) {
      if (!mask(x, y)) {
        ++y;
        continue;
      }
      const int lo = y;
      while (y < H && mask(x, y)) ++y;
      cur.push_back({lo, y - 1, -1});
    }
    // Overlap counts (4-adjacency across the column boundary: a common row).
    auto overlaps = [](const Run& a, const Run& b) { return a.lo <= b.hi && b.lo <= a.hi; };
    for (Run& r : cur) {
      int count = 0, only = -1;
      for (std::size_t i = 0; i < prev.size(); ++i)
        if (overlaps(prev[i], r)) {
          ++count;
          only = static_cast<int>(i);
        }
      if (count == 1) {
        int back = 0;
        for (const Run& s : cur) back += overlaps(prev[static_cast<std::size_t>(only)], s) ? 1 : 0;
        if (back == 1) r.cell = prev[static_cast<std::size_t>(only)].cell;
      }
      if (r.cell < 0) {
        r.cell = static_cast<int>(d.cells.size());
        DecompCell c;
        c.x0 = x;
        c.x1 = x - 1;
        d.cells.push_back(c);
      }
      DecompCell& c = d.cells[static_cast<std::size_t>(r.cell)];
      c.x1 = x;
      c.lo.push_back(r.lo);
      c.hi.push_back(r.hi);
      for (int y = r.lo; y <= r.hi; ++y) d.cell_of(x, y) = r.cell;
    }
    std::swap(prev, cur);
  }
}

void quadtree(const Grid<std::uint8_t>& mask, int min_leaf, CellDecomposition& d) {
  const int W = mask.width(), H = mask.height();
  // Integral image of free cells: I(x, y) = free cells in [0, x) x [0, y).
  std::vector<std::int64_t> I(static_cast<std::size_t>(W + 1) * static_cast<std::size_t>(H + 1), 0);
  auto at = [&](int x, int y) -> std::int64_t& {
    return I[static_cast<std::size_t>(y) * static_cast<std::size_t>(W + 1) +
             static_cast<std::size_t>(x)];
  };
  for (int y = 1; y <= H; ++y)
    for (int x = 1; x <= W; ++x)
      at(x, y) = at(x - 1, y) + at(x, y - 1) - at(x - 1, y - 1) + (mask(x - 1, y - 1) ? 1 : 0);
  int side = 1;
  while (side < std::max(W, H)) side *= 2;
  struct Sq {
    int x0, y0, s;
  };
  std::vector<Sq> stack{{0, 0, side}};
  while (!stack.empty()) {
    const Sq q = stack.back();
    stack.pop_back();
    if (q.x0 >= W || q.y0 >= H) continue;
    const int x1 = std::min(W, q.x0 + q.s), y1 = std::min(H, q.y0 + q.s);
    const std::int64_t fr = at(x1, y1) - at(q.x0, y1) - at(x1, q.y0) + at(q.x0, q.y0);
    const std::int64_t all = static_cast<std::int64_t>(q.s) * q.s;
    if (fr == 0) continue;  // all blocked (or outside the map)
    if (fr == all) {
      const int id = static_cast<int>(d.cells.size());
      DecompCell c;
      c.x0 = q.x0;
      c.x1 = q.x0 + q.s - 1;
      c.lo.assign(static_cast<std::size_t>(q.s), q.y0);
      c.hi.assign(static_cast<std::size_t>(q.s), q.y0 + q.s - 1);
      d.cells.push_back(c);
      for (int y = q.y0; y < y1; ++y)
        for (int x = q.x0; x < x1; ++x) d.cell_of(x, y) = id;
      continue;
    }
    if (q.s <= min_leaf) {
      ++d.mixed_leaves;
      d.mixed_free_cells += static_cast<std::size_t>(fr);
      continue;
    }
    const int h = q.s / 2;
    // pushed in reverse so that cells are numbered SW, SE, NW, NE (depth first)
    stack.push_back({q.x0 + h, q.y0 + h, h});
    stack.push_back({q.x0, q.y0 + h, h});
    stack.push_back({q.x0 + h, q.y0, h});
    stack.push_back({q.x0, q.y0, h});
  }
}

// Portals: maximal runs of same-pair edges along each grid line, cut into pieces of <= span.
void buildPortals(CellDecomposition& d, int span) {
  const Grid<int>& co = d.cell_of;
  const int W = co.width(), H = co.height();
  auto flush = [&](int a, int b, int len, Cell ca, Cell cb) {
    Portal p{a, b, ca, cb, len};
    const int id = static_cast<int>(d.portals.size());
    d.portals.push_back(p);
    d.portals_of[static_cast<std::size_t>(a)].push_back(id);
    d.portals_of[static_cast<std::size_t>(b)].push_back(id);
  };
  // Vertical lines between columns x and x + 1, then horizontal ones between rows y and y + 1.
  for (int pass = 0; pass < 2; ++pass) {
    const int lines = pass == 0 ? W - 1 : H - 1, along = pass == 0 ? H : W;
    for (int l = 0; l < lines; ++l) {
      int run_a = -1, run_b = -1, start = 0;
      for (int t = 0; t <= along; ++t) {
        int a = -1, b = -1;
        if (t < along) {
          a = pass == 0 ? co(l, t) : co(t, l);
          b = pass == 0 ? co(l + 1, t) : co(t, l + 1);
          if (a < 0 || b < 0 || a == b) a = b = -1;
        }
        if (a != run_a || b != run_b) {
          if (run_a >= 0) {
            // A run longer than `span` edges: equal pieces of at most `span`, one portal each.
            const int len = t - start;
            const int pieces = span > 0 ? (len + span - 1) / span : 1;
            for (int k = 0; k < pieces; ++k) {
              const int p0 = start + k * len / pieces, p1 = start + (k + 1) * len / pieces;
              const int m = (p0 + p1 - 1) / 2;
              const Cell ca = pass == 0 ? Cell{l, m} : Cell{m, l};
              const Cell cb = pass == 0 ? Cell{l + 1, m} : Cell{m, l + 1};
              flush(run_a, run_b, p1 - p0, ca, cb);
            }
          }
          run_a = a;
          run_b = b;
          start = t;
        }
      }
    }
  }
}

HalfPoint centre(const Cell& c) {
  return HalfPoint{2 * c.x + 1, 2 * c.y + 1};
}

// Cell centres from p to q inside cell c: the straight segment when it is free on the grid,
// else a staircase (move in the column into the overlap with the next column, step across),
// string-pulled with the same segment test. Appends the turning points after p.
void connectInCell(const DecompCell& c, const Grid<std::uint8_t>& mask, const Cell& p,
                   const Cell& q, std::vector<Cell>& out) {
  if (segmentFree(mask, centre(p), centre(q))) {
    out.push_back(q);
    return;
  }
  std::vector<Cell> walk{p};
  int x = p.x, y = p.y;
  const int step = q.x > p.x ? 1 : -1;
  auto lo = [&](int cx) { return c.lo[static_cast<std::size_t>(cx - c.x0)]; };
  auto hi = [&](int cx) { return c.hi[static_cast<std::size_t>(cx - c.x0)]; };
  while (x != q.x) {
    const int nx = x + step;
    const int ty = std::clamp(y, std::max(lo(x), lo(nx)), std::min(hi(x), hi(nx)));
    if (ty != y) walk.push_back(Cell{x, ty});
    y = ty;
    x = nx;
    walk.push_back(Cell{x, y});
  }
  if (y != q.y) walk.push_back(q);
  // Greedy string pulling over the walk (every kept segment is free on the grid).
  std::size_t i = 0;
  while (i + 1 < walk.size()) {
    std::size_t j = walk.size() - 1;
    while (j > i + 1 && !segmentFree(mask, centre(walk[i]), centre(walk[j]))) --j;
    out.push_back(walk[j]);
    i = j;
  }
}

}  // namespace

CellDecomposition decompose(const Grid<std::uint8_t>& mask,
                            const CellDecompositionOptions& options) {
  options.validate();
  const auto t0 = std::chrono::steady_clock::now();
  CellDecomposition d;
  d.method = options.method;
  d.cell_of = Grid<int>(mask.info(), -1);
  if (options.method == Decomposition::kTrapezoidal)
    trapezoidal(mask, d);
  else
    quadtree(mask, options.min_leaf, d);
  d.portals_of.assign(d.cells.size(), {});
  buildPortals(d, options.portal_span);
  d.time_ms = msSince(t0);
  return d;
}

CellPlan planCells(const CellDecomposition& dec, const Grid<std::uint8_t>& mask, const Cell& start,
                   const Cell& goal) {
  const auto t0 = std::chrono::steady_clock::now();
  CellPlan r;
  const int sc = dec.cell_of.inBounds(start) ? dec.cell_of[start] : -1;
  const int gc = dec.cell_of.inBounds(goal) ? dec.cell_of[goal] : -1;
  if (sc < 0) {
    r.status = PlanStatus::kInvalidStart;
    r.summary = "start cell is blocked or outside every free cell of the decomposition";
    return r;
  }
  if (gc < 0) {
    r.status = PlanStatus::kInvalidGoal;
    r.summary = "goal cell is blocked or outside every free cell of the decomposition";
    return r;
  }
  const int P = static_cast<int>(dec.portals.size()), S = P, G = P + 1;
  WeightedGraph g(P + 2);
  auto mid = [&](int k, double& x, double& y) {
    const Portal& p = dec.portals[static_cast<std::size_t>(k)];
    x = 0.5 * (p.ca.x + p.cb.x) + 0.5;
    y = 0.5 * (p.ca.y + p.cb.y) + 0.5;
  };
  auto pointOf = [&](int n, double& x, double& y) {
    if (n == S || n == G) {
      const Cell& c = n == S ? start : goal;
      x = c.x + 0.5;
      y = c.y + 0.5;
    } else {
      mid(n, x, y);
    }
  };
  auto join = [&](int a, int b) {
    double ax, ay, bx, by;
    pointOf(a, ax, ay);
    pointOf(b, bx, by);
    g.addEdge(a, b, std::hypot(bx - ax, by - ay), true);
    ++r.graph_edges;
  };
  for (const auto& list : dec.portals_of)
    for (std::size_t i = 0; i < list.size(); ++i)
      for (std::size_t j = i + 1; j < list.size(); ++j) join(list[i], list[j]);
  for (int k : dec.portals_of[static_cast<std::size_t>(sc)]) join(S, k);
  for (int k : dec.portals_of[static_cast<std::size_t>(gc)]) join(G, k);
  if (sc == gc) join(S, G);
  r.graph_nodes = static_cast<std::size_t>(g.size());
  const GraphPath gp = graphDijkstra(g, S, G);
  r.expansions = gp.expansions;
  if (gp.status != PlanStatus::kFound) {
    r.status = PlanStatus::kUnreachable;
    r.summary =
        "goal's cell not connected to the start's in the adjacency graph (" + dec.summary() + ")";
    r.time_ms = msSince(t0);
    return r;
  }
  // The cell of each step: the cell both nodes border.
  auto cellsOf = [&](int n, int out[2]) {
    if (n == S)
      out[0] = out[1] = sc;
    else if (n == G)
      out[0] = out[1] = gc;
    else {
      out[0] = dec.portals[static_cast<std::size_t>(n)].a;
      out[1] = dec.portals[static_cast<std::size_t>(n)].b;
    }
  };
  std::vector<int> step_cell;
  for (std::size_t i = 1; i < gp.nodes.size(); ++i) {
    int a[2], b[2];
    cellsOf(gp.nodes[i - 1], a);
    cellsOf(gp.nodes[i], b);
    int c = -1;
    for (int u : a)
      for (int v : b)
        if (u == v) c = u;
    step_cell.push_back(c);
  }
  // Waypoints: the start, each portal's two cells (in the order crossed), the goal.
  r.waypoints.push_back(start);
  r.cells.push_back(sc);
  Cell at = start;
  for (std::size_t i = 0; i < step_cell.size(); ++i) {
    const int c = step_cell[i];
    const DecompCell& cell = dec.cells[static_cast<std::size_t>(c)];
    const int n = gp.nodes[i + 1];
    if (n == G) {
      connectInCell(cell, mask, at, goal, r.waypoints);
      break;
    }
    const Portal& p = dec.portals[static_cast<std::size_t>(n)];
    const Cell in = p.a == c ? p.ca : p.cb, across = p.a == c ? p.cb : p.ca;
    if (!(in.x == at.x && in.y == at.y)) connectInCell(cell, mask, at, in, r.waypoints);
    const int next = i + 1 < step_cell.size() ? step_cell[i + 1] : c;
    if (next != c) {  // crossing the portal (an orthogonal step)
      r.waypoints.push_back(across);
      r.cells.push_back(next);
      at = across;
    } else {
      at = in;
    }
  }
  // Collinear turning points dropped; the length of the polyline of cell centres.
  std::vector<Cell> w;
  for (const Cell& c : r.waypoints) {
    if (!w.empty() && w.back().x == c.x && w.back().y == c.y) continue;
    if (w.size() >= 2) {
      const Cell& a = w[w.size() - 2];
      const Cell& b = w.back();
      if (static_cast<long long>(b.x - a.x) * (c.y - b.y) ==
              static_cast<long long>(b.y - a.y) * (c.x - b.x) &&
          (b.x - a.x) * (c.x - b.x) + (b.y - a.y) * (c.y - b.y) > 0)
        w.pop_back();
    }
    w.push_back(c);
  }
  r.waypoints = std::move(w);
  for (std::size_t i = 1; i < r.waypoints.size(); ++i)
    r.length += std::hypot(r.waypoints[i].x - r.waypoints[i - 1].x,
                           r.waypoints[i].y - r.waypoints[i - 1].y);
  r.length_m = r.length * mask.info().resolution;
  r.status = PlanStatus::kFound;
  std::ostringstream s;
  s << "found through " << r.cells.size() << " cells, " << r.waypoints.size() << " waypoints, "
    << r.length << " cells long (" << dec.summary() << ")";
  r.summary = s.str();
  r.time_ms = msSince(t0);
  return r;
}

}  // namespace planning
}  // namespace harmonic_nav
