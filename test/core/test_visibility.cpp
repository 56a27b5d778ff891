// The reduced visibility graph planner against independent oracles:
//  - collision-free: points sampled every 0.01 cells along the (nudged) path lie in free cells;
//  - at most as long as grid Dijkstra's 8-connected path, reachable exactly when it is;
//  - equal to the exact any-angle optimum of a brute-force visibility search: every grid corner
//    on the obstacle boundary a node, every pair joined when a brute-force exact test (no open
//    blocked square met, no edge between two blocked cells followed, no pinch corner touched)
//    passes, Dijkstra over all of it - on random maps and on MovingAI scenarios (cropped to the
//    region any shorter path must stay in);
//  - a simplification tolerance only removes nodes: never shorter, still collision-free;
//  - the rings' convex corners match a cell-by-cell count.
// Plus harmonic_nav_plan --planner visibility (JSON, a bad --simplify).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <queue>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "harmonic_nav/core/movingai.hpp"
#include "harmonic_nav/core/planning/dijkstra.hpp"
#include "harmonic_nav/core/planning/visibility.hpp"

#include "random_masks.hpp"

#include "cli_run.hpp"

using namespace harmonic_nav;
using namespace harmonic_nav::planning;

namespace {

using harmonic_nav_test::randomRectangles;
using harmonic_nav_test::randomFree;

using Mask = Grid<std::uint8_t>;

Mask parseMask(const std::vector<std::string>& rows) {  // top row first, '#' blocked
  GridInfo info;
  info.width = static_cast<int>(rows[0].size());
  info.height = static_cast<int>(rows.size());
  Mask m(info, 1);
  for (int y = 0; y < info.height; ++y)
    for (int x = 0; x < info.width; ++x)
      m(x, y) =
          rows[static_cast<std::size_t>(info.height - 1 - y)][static_cast<std::size_t>(x)] == '#'
              ? 0
              : 1;
  return m;
}

bool blockedAt(const Mask& m, int x, int y) {
  return !m.inBounds(x, y) || !m(x, y);
}

bool isPinch(const Mask& m, int X, int Y) {
  const bool a = blockedAt(m, X - 1, Y - 1), b = blockedAt(m, X, Y - 1), c = blockedAt(m, X - 1, Y),
             d = blockedAt(m, X, Y);
  return (a && d && !b && !c) || (b && c && !a && !d);
}

// Brute force, written independently of segmentFree: every cell and corner of the bounding box.
bool oracleFree(const Mask& m, const HalfPoint& p, const HalfPoint& q) {
  const double px = double(p.x), py = double(p.y), dx = double(q.x - p.x), dy = double(q.y - p.y);
  const int cx0 = static_cast<int>(std::min(p.x, q.x) / 2) - 1,
            cx1 = static_cast<int>(std::max(p.x, q.x) / 2) + 1;
  const int cy0 = static_cast<int>(std::min(p.y, q.y) / 2) - 1,
            cy1 = static_cast<int>(std::max(p.y, q.y) / 2) + 1;
  auto slab = [](double p0, double d, double lo, double hi, double& t0, double& t1) {
    if (d == 0.0) return lo < p0 && p0 < hi;
    double a = (lo - p0) / d, b = (hi - p0) / d;
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    return true;
  };
  for (int cy = cy0; cy <= cy1; ++cy)
    for (int cx = cx0; cx <= cx1; ++cx) {
      if (!blockedAt(m, cx, cy)) continue;
      double t0 = 0.0, t1 = 1.0;  // open square, open segment
      if (!slab(px, dx, 2.0 * cx, 2.0 * cx + 2, t0, t1)) continue;
      if (!slab(py, dy, 2.0 * cy, 2.0 * cy + 2, t0, t1)) continue;
      if (t0 < t1 - 1e-12) return false;
    }
  // Along an edge between two blocked cells.
  if (dx == 0.0 && p.x % 2 == 0) {
    const int X = static_cast<int>(p.x / 2);
    for (int cy = cy0; cy <= cy1; ++cy)
      if (blockedAt(m, X - 1, cy) && blockedAt(m, X, cy) && std::min(p.y, q.y) < 2 * cy + 2 &&
          std::max(p.y, q.y) > 2 * cy)
        return false;
  }
  if (dy == 0.0 && p.y % 2 == 0) {
    const int Y = static_cast<int>(p.y / 2);
    for (int cx = cx0; cx <= cx1; ++cx)
      if (blockedAt(m, cx, Y - 1) && blockedAt(m, cx, Y) && std::min(p.x, q.x) < 2 * cx + 2 &&
          std::max(p.x, q.x) > 2 * cx)
        return false;
  }
  // Through a pinch corner (strictly inside; segmentFree lets a segment end at one).
  for (int Y = cy0; Y <= cy1 + 1; ++Y)
    for (int X = cx0; X <= cx1 + 1; ++X) {
      if (!isPinch(m, X, Y)) continue;
      const std::int64_t ex = 2 * X - p.x, ey = 2 * Y - p.y;
      if (ex * (q.y - p.y) - ey * (q.x - p.x) != 0) continue;
      const std::int64_t dot = ex * (q.x - p.x) + ey * (q.y - p.y);
      if (dot > 0 && dot < (q.x - p.x) * (q.x - p.x) + (q.y - p.y) * (q.y - p.y)) return false;
    }
  return true;
}

double hdist(const HalfPoint& a, const HalfPoint& b) {
  return 0.5 * std::hypot(double(b.x - a.x), double(b.y - a.y));
}

/// The exact any-angle optimum (pinch corners excluded as turning points, so >= the true one;
/// equal when the map has no pinch), or infinity.
double oracleLength(const Mask& m, const Cell& s, const Cell& g) {
  std::vector<HalfPoint> pts{{2 * s.x + 1, 2 * s.y + 1}, {2 * g.x + 1, 2 * g.y + 1}};
  for (int Y = 0; Y <= m.height(); ++Y)
    for (int X = 0; X <= m.width(); ++X) {
      int nb = 0;
      for (int k = 0; k < 4; ++k) nb += blockedAt(m, X - 1 + (k & 1), Y - 1 + (k >> 1)) ? 1 : 0;
      if (nb > 0 && nb < 4 && !isPinch(m, X, Y)) pts.push_back({2 * X, 2 * Y});
    }
  const std::size_t n = pts.size();
  std::vector<double> d(n, std::numeric_limits<double>::infinity());
  std::vector<char> done(n, 0);
  using It = std::pair<double, std::size_t>;
  std::priority_queue<It, std::vector<It>, std::greater<It>> open;
  d[0] = 0.0;
  open.push({0.0, 0});
  while (!open.empty()) {
    const auto [du, u] = open.top();
    open.pop();
    if (done[u]) continue;
    done[u] = 1;
    if (u == 1) return du;
    for (std::size_t w = 0; w < n; ++w) {
      if (done[w]) continue;
      const double nd = du + hdist(pts[u], pts[w]);
      if (nd < d[w] - 1e-12 && oracleFree(m, pts[u], pts[w])) {
        d[w] = nd;
        open.push({nd, w});
      }
    }
  }
  return std::numeric_limits<double>::infinity();
}

bool anyPinch(const Mask& m) {
  for (int Y = 0; Y <= m.height(); ++Y)
    for (int X = 0; X <= m.width(); ++X)
      if (isPinch(m, X, Y)) return true;
  return false;
}

/// Sampled collision check of the nudged path: every sample's cell is free.
std::string sampledCollision(const Mask& m, const VisibilityPlan& p) {
  for (std::size_t i = 0; i + 1 < p.xs.size(); ++i) {
    const double len = std::hypot(p.xs[i + 1] - p.xs[i], p.ys[i + 1] - p.ys[i]);
    const int k = std::max(1, static_cast<int>(len * 100.0));
    for (int j = 0; j <= k; ++j) {
      const double t = double(j) / k;
      const double x = p.xs[i] + t * (p.xs[i + 1] - p.xs[i]),
                   y = p.ys[i] + t * (p.ys[i + 1] - p.ys[i]);
      const int cx = static_cast<int>(std::floor(x)), cy = static_cast<int>(std::floor(y));
      if (blockedAt(m, cx, cy))
        return "segment " + std::to_string(i) + " sample (" + std::to_string(x) + ", " +
               std::to_string(y) + ") in blocked cell";
    }
  }
  return "";
}

TEST(SegmentFree, TouchingAllowedEnteringPinchAndCornerPassForbidden) {
  const Mask m = parseMask({
      "......",
      ".#....",
      "..#...",
      "......",
  });  // blocked (1, 2) and (2, 1): a pinch at corner (2, 2)
  auto H = [](std::int64_t x, std::int64_t y) { return HalfPoint{x, y}; };
  EXPECT_FALSE(segmentFree(m, H(1, 1), H(7, 7)));  // through the pinch (2, 2) = (4, 4)
  EXPECT_TRUE(segmentFree(m, H(4, 4), H(1, 1)));   // ends at it, from a free side
  EXPECT_FALSE(segmentFree(m, H(1, 5), H(7, 5)));  // through the blocked cell (1, 2)
  EXPECT_TRUE(segmentFree(m, H(4, 2), H(6, 2)));   // along the bottom of (2, 1): touching
  EXPECT_FALSE(segmentFree(m, H(4, 1), H(4, 7)));  // through the pinch along x = 2
  EXPECT_TRUE(segmentFree(m, H(4, 2), H(10, 2)));  // ... on past its corner (3, 1)
  EXPECT_TRUE(segmentFree(m, H(5, 5), H(7, 3)));   // touching corner (3, 2) of (2, 1) on the way
  EXPECT_FALSE(segmentFree(m, H(5, 3), H(7, 5)));  // through (2, 1) near that corner
  int agree = 0;
  for (std::int64_t ax = 0; ax <= 12; ++ax)
    for (std::int64_t ay = 0; ay <= 8; ++ay)
      for (std::int64_t bx = 0; bx <= 12; ++bx)
        for (std::int64_t by = 0; by <= 8; ++by) {
          const HalfPoint a{ax, ay}, b{bx, by};
          if (ax == bx && ay == by) continue;
          EXPECT_EQ(segmentFree(m, a, b), oracleFree(m, a, b))
              << ax << "," << ay << " " << bx << "," << by;
          ++agree;
        }
  EXPECT_EQ(agree, 117 * 116);
}

TEST(Visibility, RandomMapsAgainstDijkstraAndExactOracle) {
  std::mt19937 rng(17);
  int compared = 0, exact_compared = 0;
  for (int map = 0; map < 30; ++map) {
    const Mask m = randomRectangles(rng, 24, 18, 14, 5);
    const bool pinch = anyPinch(m);
    // Rings: their convex corners are exactly the grid corners with one blocked cell of four,
    // and each pinch twice (once per free side), counted here cell by cell.
    std::size_t convex = 0, ring_convex = 0;
    for (int Y = 0; Y <= m.height(); ++Y)
      for (int X = 0; X <= m.width(); ++X) {
        int nb = 0;
        for (int k = 0; k < 4; ++k) nb += blockedAt(m, X - 1 + (k & 1), Y - 1 + (k >> 1)) ? 1 : 0;
        convex += nb == 1 ? 1 : (isPinch(m, X, Y) ? 2 : 0);
      }
    for (const auto& ring : traceObstacleRings(m).rings)
      for (const Cell& c : ring) {
        int nb = 0;
        for (int k = 0; k < 4; ++k)
          nb += blockedAt(m, c.x - 1 + (k & 1), c.y - 1 + (k >> 1)) ? 1 : 0;
        ring_convex += (nb == 1 || isPinch(m, c.x, c.y)) ? 1 : 0;
      }
    EXPECT_EQ(ring_convex, convex) << "map " << map;
    GridSearch gs(m);
    for (int q = 0; q < 4; ++q) {
      const Cell s = randomFree(m, rng), g = randomFree(m, rng);
      const VisibilityPlan p = planVisibility(m, s, g);
      const GridPlan d = gs.dijkstra(s, g);
      ASSERT_EQ(p.found(), d.found()) << "map " << map << ": " << p.summary << " / " << d.summary;
      if (!p.found()) continue;
      ++compared;
      EXPECT_EQ(sampledCollision(m, p), "") << "map " << map;
      for (std::size_t i = 1; i < p.points.size(); ++i)
        EXPECT_TRUE(oracleFree(m, p.points[i - 1], p.points[i]))
            << "map " << map << " segment " << i;
      EXPECT_LE(p.length, d.length + 1e-9) << "map " << map;
      EXPECT_GE(p.length, std::hypot(g.x - s.x, g.y - s.y) - 1e-9);
      const double opt = oracleLength(m, s, g);
      EXPECT_LE(p.length, opt + 1e-9) << "map " << map;
      if (!pinch) {
        EXPECT_NEAR(p.length, opt, 1e-9)
            << "map " << map << " " << s.x << "," << s.y << " -> " << g.x << "," << g.y;
        ++exact_compared;
      }
    }
  }
  EXPECT_GE(compared, 80);
  EXPECT_GE(exact_compared, 10);
}

TEST(Visibility, RingsAreTracedAndSimplificationOnlyRemovesNodes) {
  // A diagonal staircase wall: 10 steps of one cell.
  std::vector<std::string> rows(14, std::string(14, '.'));
  for (int i = 0; i < 10; ++i)
    rows[static_cast<std::size_t>(2 + i)][static_cast<std::size_t>(2 + i)] = '#';
  for (int i = 0; i < 9; ++i)
    rows[static_cast<std::size_t>(3 + i)][static_cast<std::size_t>(2 + i)] = '#';
  const Mask m = parseMask(rows);
  const ObstacleRings exact = traceObstacleRings(m, 0.0);
  ASSERT_EQ(exact.rings.size(), 2u);  // the wall and the map border
  EXPECT_EQ(exact.rings[0].size() + exact.rings[1].size(), exact.corners);
  const ObstacleRings simple = traceObstacleRings(m, 0.5);
  EXPECT_LT(simple.kept, exact.kept / 3);
  const Cell s{1, 12}, g{12, 1};  // file row 1 -> grid y 12: above-left of the wall to below-right
  const VisibilityPlan p0 = planVisibility(m, s, g);
  VisibilityOptions o;
  o.simplify_tolerance = 0.5;  // 1 or more drops the wall's ends too: unreachable
  const VisibilityPlan p1 = planVisibility(m, s, g, o);
  ASSERT_TRUE(p0.found() && p1.found()) << p0.summary << " / " << p1.summary;
  EXPECT_LT(p1.nodes, p0.nodes);
  EXPECT_GE(p1.length, p0.length - 1e-9);
  EXPECT_EQ(sampledCollision(m, p1), "");
  EXPECT_NEAR(p0.length, oracleLength(m, s, g), 1e-9);
}

std::string dataPath(const std::string& name) {
  return std::string(HARMONIC_NAV_TEST_DATA) + "/movingai/" + name;
}

Mask maskOf(const MovingAiMap& map) {
  return maskFromOccupancy(map.grid);
}

TEST(Visibility, MovingAiScenariosWithinOnePercentOfTheAnyAngleOptimum) {
  int checked = 0;
  double worst = 0.0;
  for (const char* name : {"32room_000.map", "den520d.map"}) {
    const MovingAiMap map = loadMovingAiMap(dataPath(name));
    const ScenarioFile sf = loadScenarios(dataPath(std::string(name) + ".scen"), &map);
    const Mask m = maskOf(map);
    int taken = 0;
    for (const Scenario& sc : sf.scenarios) {
      if (sc.optimal_length < 8.0 || sc.optimal_length > 20.0 || taken >= 6) continue;
      if (sc.line % 3 != 0) continue;  // a spread, not the first few
      ++taken;
      const Cell s = sc.startCell(), g = sc.goalCell();
      const VisibilityPlan p = planVisibility(m, s, g);
      ASSERT_TRUE(p.found()) << name << " line " << sc.line << ": " << p.summary;
      EXPECT_LE(p.length, sc.optimal_length + 1e-4) << name << " line " << sc.line;
      EXPECT_EQ(sampledCollision(m, p), "");
      // Crop: every path no longer than the octile optimum stays within that distance of s.
      const int r = static_cast<int>(std::ceil(sc.optimal_length)) + 1;
      const int x0 = std::max(0, std::min(s.x, g.x) - r),
                x1 = std::min(m.width() - 1, std::max(s.x, g.x) + r);
      const int y0 = std::max(0, std::min(s.y, g.y) - r),
                y1 = std::min(m.height() - 1, std::max(s.y, g.y) + r);
      GridInfo ci;
      ci.width = x1 - x0 + 1;
      ci.height = y1 - y0 + 1;
      Mask crop(ci, 0);
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) crop(x - x0, y - y0) = m(x, y);
      const double opt = oracleLength(crop, Cell{s.x - x0, s.y - y0}, Cell{g.x - x0, g.y - y0});
      EXPECT_LE(p.length, opt * 1.01) << name << " line " << sc.line;
      worst = std::max(worst, std::abs(p.length - opt) / opt);
      EXPECT_GE(p.length, opt * 0.99 - 1e-9)
          << name << " line " << sc.line << " (pinch-free oracle is an upper bound only)";
      ++checked;
    }
  }
  EXPECT_GE(checked, 10);
  std::printf("%d MovingAI scenarios: largest relative difference from the oracle %.3g\n", checked,
              worst);
}

TEST(Visibility, LongMovingAiScenariosNoLongerThanOctileOptimum) {
  const MovingAiMap map = loadMovingAiMap(dataPath("den520d.map"));
  const ScenarioFile sf = loadScenarios(dataPath("den520d.map.scen"), &map);
  const Mask m = maskOf(map);
  int checked = 0;
  for (const Scenario& sc : sf.scenarios) {
    if (sc.line % 97 != 0) continue;
    const VisibilityPlan p = planVisibility(m, sc.startCell(), sc.goalCell());
    ASSERT_TRUE(p.found()) << "line " << sc.line << ": " << p.summary;
    EXPECT_LE(p.length, sc.optimal_length + 1e-3) << "line " << sc.line;
    EXPECT_GE(p.length, 0.92 * sc.optimal_length)
        << "line " << sc.line;  // octile <= 1.083 x Euclidean
    EXPECT_EQ(sampledCollision(m, p), "") << "line " << sc.line;
    ++checked;
  }
  EXPECT_GE(checked, 5);
}

TEST(Visibility, SimplifiedMovingAiMapNeverShorterStillFree) {
  const MovingAiMap map = loadMovingAiMap(dataPath("den520d.map"));
  const ScenarioFile sf = loadScenarios(dataPath("den520d.map.scen"), &map);
  const Mask m = maskOf(map);
  VisibilityOptions o;
  o.simplify_tolerance = 1.0;  // [m] = 1 cell on MovingAI maps
  int found = 0, tried = 0;
  double worst = 1.0;
  std::size_t nodes_exact = 0, nodes_simple = 0;
  for (const Scenario& sc : sf.scenarios) {
    if (sc.line % 151 != 0) continue;
    ++tried;
    const VisibilityPlan exact = planVisibility(m, sc.startCell(), sc.goalCell());
    const VisibilityPlan simple = planVisibility(m, sc.startCell(), sc.goalCell(), o);
    ASSERT_TRUE(exact.found());
    EXPECT_LT(simple.nodes, exact.nodes);
    if (!simple.found()) continue;  // allowed: a needed corner dropped
    ++found;
    EXPECT_GE(simple.length, exact.length - 1e-9) << "line " << sc.line;
    EXPECT_EQ(sampledCollision(m, simple), "") << "line " << sc.line;
    worst = std::max(worst, simple.length / exact.length);
    nodes_exact = exact.nodes;
    nodes_simple = simple.nodes;
  }
  EXPECT_GE(found, 3);
  std::printf("den520d simplified at 1 m: %zu of %zu nodes, %d of %d found, longest %.4fx\n",
              nodes_simple, nodes_exact, found, tried, worst);
}

TEST(Visibility, InvalidEndsAndOptions) {
  const Mask m = parseMask({"...", ".#.", "..."});
  EXPECT_EQ(planVisibility(m, Cell{1, 1}, Cell{0, 0}).status, PlanStatus::kInvalidStart);
  EXPECT_EQ(planVisibility(m, Cell{0, 0}, Cell{5, 0}).status, PlanStatus::kInvalidGoal);
  VisibilityOptions o;
  o.simplify_tolerance = -1.0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  const VisibilityPlan same = planVisibility(m, Cell{0, 0}, Cell{0, 0});
  ASSERT_TRUE(same.found()) << same.summary;
  EXPECT_EQ(same.length, 0.0);
  const Mask walled = parseMask({".#.", ".#.", ".#."});
  EXPECT_EQ(planVisibility(walled, Cell{0, 0}, Cell{2, 2}).status, PlanStatus::kUnreachable);
}

// --- the CLI -------------------------------------------------------------------------------

using harmonic_nav_test::CliRun;  // cli_run.hpp
using harmonic_nav_test::runCli;
using harmonic_nav_test::slurp;

TEST(VisibilityCli, ShorterThanDijkstraOnTheArenaAndBadSimplifyIsNamed) {
  const std::string arena = std::string(HARMONIC_NAV_SOURCE_DIR) + "/maps/lse_arena/lse_arena.yaml";
  const std::string ends = " --map " + arena + " --start 0.6,2.4 --goal 3.4,0.6 --json -";
  const CliRun v = runCli("--planner visibility" + ends);
  const CliRun d = runCli("--planner dijkstra" + ends);
  ASSERT_EQ(v.code, d.code) << v.err << d.err;
  ASSERT_EQ(d.code, 0) << d.err;
  const auto jv = nlohmann::json::parse(v.out), jd = nlohmann::json::parse(d.out);
  EXPECT_EQ(jv["status"], "found");
  EXPECT_LT(jv["length_m"].get<double>(), jd["length_m"].get<double>());  // 3.38 vs 3.60 m
  EXPECT_NEAR(jv["path_length_m"].get<double>(), jv["length_m"].get<double>(), 1e-3);
  EXPECT_GT(jv["nodes"].get<int>(), 0);
  EXPECT_GT(jv["clearance_min_m"].get<double>(), 0.2);  // outside the 0.2 m growth
  const CliRun bad = runCli("--planner visibility --simplify -0.5" + ends);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--simplify"), std::string::npos) << bad.err;
}

}  // namespace
