// Zelinsky's path transform: alpha = 0 is the distance transform; with obstacle costs it equals
// a general-graph Dijkstra over the same cost definition (each cell's cost paid when the path
// passes it); the descent's path cost adds up to the transform value; the obstacle terms have
// their stated shape; and on the Willow Garage map a larger alpha buys clearance with length.
#include "harmonic_nav/core/planning/path_transform.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "harmonic_nav/core/map_io.hpp"
#include "harmonic_nav/core/planning/dijkstra.hpp"

#include "random_masks.hpp"

using namespace harmonic_nav;
using namespace harmonic_nav::planning;

namespace {

using harmonic_nav_test::randomMask;
using harmonic_nav_test::freeAt;

const double kInf = std::numeric_limits<double>::infinity();

TEST(PathTransform, AlphaZeroIsTheDistanceTransform) {
  const Grid<std::uint8_t> m = randomMask(40, 30, 0.25, 5);
  Grid<double> zero(m.info(), 0.0);
  Cell goal{20, 15};
  Grid<std::uint8_t> mm = m;
  mm[goal] = 1;
  const DistanceTransform dt = distanceTransform(mm, {goal});
  const DistanceTransform pt = pathTransform(mm, {goal}, zero);
  for (std::size_t i = 0; i < mm.size(); ++i) {
    if (dt.value[i] < kInf) {
      EXPECT_EQ(pt.value[i], dt.value[i]);
    } else {
      EXPECT_FALSE(pt.value[i] < kInf);
    }
  }
  EXPECT_EQ(pt.passes, dt.passes);
}

TEST(PathTransform, MatchesGraphDijkstraWithCellCosts) {
  for (unsigned seed = 1; seed <= 10; ++seed) {
    const Grid<std::uint8_t> m = randomMask(25, 20, 0.2, seed);
    std::mt19937 rng(seed + 100);
    std::uniform_real_distribution<double> uc(0.0, 5.0);
    Grid<double> cost(m.info(), 0.0);
    for (auto& c : cost) c = uc(rng);
    Cell goal{12, 10};
    Grid<std::uint8_t> mm = m;
    mm[goal] = 1;
    // Oracle: edges n -> c of weight step + cost(c) (the cost of c paid when leaving it),
    // searched from the goal; PT(c) = dist(c) + cost(goal).
    WeightedGraph g(static_cast<int>(mm.size()));
    for (int y = 0; y < mm.height(); ++y)
      for (int x = 0; x < mm.width(); ++x) {
        if (!mm(x, y)) continue;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            if (dx == 0 && dy == 0) continue;
            const int nx = x + dx, ny = y + dy;
            if (!freeAt(mm, nx, ny)) continue;
            if (dx != 0 && dy != 0 && !(freeAt(mm, x + dx, y) && freeAt(mm, x, y + dy))) continue;
            const double w = (dx != 0 && dy != 0) ? std::sqrt(2.0) : 1.0;
            // edge from neighbour n=(nx,ny) to c=(x,y): the path c -> n leaves c
            g.addEdge(static_cast<int>(mm.index(nx, ny)), static_cast<int>(mm.index(x, y)),
                      w + cost(x, y), false);
          }
      }
    const GraphPath oracle = graphDijkstra(g, static_cast<int>(mm.index(goal)));
    const DistanceTransform pt = pathTransform(mm, {goal}, cost);
    ASSERT_TRUE(pt.converged);
    int reached = 0;
    for (std::size_t i = 0; i < mm.size(); ++i) {
      if (!(oracle.dist[i] < kInf)) {
        EXPECT_FALSE(pt.value[i] < kInf);
        continue;
      }
      const double want = oracle.dist[i] + cost[goal];
      ASSERT_NEAR(pt.value[i], want, 1e-9 * (1.0 + want)) << "seed " << seed << " index " << i;
      ++reached;
      // The descent's path: length + sum of the costs of its cells = PT(start).
      const GridPlan p = descendPathTransform(pt, mm, cost, mm.info().cellOf(i));
      ASSERT_TRUE(p.found()) << p.summary;
      double c = p.length;
      for (const Cell& cell : p.cells) c += cost[cell];
      EXPECT_NEAR(c, want, 1e-9 * (1.0 + want));
      EXPECT_EQ(checkPath(mm, p.cells, Connectivity::kEight), "");
    }
    EXPECT_GT(reached, 50);
  }
}

TEST(PathTransform, ObstacleTermShapes) {
  EXPECT_DOUBLE_EQ(obstacleTerm(0.0, ObstacleTerm::kLinear, 2.0), 1.0);
  EXPECT_DOUBLE_EQ(obstacleTerm(1.0, ObstacleTerm::kLinear, 2.0), 0.5);
  EXPECT_DOUBLE_EQ(obstacleTerm(1.0, ObstacleTerm::kQuadratic, 2.0), 0.25);
  EXPECT_DOUBLE_EQ(obstacleTerm(2.0, ObstacleTerm::kLinear, 2.0), 0.0);
  EXPECT_DOUBLE_EQ(obstacleTerm(5.0, ObstacleTerm::kQuadratic, 2.0), 0.0);
  for (double d = 0.0; d < 2.5; d += 0.1)
    EXPECT_GE(obstacleTerm(d, ObstacleTerm::kQuadratic, 2.0),
              obstacleTerm(d + 0.1, ObstacleTerm::kQuadratic, 2.0));
  PathTransformOptions o;
  o.alpha = -1.0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = PathTransformOptions();
  o.influence_distance = 0.0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  EXPECT_EQ(obstacleTermFromString("costmap"), ObstacleTerm::kCostmap);
  EXPECT_THROW(obstacleTermFromString("cubic"), std::invalid_argument);
}

TEST(PathTransform, CostmapTermUsesInflationCosts) {
  OccupancyGrid map(40, 20, 0.05, 0);
  for (int x = 0; x < 40; ++x) map(x, 10) = 100;
  CSpaceOptions co;
  co.robot_radius = 0.1;
  co.inflation_radius = 0.5;
  const CSpace cs = buildCSpace(map, co);
  PathTransformOptions o;
  o.term = ObstacleTerm::kCostmap;
  o.alpha = 2.0;
  const Grid<double> c = pathTransformCellCost(cs, o);
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (cs.cost[i] <= 252) {
      EXPECT_DOUBLE_EQ(c[i], 2.0 * cs.cost[i] / 252.0);
    }
  }
}

TEST(PathTransform, AlphaTradesLengthForClearanceOnWillowGarage) {
  const std::string yaml =
      std::string(HARMONIC_NAV_SOURCE_DIR) + "/maps/willow_full/willow-full-0.05.yaml";
  const LoadedMap lm = loadMap(yaml);
  CSpaceOptions co;
  co.robot_radius = 0.2;
  const CSpace cs = buildCSpace(lm.grid, co);
  const Grid<std::uint8_t> mask = maskFromCSpace(cs);
  // Start and goal: two free cells far apart in the largest component (from a Dijkstra field).
  GridSearch gs(mask);
  Cell start{-1, -1};
  for (int y = mask.height() / 2; y < mask.height() && start.x < 0; ++y)
    for (int x = mask.width() / 4; x < mask.width() && start.x < 0; ++x)
      if (mask(x, y)) start = Cell{x, y};
  ASSERT_GE(start.x, 0);
  gs.potential(start);
  Cell goal = start;
  for (int y = 0; y < mask.height(); ++y)
    for (int x = 0; x < mask.width(); ++x)
      if (gs.distance(Cell{x, y}) < GridSearch::kInf && gs.distance(Cell{x, y}) > gs.distance(goal))
        goal = Cell{x, y};
  ASSERT_GT(gs.distance(goal), 300.0);
  double prev_len = 0.0, prev_mean = 0.0;
  for (double alpha : {0.0, 5.0, 50.0}) {
    PathTransformOptions o;
    o.alpha = alpha;
    o.influence_distance = 1.0;
    const GridPlan p = planPathTransform(cs, mask, start, goal, o);
    ASSERT_TRUE(p.found()) << p.summary;
    EXPECT_EQ(checkPath(mask, p.cells, Connectivity::kEight), "");
    double mean = 0.0;
    for (const Cell& c : p.cells) mean += cs.clearance[c];
    mean /= static_cast<double>(p.cells.size());
    if (alpha == 0.0) {
      EXPECT_NEAR(p.length, gs.distance(goal), 1e-6);  // DT = Dijkstra
    }
    EXPECT_GE(p.length, prev_len - 1e-9) << "alpha " << alpha;
    EXPECT_GT(mean, prev_mean) << "alpha " << alpha;
    prev_len = p.length;
    prev_mean = mean;
  }
}

}  // namespace
