// Jarvis distance transform against independent oracles: closed forms on an empty grid
// (octile, chamfer 3-4, Manhattan), a general-graph Dijkstra over the same move set built from
// the move rules written out here (all three metrics, with obstacles), the grid Dijkstra
// field, and the status values (plateau = unreachable, blocked goal, pass limit).
#include "harmonic_nav/core/planning/distance_transform.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "harmonic_nav/core/planning/dijkstra.hpp"

#include "random_masks.hpp"

using namespace harmonic_nav;
using namespace harmonic_nav::planning;

namespace {

using harmonic_nav_test::randomMask;
using harmonic_nav_test::freeAt;

const double kInf = std::numeric_limits<double>::infinity();

// The oracle's move set, written from the rules in the header comment: orthogonal 1,
// diagonal (both orthogonal cells free), knight (2,1) needing (1,0) and (1,1) free.
WeightedGraph oracleGraph(const Grid<std::uint8_t>& m, DistanceMetric metric, Connectivity conn) {
  WeightedGraph g(static_cast<int>(m.size()));
  const double diag = metric == DistanceMetric::kOctile ? std::sqrt(2.0)
                      : metric == DistanceMetric::kChamfer34 ? 4.0 / 3.0 : 1.4;
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x) {
      if (!m(x, y)) continue;
      const int a = static_cast<int>(m.index(x, y));
      auto add = [&](int nx, int ny, double w) {
        g.addEdge(a, static_cast<int>(m.index(nx, ny)), w, false);
      };
      for (int d = 0; d < 4; ++d) {
        const int nx = x + kNeighbourDx[d], ny = y + kNeighbourDy[d];
        if (freeAt(m, nx, ny)) add(nx, ny, 1.0);
      }
      if (conn == Connectivity::kFour) continue;
      for (int sy : {-1, 1})
        for (int sx : {-1, 1}) {
          if (freeAt(m, x + sx, y + sy) && freeAt(m, x + sx, y) && freeAt(m, x, y + sy))
            add(x + sx, y + sy, diag);
          if (metric != DistanceMetric::kChamfer5711) continue;
          if (freeAt(m, x + 2 * sx, y + sy) && freeAt(m, x + sx, y) && freeAt(m, x + sx, y + sy))
            add(x + 2 * sx, y + sy, 2.2);
          if (freeAt(m, x + sx, y + 2 * sy) && freeAt(m, x, y + sy) && freeAt(m, x + sx, y + sy))
            add(x + sx, y + 2 * sy, 2.2);
        }
    }
  return g;
}

TEST(DistanceTransform, ClosedFormsOnEmptyGrid) {
  Grid<std::uint8_t> m(21, 17, 1.0, 1);
  const Cell goal{7, 9};
  DistanceTransformOptions o;
  const DistanceTransform oct = distanceTransform(m, {goal}, o);
  o.metric = DistanceMetric::kChamfer34;
  const DistanceTransform c34 = distanceTransform(m, {goal}, o);
  o.connectivity = Connectivity::kFour;
  o.metric = DistanceMetric::kOctile;
  const DistanceTransform man = distanceTransform(m, {goal}, o);
  for (const DistanceTransform* t : {&oct, &c34, &man}) {
    EXPECT_TRUE(t->converged);
    EXPECT_LE(t->passes,
              3);  // an empty grid needs a pass pair or two, plus one that sees no change
  }
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x) {
      const int a = std::max(std::abs(x - goal.x), std::abs(y - goal.y));
      const int b = std::min(std::abs(x - goal.x), std::abs(y - goal.y));
      EXPECT_NEAR(oct.value(x, y), a + (std::sqrt(2.0) - 1.0) * b, 1e-12);
      EXPECT_NEAR(c34.value(x, y), (3.0 * a + b) / 3.0, 1e-12);  // 4b + 3(a - b), in units of 3
      EXPECT_NEAR(man.value(x, y), a + b, 1e-12);
    }
}

TEST(DistanceTransform, AllMetricsMatchGraphDijkstraWithObstacles) {
  int total = 0;
  for (unsigned seed = 1; seed <= 12; ++seed) {
    const Grid<std::uint8_t> m = randomMask(23, 19, 0.28, seed);
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> ux(0, 22), uy(0, 18);
    Cell goal{ux(rng), uy(rng)};
    while (!m[goal]) goal = Cell{ux(rng), uy(rng)};
    for (DistanceMetric metric :
         {DistanceMetric::kOctile, DistanceMetric::kChamfer34, DistanceMetric::kChamfer5711})
      for (Connectivity conn : {Connectivity::kEight, Connectivity::kFour}) {
        if (metric == DistanceMetric::kChamfer5711 && conn == Connectivity::kFour) continue;
        DistanceTransformOptions o;
        o.metric = metric;
        o.connectivity = conn;
        const DistanceTransform dt = distanceTransform(m, {goal}, o);
        ASSERT_TRUE(dt.converged);
        // The moves are symmetric, so the distance from the goal is the distance to it.
        const GraphPath oracle =
            graphDijkstra(oracleGraph(m, metric, conn), static_cast<int>(m.index(goal)));
        int reached = 0;
        for (std::size_t i = 0; i < m.size(); ++i) {
          if (oracle.dist[i] < kInf) {
            ASSERT_NEAR(dt.value[i], oracle.dist[i], 1e-9) << toString(metric) << " seed " << seed;
            ++reached;
            // Steepest descent from every reached cell gets to the goal with that cost.
            const GridPlan p = descendTransform(dt, m, m.info().cellOf(i));
            ASSERT_TRUE(p.found()) << p.summary;
            EXPECT_EQ(p.cells.back(), goal);
            EXPECT_NEAR(p.cost, oracle.dist[i], 1e-9);
            if (metric == DistanceMetric::kOctile) {
              EXPECT_NEAR(p.length, oracle.dist[i], 1e-9);
              EXPECT_EQ(checkPath(m, p.cells, conn), "");
            }
          } else {
            ASSERT_FALSE(dt.value[i] < kInf);
          }
        }
        total += reached;
      }
  }
  EXPECT_GT(total, 2000);  // the sample covers many cells, not only tiny components
}

TEST(DistanceTransform, OctileEqualsGridDijkstraField) {
  const Grid<std::uint8_t> m = randomMask(60, 45, 0.3, 77);
  const Cell goal{30, 22};
  Grid<std::uint8_t> m2 = m;
  m2[goal] = 1;
  GridSearch gs2(m2);
  gs2.potential(goal);
  const DistanceTransform dt = distanceTransform(m2, {goal});
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x) {
      const double a = dt.value(x, y), b = gs2.distance(Cell{x, y});
      if (b < kInf) {
        EXPECT_NEAR(a, b, 1e-9);
      } else {
        EXPECT_FALSE(a < kInf);
      }
    }
}

TEST(DistanceTransform, UnreachableStartIsOnAPlateau) {
  Grid<std::uint8_t> m(12, 8, 0.5, 1);
  for (int y = 0; y < 8; ++y) m(6, y) = 0;  // a wall splits the map
  const GridPlan p = planDistanceTransform(m, {1, 1}, {10, 6});
  EXPECT_EQ(p.status, PlanStatus::kUnreachable);
  EXPECT_TRUE(p.cells.empty());
  EXPECT_NE(p.summary.find("plateau"), std::string::npos);
  EXPECT_EQ(planDistanceTransform(m, {1, 1}, {6, 3}).status, PlanStatus::kInvalidGoal);
  EXPECT_EQ(planDistanceTransform(m, {6, 3}, {1, 1}).status, PlanStatus::kInvalidStart);
  EXPECT_EQ(planDistanceTransform(m, {1, 1}, {-1, 1}).status, PlanStatus::kInvalidGoal);
  const GridPlan ok = planDistanceTransform(m, {1, 1}, {4, 6});
  ASSERT_TRUE(ok.found());
  EXPECT_NEAR(ok.length_m, 0.5 * (2.0 + 3.0 * std::sqrt(2.0)), 1e-12);
}

TEST(DistanceTransform, SerpentineNeedsManyPassesAndPassLimitIsReported) {
  // A serpentine: walls alternately open at the right and left ends.
  Grid<std::uint8_t> m(20, 21, 1.0, 1);
  for (int k = 0; k < 10; ++k) {
    const int y = 2 * k + 1;
    for (int x = 0; x < 20; ++x) m(x, y) = 0;
    m(k % 2 == 0 ? 19 : 0, y) = 1;
  }
  DistanceTransformOptions o;
  const DistanceTransform dt = distanceTransform(m, {Cell{0, 0}}, o);
  EXPECT_TRUE(dt.converged);
  EXPECT_GT(dt.passes, 3);
  GridSearch gs(m);
  const GridPlan ref = gs.dijkstra({0, 20}, {0, 0});
  const GridPlan p = descendTransform(dt, m, {0, 20});
  ASSERT_TRUE(p.found());
  EXPECT_NEAR(p.length, ref.length, 1e-9);
  o.max_passes = 1;
  const DistanceTransform cut = distanceTransform(m, {Cell{0, 0}}, o);
  EXPECT_FALSE(cut.converged);
  EXPECT_EQ(cut.passes, 1);
}

TEST(DistanceTransform, SeveralGoalsGiveTheNearest) {
  Grid<std::uint8_t> m(30, 10, 1.0, 1);
  const DistanceTransform dt = distanceTransform(m, {Cell{2, 5}, Cell{27, 5}, Cell{0, 0}});
  EXPECT_EQ(dt.goals_used, 3u);
  EXPECT_NEAR(dt.value(5, 5), 3.0, 1e-12);
  EXPECT_NEAR(dt.value(24, 5), 3.0, 1e-12);
  EXPECT_NEAR(dt.value(1, 1), std::sqrt(2.0), 1e-12);
}

TEST(DistanceTransform, OptionsValidate) {
  DistanceTransformOptions o;
  o.metric = DistanceMetric::kChamfer5711;
  o.connectivity = Connectivity::kFour;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = DistanceTransformOptions();
  o.max_passes = 0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  EXPECT_EQ(distanceMetricFromString("chamfer34"), DistanceMetric::kChamfer34);
  EXPECT_THROW(distanceMetricFromString("euclid"), std::invalid_argument);
}

}  // namespace
