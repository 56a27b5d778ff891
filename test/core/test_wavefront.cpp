// Wavefront numbering: closed forms on an empty grid (Manhattan for 4-connectivity, Chebyshev
// for 8), a unit-weight graph Dijkstra over the same moves on random grids, and the descent
// (one number lower per move, fewest moves, ends at the goal; unreachable reported).
#include "harmonic_nav/core/planning/wavefront.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "harmonic_nav/core/planning/dijkstra.hpp"

using namespace harmonic_nav;
using namespace harmonic_nav::planning;

namespace {

TEST(Wavefront, ClosedFormsOnEmptyGrid) {
  Grid<std::uint8_t> m(19, 13, 1.0, 1);
  const Cell g{4, 9};
  WavefrontOptions o;
  const Wavefront w8 = computeWavefront(m, g, o);
  o.connectivity = Connectivity::kFour;
  const Wavefront w4 = computeWavefront(m, g, o);
  EXPECT_EQ(w8.numbered, m.size());
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x) {
      const int dx = std::abs(x - g.x), dy = std::abs(y - g.y);
      EXPECT_EQ(w8.number(x, y), std::max(dx, dy));
      EXPECT_EQ(w4.number(x, y), dx + dy);
    }
}

TEST(Wavefront, MatchesUnitWeightGraphDijkstra) {
  for (unsigned seed = 1; seed <= 15; ++seed) {
    std::mt19937 rng(seed);
    std::bernoulli_distribution b(0.3);
    Grid<std::uint8_t> m(30, 22, 0.1, 1);
    for (auto& v : m) v = b(rng) ? 0 : 1;
    const Cell goal{15, 11};
    m[goal] = 1;
    for (Connectivity conn : {Connectivity::kFour, Connectivity::kEight}) {
      WeightedGraph gr(static_cast<int>(m.size()));
      for (int y = 0; y < m.height(); ++y)
        for (int x = 0; x < m.width(); ++x)
          for (int j = 0; j < 8; ++j) {
            const Cell a{x, y}, n{x + kNeighbourDx[j], y + kNeighbourDy[j]};
            if (moveAllowed(m, a, n, conn))
              gr.addEdge(static_cast<int>(m.index(a)), static_cast<int>(m.index(n)), 1.0, false);
          }
      const GraphPath oracle = graphDijkstra(gr, static_cast<int>(m.index(goal)));
      WavefrontOptions o;
      o.connectivity = conn;
      const Wavefront wf = computeWavefront(m, goal, o);
      for (std::size_t i = 0; i < m.size(); ++i) {
        if (oracle.dist[i] < std::numeric_limits<double>::infinity()) {
          ASSERT_EQ(wf.number[i], static_cast<int>(oracle.dist[i]));
          const GridPlan p = descendWavefront(wf, m, m.info().cellOf(i));
          ASSERT_TRUE(p.found()) << p.summary;
          EXPECT_EQ(p.cells.size(), static_cast<std::size_t>(wf.number[i]) + 1);
          EXPECT_EQ(p.cells.back(), goal);
          EXPECT_EQ(checkPath(m, p.cells, conn), "");
          EXPECT_NEAR(p.length_m, pathLength(p.cells) * 0.1, 1e-12);
        } else {
          ASSERT_EQ(wf.number[i], wavefront::kUnreached);
        }
      }
    }
  }
}

TEST(Wavefront, StatusValues) {
  Grid<std::uint8_t> m(10, 6, 1.0, 1);
  for (int y = 0; y < 6; ++y) m(4, y) = 0;
  EXPECT_EQ(planWavefront(m, {0, 0}, {9, 5}).status, PlanStatus::kUnreachable);
  EXPECT_EQ(planWavefront(m, {0, 0}, {4, 5}).status, PlanStatus::kInvalidGoal);
  EXPECT_EQ(planWavefront(m, {4, 0}, {0, 5}).status, PlanStatus::kInvalidStart);
  EXPECT_EQ(planWavefront(m, {0, 0}, {20, 5}).status, PlanStatus::kInvalidGoal);
  const GridPlan p = planWavefront(m, {0, 0}, {3, 5});
  ASSERT_TRUE(p.found());
  EXPECT_EQ(p.cost, 5.0);  // 8-connected: max(3, 5) moves
}

}  // namespace
