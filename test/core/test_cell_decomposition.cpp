// Cell decompositions (trapezoidal, quadtree) and their planner against independent oracles:
//  - the cells cover the free cells exactly once (no blocked cell, no overlap), a quadtree with
//    min_leaf > 1 losing exactly the free cells of its mixed leaves;
//  - trapezoidal cells: one interval per column, overlapping column to column, and maximal (two
//    runs of neighbouring columns that overlap one-to-one - recomputed here - share a cell);
//  - quadtree cells: aligned power-of-two squares;
//  - adjacency: the portal pairs are exactly the pairs of cells that hold two 4-adjacent free
//    cells (brute force), symmetric in portals_of, each portal at most portal_span edges;
//  - the path: found exactly when grid Dijkstra finds one (min_leaf 1), every segment free on
//    the grid (sampled every 0.01 cells, and segmentFree), no shorter than the any-angle
//    optimum (visibility planner);
// plus harmonic_nav_plan --planner cells (picture, JSON, bad options).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "harmonic_nav/core/movingai.hpp"
#include "harmonic_nav/core/planning/cell_decomposition.hpp"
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

/// Checks coverage, the cell shapes and the adjacency; returns "" or the first problem.
std::string checkDecomposition(const Mask& m, const CellDecomposition& d, int min_leaf) {
  Grid<int> count(m.info(), 0);
  for (std::size_t i = 0; i < d.cells.size(); ++i) {
    const DecompCell& c = d.cells[i];
    if (c.x1 < c.x0 || c.lo.size() != static_cast<std::size_t>(c.x1 - c.x0 + 1))
      return "cell " + std::to_string(i) + " has no columns";
    for (int x = c.x0; x <= c.x1; ++x) {
      const int lo = c.lo[static_cast<std::size_t>(x - c.x0)],
                hi = c.hi[static_cast<std::size_t>(x - c.x0)];
      if (lo > hi) return "empty column";
      if (x > c.x0) {
        const int plo = c.lo[static_cast<std::size_t>(x - 1 - c.x0)],
                  phi = c.hi[static_cast<std::size_t>(x - 1 - c.x0)];
        if (lo > phi || plo > hi) return "cell " + std::to_string(i) + ": columns do not overlap";
      }
      for (int y = lo; y <= hi; ++y) {
        if (!m.inBounds(x, y) || !m(x, y))
          return "cell " + std::to_string(i) + " holds a blocked cell";
        if (d.cell_of(x, y) != static_cast<int>(i)) return "cell_of disagrees with the spans";
        ++count(x, y);
      }
    }
    if (d.method == Decomposition::kQuadtree) {
      const int s = c.x1 - c.x0 + 1;
      if ((s & (s - 1)) != 0 || c.x0 % s != 0 || c.lo[0] % s != 0)
        return "not an aligned power-of-two square";
      for (std::size_t k = 0; k < c.lo.size(); ++k)
        if (c.lo[k] != c.lo[0] || c.hi[k] != c.lo[0] + s - 1) return "not a square";
    }
  }
  std::size_t lost = 0;
  for (std::size_t i = 0; i < m.size(); ++i) {
    if (count[i] > 1) return "overlap";
    if (m[i] && count[i] == 0) ++lost;
  }
  if (d.method == Decomposition::kTrapezoidal || min_leaf == 1) {
    if (lost != 0) return std::to_string(lost) + " free cells not covered";
  } else if (lost != d.mixed_free_cells) {
    return "lost " + std::to_string(lost) + " free cells, mixed leaves say " +
           std::to_string(d.mixed_free_cells);
  }
  // Adjacency by brute force.
  std::set<std::pair<int, int>> pairs, portal_pairs;
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x) {
      const int a = d.cell_of(x, y);
      if (a < 0) continue;
      for (const Cell& n : {Cell{x + 1, y}, Cell{x, y + 1}}) {
        if (!m.inBounds(n)) continue;
        const int b = d.cell_of[n];
        if (b >= 0 && b != a) pairs.insert({std::min(a, b), std::max(a, b)});
      }
    }
  for (std::size_t k = 0; k < d.portals.size(); ++k) {
    const Portal& p = d.portals[k];
    if (d.cell_of[p.ca] != p.a || d.cell_of[p.cb] != p.b) return "portal cells not in its cells";
    if (std::abs(p.ca.x - p.cb.x) + std::abs(p.ca.y - p.cb.y) != 1)
      return "portal cells not 4-adjacent";
    if (p.length < 1 || p.length > CellDecompositionOptions{}.portal_span)
      return "portal piece of " + std::to_string(p.length) + " edges";
    portal_pairs.insert({std::min(p.a, p.b), std::max(p.a, p.b)});
    for (const int c : {p.a, p.b}) {
      const auto& l = d.portals_of[static_cast<std::size_t>(c)];
      if (std::count(l.begin(), l.end(), static_cast<int>(k)) != 1)
        return "portals_of not symmetric";
    }
  }
  std::size_t listed = 0;
  for (const auto& l : d.portals_of) listed += l.size();
  if (listed != 2 * d.portals.size()) return "portals_of lists extra portals";
  if (pairs != portal_pairs) return "portal pairs differ from the brute-force adjacency";
  if (d.method == Decomposition::kTrapezoidal) {
    // Maximality: recompute the runs and the one-to-one overlaps.
    auto runs = [&](int x) {
      std::vector<std::pair<int, int>> r;
      for (int y = 0; y < m.height();) {
        if (!m(x, y)) {
          ++y;
          continue;
        }
        const int lo = y;
        while (y < m.height() && m(x, y)) ++y;
        r.push_back({lo, y - 1});
      }
      return r;
    };
    for (int x = 0; x + 1 < m.width(); ++x) {
      const auto A = runs(x), B = runs(x + 1);
      auto ov = [](std::pair<int, int> a, std::pair<int, int> b) {
        return a.first <= b.second && b.first <= a.second;
      };
      for (const auto& a : A)
        for (const auto& b : B) {
          if (!ov(a, b)) continue;
          int na = 0, nb = 0;
          for (const auto& bb : B) na += ov(a, bb);
          for (const auto& aa : A) nb += ov(aa, b);
          const bool same = d.cell_of(x, a.first) == d.cell_of(x + 1, b.first);
          if ((na == 1 && nb == 1) != same)
            return "trapezoid cells not maximal / wrongly merged at column " + std::to_string(x);
        }
    }
  }
  return "";
}

std::string pathProblem(const Mask& m, const CellPlan& p) {
  for (std::size_t i = 0; i + 1 < p.waypoints.size(); ++i) {
    const Cell a = p.waypoints[i], b = p.waypoints[i + 1];
    if (!segmentFree(m, HalfPoint{2 * a.x + 1, 2 * a.y + 1}, HalfPoint{2 * b.x + 1, 2 * b.y + 1}))
      return "segment " + std::to_string(i) + " not free (segmentFree)";
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    const int k = std::max(1, static_cast<int>(len * 100.0));
    for (int j = 0; j <= k; ++j) {
      const double t = double(j) / k;
      const double x = a.x + 0.5 + t * (b.x - a.x), y = a.y + 0.5 + t * (b.y - a.y);
      const double fx = std::floor(x), fy = std::floor(y);
      if (x == fx || y == fy) continue;  // on a grid line: segmentFree decided it
      if (!m(static_cast<int>(fx), static_cast<int>(fy)))
        return "segment " + std::to_string(i) + " crosses a blocked cell";
    }
  }
  return "";
}

TEST(CellDecomposition, RandomMapsCoverAdjacencyAndPaths) {
  std::mt19937 rng(23);
  int found = 0;
  double ratio_sum = 0.0;
  for (int map = 0; map < 25; ++map) {
    const Mask m = randomRectangles(rng, 37, 29, 18, 6);
    GridSearch gs(m);
    for (const Decomposition method : {Decomposition::kTrapezoidal, Decomposition::kQuadtree}) {
      CellDecompositionOptions o;
      o.method = method;
      const CellDecomposition d = decompose(m, o);
      ASSERT_EQ(checkDecomposition(m, d, 1), "") << "map " << map << " " << toString(method);
      for (int q = 0; q < 3; ++q) {
        const Cell s = randomFree(m, rng), g = randomFree(m, rng);
        const CellPlan p = planCells(d, m, s, g);
        ASSERT_EQ(p.found(), gs.dijkstra(s, g).found()) << p.summary;
        if (!p.found()) continue;
        ++found;
        EXPECT_EQ(p.waypoints.front().x, s.x);
        EXPECT_EQ(p.waypoints.back().y, g.y);
        EXPECT_EQ(pathProblem(m, p), "") << "map " << map << " " << toString(method);
        const VisibilityPlan v = planVisibility(m, s, g);
        ASSERT_TRUE(v.found());
        EXPECT_GE(p.length, v.length - 1e-9);
        ratio_sum += p.length / std::max(1.0, v.length);
      }
    }
  }
  EXPECT_GE(found, 100);
  // Portal paths are not optimal (a short hop between two cells can detour to a portal's middle),
  // 1.33 on average on these small cluttered maps when written (portal midpoints zig-zag).
  EXPECT_LT(ratio_sum / found, 1.6);
  std::printf("mean length / any-angle optimum: %.3f over %d paths\n", ratio_sum / found, found);
}

TEST(CellDecomposition, QuadtreeMixedLeavesLoseExactlyTheirFreeCells) {
  std::mt19937 rng(5);
  for (int map = 0; map < 10; ++map) {
    const Mask m = randomRectangles(rng, 40, 33, 20, 6);
    for (const int leaf : {2, 4, 8}) {
      CellDecompositionOptions o;
      o.method = Decomposition::kQuadtree;
      o.min_leaf = leaf;
      const CellDecomposition d = decompose(m, o);
      ASSERT_EQ(checkDecomposition(m, d, leaf), "") << "map " << map << " min_leaf " << leaf;
      EXPECT_GT(d.mixed_leaves, 0u);
      for (int q = 0; q < 3; ++q) {
        const Cell s = randomFree(m, rng), g = randomFree(m, rng);
        const CellPlan p = planCells(d, m, s, g);
        if (d.cell_of[s] < 0) {
          EXPECT_EQ(p.status, PlanStatus::kInvalidStart);
        }
        if (p.found()) {
          EXPECT_EQ(pathProblem(m, p), "");
        }
      }
    }
  }
  CellDecompositionOptions bad;
  bad.min_leaf = 0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  EXPECT_THROW(decompositionFromString("voronoi"), std::invalid_argument);
}

TEST(CellDecomposition, MovingAiMapDecomposesAndPlans) {
  const std::string dir = std::string(HARMONIC_NAV_TEST_DATA) + "/movingai/";
  const MovingAiMap map = loadMovingAiMap(dir + "den520d.map");
  const ScenarioFile sf = loadScenarios(dir + "den520d.map.scen", &map);
  const Mask m = maskFromOccupancy(map.grid);
  for (const Decomposition method : {Decomposition::kTrapezoidal, Decomposition::kQuadtree}) {
    CellDecompositionOptions o;
    o.method = method;
    const CellDecomposition d = decompose(m, o);
    ASSERT_EQ(checkDecomposition(m, d, 1), "") << toString(method);
    int n = 0;
    for (const Scenario& sc : sf.scenarios) {
      if (sc.line % 113 != 0) continue;
      const CellPlan p = planCells(d, m, sc.startCell(), sc.goalCell());
      ASSERT_TRUE(p.found()) << toString(method) << " line " << sc.line << ": " << p.summary;
      EXPECT_EQ(pathProblem(m, p), "") << toString(method) << " line " << sc.line;
      EXPECT_GE(p.length, 0.92 * sc.optimal_length);  // octile <= 1.083 x any-angle
      ++n;
    }
    EXPECT_GE(n, 5);
  }
}

// --- the CLI -------------------------------------------------------------------------------

using harmonic_nav_test::CliRun;  // cli_run.hpp
using harmonic_nav_test::runCli;
using harmonic_nav_test::slurp;

TEST(CellsCli, BothDecompositionsPlanAndDrawAndBadOptionsAreNamed) {
  const std::string arena = std::string(HARMONIC_NAV_SOURCE_DIR) + "/maps/lse_arena/lse_arena.yaml";
  const std::string ends = " --map " + arena + " --start 0.6,2.4 --goal 3.4,0.6";
  for (const std::string dec : {"trapezoidal", "quadtree"}) {
    const std::string png = ::testing::TempDir() + "hn_cells_" + dec + ".png";
    std::remove(png.c_str());
    const CliRun r =
        runCli("--planner cells --decomposition " + dec + ends + " --json - --out " + png);
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["status"], "found");
    EXPECT_EQ(j["decomposition"], dec);
    EXPECT_GT(j["cells"].get<int>(), 1);
    EXPECT_GT(j["clearance_min_m"].get<double>(), 0.0);
    EXPECT_GT(slurp(png).size(), 1000u) << png;
  }
  CliRun bad = runCli("--planner cells --decomposition hexagonal" + ends);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--decomposition"), std::string::npos) << bad.err;
  bad = runCli("--planner cells --min-leaf 4" + ends);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--min-leaf"), std::string::npos) << bad.err;
  bad = runCli("--planner cells --decomposition quadtree --min-leaf 0" + ends);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--min-leaf"), std::string::npos) << bad.err;
}

}  // namespace
