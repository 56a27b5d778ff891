// Quadtree of the free space with the seed's variable kernel (Eq. 3): with 1x1 leaves it is
// the 5-point stencil (same field as the grid solver); with large leaves it has far fewer
// unknowns and gives paths of the same quality; as an initial guess it saves grid iterations.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "harmonic_nav/core/harmonic/descent.hpp"
#include "harmonic_nav/core/harmonic/quadtree.hpp"
#include "harmonic_nav/core/harmonic/solver.hpp"
#include "harmonic_test_maps.hpp"

using namespace harmonic_nav;
using namespace harmonic_nav::harmonic;

namespace {

using harmonic_nav_test::office;

}  // namespace

TEST(HarmonicQuadtree, UnitLeavesReproduceTheFivePointStencil) {
  Grid<std::uint8_t> g(40, 30, 1.0, 0);
  std::mt19937 rng(5);
  std::bernoulli_distribution b(0.2);
  for (auto& c : g) c = b(rng);
  const Cell goal{20, 15};
  g[goal] = 0;
  QuadtreeOptions qo;
  qo.max_level = 0;
  qo.residual_tolerance = 1e-12;
  QuadtreeField qt(g, goal, qo);
  const QuadtreeResult qr = qt.solve();
  ASSERT_EQ(qr.status, QuadtreeStatus::kConverged) << qr.summary();
  SolverOptions so;
  so.stop_rule = StopRule::kResidual;
  so.residual_tolerance = 1e-12;
  HarmonicSolver s(g, goal, so);
  ASSERT_TRUE(s.solve().converged());
  const Grid<double> a = qt.toGrid(), ref = s.logField();
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (ref[i] == kNegInf) {
      EXPECT_EQ(a[i], kNegInf);
      continue;
    }
    EXPECT_NEAR(a[i], ref[i], 1e-8);
  }
}

TEST(HarmonicQuadtree, FewerUnknownsEqualPathQuality) {
  const Grid<std::uint8_t> g = office();
  const Cell goal{110, 80}, start{12, 10};
  QuadtreeOptions qo;
  qo.max_level = 4;
  qo.residual_tolerance = 1e-9;
  QuadtreeField qt(g, goal, qo);
  const QuadtreeResult qr = qt.solve();
  ASSERT_EQ(qr.status, QuadtreeStatus::kConverged) << qr.summary();
  EXPECT_GT(qr.reduction(), 4.0) << qr.summary();
  const Grid<double> qf = qt.toGrid();

  SolverOptions so;
  so.residual_tolerance = 1e-9;
  HarmonicSolver s(g, goal, so);
  ASSERT_TRUE(s.solve().converged());
  const Grid<double> gf = s.logField();

  const DescentResult pq = followGradient(qf, goal, Point2{start.x + 0.5, start.y + 0.5});
  const DescentResult pg = followGradient(gf, goal, Point2{start.x + 0.5, start.y + 0.5});
  ASSERT_TRUE(pq.reached()) << pq.summary();
  ASSERT_TRUE(pg.reached()) << pg.summary();
  EXPECT_LT(std::abs(pq.length - pg.length), 0.08 * pg.length)
      << "quadtree " << pq.length << " grid " << pg.length;
  const Grid<float> clear = chamferClearance(g);
  auto minClear = [&](const DescentResult& d) {
    double m = 1e9;
    for (const Point2& p : d.points) m = std::min<double>(m, clear(int(p.x), int(p.y)));
    return m;
  };
  EXPECT_GE(minClear(pq), 0.6 * minClear(pg));
  // The quadtree field interpolated back to the grid is not certified: inside large leaves the
  // inverse-distance interpolation has flat spots (measured: the follower reaches the goal from
  // 91.9% of the cells). Refined on the grid from it as a guess, the field is certified and
  // leads home from every cell.
  const ValidDescentResult vd = validDescent(qf, g, goal);
  EXPECT_GT(vd.fraction(), 0.85) << vd.summary();
  HarmonicSolver refined(g, goal, so);
  refined.setLogField(qf);
  const SolveResult rr = refined.solve();
  ASSERT_TRUE(rr.converged()) << rr.summary();
  EXPECT_EQ(validDescent(refined.logField(), g, goal).fraction(), 1.0);
}

TEST(HarmonicQuadtree, AsInitialGuessSavesGridIterations) {
  const Grid<std::uint8_t> g = office();
  const Cell goal{110, 80};
  QuadtreeOptions qo;
  qo.max_level = 4;
  QuadtreeField qt(g, goal, qo);
  ASSERT_EQ(qt.solve().status, QuadtreeStatus::kConverged);
  SolverOptions so;
  // SOR (scaled storage: the iterations of log storage), where the guess pays; with the W-cycle
  // multigrid default it does not (measured: 33 cycles from this guess, 29 cold).
  so.method = Method::kSor;
  so.stop_rule = StopRule::kResidual;
  so.residual_tolerance = 1e-8;
  so.initial_guess = InitialGuess::kCold;
  so.check_every = 2;
  HarmonicSolver cold(g, goal, so);
  const SolveResult rc = cold.solve();
  HarmonicSolver warm(g, goal, so);
  warm.setLogField(qt.toGrid());
  const SolveResult rw = warm.solve();
  ASSERT_TRUE(rc.converged());
  ASSERT_TRUE(rw.converged());
  EXPECT_LT(rw.iterations, rc.iterations)
      << "quadtree guess " << rw.iterations << " cold " << rc.iterations;
  QuadtreeOptions bad;
  bad.max_level = 13;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}
