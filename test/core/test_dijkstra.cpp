// Grid Dijkstra / A* and the general-graph Dijkstra against independent oracles: Bellman-Ford
// relaxation to a fixed point on small random grids (uniform and graded costs), Floyd-Warshall
// on random graphs, and hand-built cases for the status values, corner cutting, the goal
// tolerance and start clearing.
#include "harmonic_nav/core/planning/dijkstra.hpp"

#include "random_masks.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

using namespace harmonic_nav;
using namespace harmonic_nav::planning;

namespace {

using harmonic_nav_test::randomMask;
using harmonic_nav_test::randomFree;

const double kInf = std::numeric_limits<double>::infinity();

// Bellman-Ford from `src`: relax every allowed move of every cell until nothing changes.
// Written from the move rules alone (moveAllowed), independent of GridSearch's inner loop.
std::vector<double> bellmanFord(const Grid<std::uint8_t>& m, const Cell& src, Connectivity conn,
                                const Grid<float>* pen) {
  std::vector<double> d(m.size(), kInf);
  d[m.index(src)] = 0.0;
  bool changed = true;
  while (changed) {
    changed = false;
    for (int y = 0; y < m.height(); ++y)
      for (int x = 0; x < m.width(); ++x) {
        const Cell a{x, y};
        if (!(d[m.index(a)] < kInf)) continue;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const Cell b{x + dx, y + dy};
            if (!moveAllowed(m, a, b, conn)) continue;
            double wgt = std::sqrt(double(dx * dx + dy * dy));
            if (pen) wgt *= 1.0 + 0.5 * (double((*pen)[a]) + double((*pen)[b]));
            if (d[m.index(a)] + wgt < d[m.index(b)] - 1e-12) {
              d[m.index(b)] = d[m.index(a)] + wgt;
              changed = true;
            }
          }
      }
  }
  return d;
}

double costOf(const std::vector<Cell>& cells, const Grid<float>* pen) {
  double c = 0.0;
  for (std::size_t i = 1; i < cells.size(); ++i) {
    double wgt = stepLength(cells[i].x - cells[i - 1].x, cells[i].y - cells[i - 1].y);
    if (pen) wgt *= 1.0 + 0.5 * (double((*pen)[cells[i - 1]]) + double((*pen)[cells[i]]));
    c += wgt;
  }
  return c;
}

TEST(GridDijkstra, MatchesBellmanFordOnRandomGrids) {
  std::mt19937 rng(20261213);
  int compared = 0, unreachable = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Grid<std::uint8_t> m = randomMask(17, 13, 0.3, rng, 0.05);
    GridSearch gs(m);
    for (Connectivity conn : {Connectivity::kEight, Connectivity::kFour}) {
      const Cell s = randomFree(m, rng), g = randomFree(m, rng);
      const std::vector<double> oracle = bellmanFord(m, s, conn, nullptr);
      GridSearchOptions o;
      o.connectivity = conn;
      const GridPlan dj = gs.dijkstra(s, g, o);
      const GridPlan as = gs.astar(s, g, o);
      const double want = oracle[m.index(g)];
      if (!(want < kInf)) {
        EXPECT_EQ(dj.status, PlanStatus::kUnreachable);
        EXPECT_EQ(as.status, PlanStatus::kUnreachable);
        EXPECT_TRUE(dj.cells.empty());
        ++unreachable;
        continue;
      }
      for (const GridPlan* p : {&dj, &as}) {
        ASSERT_EQ(p->status, PlanStatus::kFound) << p->summary;
        EXPECT_NEAR(p->length, want, 1e-9);
        EXPECT_NEAR(p->cost, want, 1e-9);
        EXPECT_EQ(checkPath(m, p->cells, conn), "");
        EXPECT_EQ(p->cells.front(), s);
        EXPECT_EQ(p->cells.back(), g);
        EXPECT_NEAR(p->length_m, want * 0.05, 1e-9);
      }
      ++compared;
    }
  }
  EXPECT_GT(compared, 60);
  EXPECT_GT(unreachable, 0);  // the sample must exercise both outcomes
}

TEST(GridDijkstra, GradedCostsMatchBellmanFord) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> up(0.0f, 3.0f);
  for (int trial = 0; trial < 30; ++trial) {
    const Grid<std::uint8_t> m = randomMask(15, 15, 0.2, rng, 0.05);
    Grid<float> pen(m.info(), 0.0f);
    for (auto& v : pen) v = up(rng);
    GridSearch gs(m, &pen);
    const Cell s = randomFree(m, rng), g = randomFree(m, rng);
    const std::vector<double> oracle = bellmanFord(m, s, Connectivity::kEight, &pen);
    const double want = oracle[m.index(g)];
    const GridPlan dj = gs.dijkstra(s, g), as = gs.astar(s, g);
    if (!(want < kInf)) {
      EXPECT_EQ(dj.status, PlanStatus::kUnreachable);
      continue;
    }
    for (const GridPlan* p : {&dj, &as}) {
      ASSERT_TRUE(p->found()) << p->summary;
      EXPECT_NEAR(p->cost, want, 1e-6 * want + 1e-9);
      EXPECT_NEAR(costOf(p->cells, &pen), want, 1e-6 * want + 1e-9);
      EXPECT_EQ(checkPath(m, p->cells, Connectivity::kEight), "");
    }
  }
}

// Weighted A* (GridSearchOptions::weight W): on random grids, uniform and graded, 8- and
// 4-connected, the path is valid, its cost (recomputed from the cells) equals the reported one
// and lies within W times the Bellman-Ford optimum; W = 1 is the optimum itself.
TEST(GridAStar, WeightedWithinWOfBellmanFord) {
  std::mt19937 rng(16);
  std::uniform_real_distribution<float> up(0.0f, 2.0f);
  int compared = 0, longer = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const Grid<std::uint8_t> m = randomMask(31, 23, 0.3, rng);
    Grid<float> pen(m.info(), 0.0f);
    for (auto& v : pen) v = up(rng);
    const bool graded = trial % 2 == 1;
    GridSearch gs(m, graded ? &pen : nullptr);
    const Connectivity conn = trial % 4 < 2 ? Connectivity::kEight : Connectivity::kFour;
    const Cell s = randomFree(m, rng), g = randomFree(m, rng);
    const double want = bellmanFord(m, s, conn, graded ? &pen : nullptr)[m.index(g)];
    for (double w : {1.0, 1.02, 1.1, 1.5, 3.0}) {
      GridSearchOptions o;
      o.connectivity = conn;
      o.weight = w;
      const GridPlan p = gs.astar(s, g, o);
      if (!(want < kInf)) {
        EXPECT_EQ(p.status, PlanStatus::kUnreachable);
        continue;
      }
      ASSERT_TRUE(p.found()) << p.summary;
      EXPECT_EQ(checkPath(m, p.cells, conn), "");
      EXPECT_EQ(p.cells.front(), s);
      EXPECT_EQ(p.cells.back(), g);
      const double c = costOf(p.cells, graded ? &pen : nullptr);
      EXPECT_LE(c, p.cost + 1e-9);
      EXPECT_LE(c, w * want + 1e-9) << "trial " << trial << " W " << w;
      if (w == 1.0) {
        EXPECT_NEAR(c, want, 1e-9 * want + 1e-9);
      }
      longer += c > want + 1e-9;
      ++compared;
    }
  }
  EXPECT_GT(compared, 100);
  EXPECT_GT(longer, 0);  // the weight must matter somewhere, or the bound is not exercised
  GridSearchOptions bad;
  for (double w : {0.99, 0.0, -1.0, std::nan(""), kInf}) {
    bad.weight = w;
    EXPECT_THROW(bad.validate(), std::invalid_argument) << w;
  }
}

TEST(GridDijkstra, WholeMapPotentialEqualsOracleEverywhereAndDescends) {
  std::mt19937 rng(99);
  const Grid<std::uint8_t> m = randomMask(30, 24, 0.25, rng, 0.05);
  const Cell goal = randomFree(m, rng);
  GridSearch gs(m);
  gs.potential(goal);
  const std::vector<double> oracle = bellmanFord(m, goal, Connectivity::kEight, nullptr);
  int reached = 0;
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x) {
      const double o = oracle[m.index(x, y)], got = gs.distance(Cell{x, y});
      if (!(o < kInf)) {
        EXPECT_FALSE(got < kInf);
        continue;
      }
      EXPECT_NEAR(got, o, 1e-9);
      const std::vector<Cell> path = gs.descend(Cell{x, y});
      ASSERT_FALSE(path.empty());
      EXPECT_EQ(path.back(), goal);
      EXPECT_NEAR(pathLength(path), o, 1e-9);
      ++reached;
    }
  EXPECT_GT(reached, 100);
}

TEST(GridDijkstra, NoCornerCutting) {
  // Two blocked cells touching at a corner: the diagonal between them is closed.
  //   y=1: . X
  //   y=0: X .
  Grid<std::uint8_t> m(2, 2, 1.0, 1);
  m(0, 0) = 0;
  m(1, 1) = 0;
  GridSearch gs(m);
  EXPECT_EQ(gs.dijkstra({1, 0}, {0, 1}).status, PlanStatus::kUnreachable);
  EXPECT_EQ(gs.astar({1, 0}, {0, 1}).status, PlanStatus::kUnreachable);
  // One blocked corner cell forces the path around it: length 2, not sqrt 2.
  Grid<std::uint8_t> m2(2, 2, 1.0, 1);
  m2(1, 1) = 0;
  GridSearch gs2(m2);
  EXPECT_NEAR(gs2.dijkstra({1, 0}, {0, 1}).length, 2.0, 1e-12);
  EXPECT_NEAR(gs2.astar({1, 0}, {0, 1}).length, 2.0, 1e-12);
  // Free 2x2: the diagonal.
  Grid<std::uint8_t> m3(2, 2, 1.0, 1);
  GridSearch gs3(m3);
  EXPECT_NEAR(gs3.dijkstra({1, 0}, {0, 1}).length, std::sqrt(2.0), 1e-12);
}

TEST(GridDijkstra, StatusValues) {
  Grid<std::uint8_t> m(10, 5, 1.0, 1);
  for (int y = 0; y < 5; ++y) m(5, y) = 0;  // wall across the map
  GridSearch gs(m);
  const GridPlan u = gs.dijkstra({0, 0}, {9, 4});
  EXPECT_EQ(u.status, PlanStatus::kUnreachable);
  EXPECT_TRUE(u.cells.empty());
  EXPECT_FALSE(u.summary.empty());
  EXPECT_EQ(gs.astar({0, 0}, {9, 4}).status, PlanStatus::kUnreachable);
  EXPECT_EQ(gs.dijkstra({-1, 0}, {1, 1}).status, PlanStatus::kInvalidStart);
  EXPECT_EQ(gs.dijkstra({5, 2}, {1, 1}).status, PlanStatus::kInvalidStart);
  EXPECT_EQ(gs.dijkstra({0, 0}, {10, 0}).status, PlanStatus::kInvalidGoal);
  EXPECT_EQ(gs.dijkstra({0, 0}, {5, 2}).status, PlanStatus::kInvalidGoal);
  EXPECT_EQ(gs.astar({0, 0}, {5, 2}).status, PlanStatus::kInvalidGoal);
  const GridPlan same = gs.dijkstra({2, 2}, {2, 2});
  ASSERT_TRUE(same.found());
  EXPECT_EQ(same.cells.size(), 1u);
  EXPECT_EQ(same.length, 0.0);
  EXPECT_STREQ(toString(PlanStatus::kInvalidGoal), "invalid_goal");
  GridSearchOptions bad;
  bad.goal_tolerance = -1.0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

TEST(GridDijkstra, GoalToleranceChoosesNearestReachableCell) {
  // Resolution 0.1 m; a blocked 5x5 block with the goal in its centre.
  Grid<std::uint8_t> m(20, 20, 0.1, 1);
  for (int y = 8; y <= 12; ++y)
    for (int x = 8; x <= 12; ++x) m(x, y) = 0;
  GridSearch gs(m);
  const Cell goal{10, 10};
  for (bool astar : {false, true}) {
    GridSearchOptions o;
    o.goal_tolerance = 0.0;
    EXPECT_EQ((astar ? gs.astar({0, 0}, goal, o) : gs.dijkstra({0, 0}, goal, o)).status,
              PlanStatus::kInvalidGoal);
    o.goal_tolerance = 0.2;  // 2 cells: nothing free within
    EXPECT_EQ((astar ? gs.astar({0, 0}, goal, o) : gs.dijkstra({0, 0}, goal, o)).status,
              PlanStatus::kInvalidGoal);
    o.goal_tolerance = 0.35;  // 3.5 cells: the nearest free cells are at distance 3 (e.g. (7, 10))
    const GridPlan p = astar ? gs.astar({0, 0}, goal, o) : gs.dijkstra({0, 0}, goal, o);
    ASSERT_TRUE(p.found()) << p.summary;
    const int dx = p.goal_used.x - goal.x, dy = p.goal_used.y - goal.y;
    EXPECT_EQ(dx * dx + dy * dy, 9);
    // Among the four cells at distance 3, the one nearest to the start: (7, 10) or (10, 7).
    EXPECT_TRUE(p.goal_used == (Cell{7, 10}) || p.goal_used == (Cell{10, 7}));
    EXPECT_EQ(p.cells.back(), p.goal_used);
    EXPECT_EQ(checkPath(m, p.cells, Connectivity::kEight), "");
  }
  // A free but unreachable goal: the nearest reachable cell within the tolerance.
  Grid<std::uint8_t> w(12, 5, 1.0, 1);
  for (int y = 0; y < 5; ++y) w(6, y) = 0;
  GridSearch gw(w);
  GridSearchOptions o;
  o.goal_tolerance = 2.5;
  const GridPlan p = gw.dijkstra({0, 2}, {7, 2}, o);
  ASSERT_TRUE(p.found());
  EXPECT_EQ(p.goal_used, (Cell{5, 2}));
  o.goal_tolerance = 1.5;
  EXPECT_EQ(gw.dijkstra({0, 2}, {7, 2}, o).status, PlanStatus::kUnreachable);
}

TEST(GridDijkstra, ClearStartLeavesInflatedStartCell) {
  Grid<std::uint8_t> m(10, 10, 1.0, 1);
  m(3, 3) = 0;
  GridSearch gs(m);
  EXPECT_EQ(gs.dijkstra({3, 3}, {8, 8}).status, PlanStatus::kInvalidStart);
  GridSearchOptions o;
  o.clear_start = true;
  for (bool astar : {false, true}) {
    const GridPlan p = astar ? gs.astar({3, 3}, {8, 8}, o) : gs.dijkstra({3, 3}, {8, 8}, o);
    ASSERT_TRUE(p.found()) << p.summary;
    EXPECT_NEAR(p.length, 5.0 * std::sqrt(2.0), 1e-12);
    EXPECT_EQ(p.cells.front(), (Cell{3, 3}));
  }
  // The clearing is for that query only.
  EXPECT_FALSE(gs.traversable({3, 3}));
  EXPECT_EQ(gs.dijkstra({0, 0}, {3, 3}).status, PlanStatus::kInvalidGoal);
}

TEST(GraphDijkstra, MatchesFloydWarshall) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uw(0.0, 10.0);
  std::uniform_int_distribution<int> un(0, 24);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 25;
    WeightedGraph g(n);
    std::vector<std::vector<double>> fw(n, std::vector<double>(n, kInf));
    for (int i = 0; i < n; ++i) fw[i][i] = 0.0;
    for (int e = 0; e < 45; ++e) {
      const int a = un(rng), b = un(rng);
      const double wgt = uw(rng);
      const bool both = (e % 3) != 0;
      g.addEdge(a, b, wgt, both);
      fw[a][b] = std::min(fw[a][b], wgt);
      if (both) fw[b][a] = std::min(fw[b][a], wgt);
    }
    for (int k = 0; k < n; ++k)
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) fw[i][j] = std::min(fw[i][j], fw[i][k] + fw[k][j]);
    const int s = un(rng);
    const GraphPath all = graphDijkstra(g, s);
    for (int t = 0; t < n; ++t) {
      if (fw[s][t] < kInf) {
        EXPECT_NEAR(all.dist[t], fw[s][t], 1e-9);
        const GraphPath p = graphDijkstra(g, s, t);
        ASSERT_EQ(p.status, PlanStatus::kFound);
        EXPECT_NEAR(p.cost, fw[s][t], 1e-9);
        // The node sequence uses real edges and adds up to the cost.
        double c = 0.0;
        for (std::size_t i = 1; i < p.nodes.size(); ++i) {
          double best = kInf;
          for (const auto& e : g.edges(p.nodes[i - 1]))
            if (e.to == p.nodes[i]) best = std::min(best, e.weight);
          ASSERT_LT(best, kInf);
          c += best;
        }
        EXPECT_NEAR(c, fw[s][t], 1e-9);
      } else {
        EXPECT_FALSE(all.dist[t] < kInf);
        EXPECT_EQ(graphDijkstra(g, s, t).status, PlanStatus::kUnreachable);
      }
    }
  }
  WeightedGraph g(2);
  EXPECT_THROW(g.addEdge(0, 2, 1.0), std::out_of_range);
  EXPECT_THROW(g.addEdge(0, 1, -1.0), std::invalid_argument);
  EXPECT_EQ(graphDijkstra(g, 5, 0).status, PlanStatus::kInvalidStart);
}

}  // namespace
