// Path extraction: the interpolated-gradient follower, the discrete descent, stall detection,
// the valid-descent fraction against a brute-force count, path metrics, and the measurement
// that picks the log storage (linear storages lose the far field).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "harmonic_test_maps.hpp"
#include "harmonic_nav/core/harmonic/descent.hpp"
#include "harmonic_nav/core/harmonic/solver.hpp"

using namespace harmonic_nav;
using namespace harmonic_nav::harmonic;

namespace {

using harmonic_nav_test::corridor;

}  // namespace

// On a cone field log u = -|p - goal| in open space the follower goes straight to the goal.
TEST(HarmonicDescent, FollowerIsStraightOnAConeField) {
  Grid<double> lu(60, 50, 1.0, 0.0);
  const Cell goal{45, 30};
  for (int y = 0; y < 50; ++y)
    for (int x = 0; x < 60; ++x) lu(x, y) = -std::hypot(x - goal.x, y - goal.y);
  const Point2 start{5.5, 8.5};
  const DescentResult d = followGradient(lu, goal, start);
  ASSERT_TRUE(d.reached()) << d.summary();
  EXPECT_EQ(d.fallback_steps, 0);
  const double straight = std::hypot(goal.x + 0.5 - start.x, goal.y + 0.5 - start.y);
  EXPECT_LT(d.length, straight * 1.03);
  EXPECT_GE(d.length, straight * 0.97);
  // every step strictly raised the interpolated log u (monotone path)
  for (std::size_t i = 1; i + 1 < d.points.size(); ++i)
    EXPECT_GT(detail::interpolate(lu, d.points[i].x, d.points[i].y),
              detail::interpolate(lu, d.points[i - 1].x, d.points[i - 1].y));
}

// A planted local maximum: the follower without fallback reports a stall (never loops), the
// discrete descent stalls too, and with the fallback it still cannot pass a cell without a
// better neighbour.
TEST(HarmonicDescent, StallsAreDetectedAndReported) {
  Grid<double> lu(40, 40, 1.0, 0.0);
  const Cell goal{35, 20};
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 40; ++x) {
      const double to_goal = -std::hypot(x - goal.x, y - goal.y);
      const double bump = 40.0 * std::exp(-(std::pow(x - 10, 2) + std::pow(y - 20, 2)) / 8.0);
      lu(x, y) = to_goal + bump;  // a hill (a false maximum of u) at (10, 20)
    }
  for (double& v : lu) v = std::min(v, 0.0);
  lu(goal.x, goal.y) = 0.0;
  DescentOptions o;
  o.discrete_fallback = false;
  o.max_steps = 100000;
  const DescentResult d = followGradient(lu, goal, Point2{8.5, 18.5}, o);
  EXPECT_FALSE(d.reached());
  EXPECT_TRUE(d.status == DescentStatus::kStalled || d.status == DescentStatus::kOscillating)
      << d.summary();
  EXPECT_LT(d.steps, 1000);
  const DescentResult dd = descendDiscrete(lu, goal, Cell{8, 18});
  EXPECT_EQ(dd.status, DescentStatus::kStalled);
  const DescentResult df = followGradient(lu, goal, Point2{8.5, 18.5});  // fallback on
  EXPECT_EQ(df.status, DescentStatus::kStalled);
  EXPECT_EQ(followGradient(lu, goal, Point2{-3.0, 2.0}).status, DescentStatus::kInvalidStart);
}

// The discrete fraction against brute force: walk best-neighbour descent from every cell
// with a plain loop and count arrivals.
TEST(HarmonicDescent, DiscreteFractionMatchesBruteForce) {
  Grid<std::uint8_t> cls(30, 24, 1.0, 0);
  for (int y = 4; y < 20; ++y) cls(15, y) = 1;
  Grid<double> lu(cls.info(), kNegInf);
  const Cell goal{25, 12};
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 30; ++x)
      if (!cls(x, y)) lu(x, y) = -std::hypot(x - goal.x, y - goal.y);  // ignores the wall
  std::size_t brute = 0, tested = 0;
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 30; ++x) {
      if (cls(x, y) || (x == goal.x && y == goal.y)) continue;
      ++tested;
      Cell c{x, y};
      for (int guard = 0; guard < 10000; ++guard) {
        if (c == goal) {
          ++brute;
          break;
        }
        double best = lu[c];
        Cell nb = c;
        for (int k = 0; k < 8; ++k) {
          const int nx = c.x + kNeighbourDx[k], ny = c.y + kNeighbourDy[k];
          if (!cls.inBounds(nx, ny) || cls(nx, ny)) continue;
          if (kNeighbourDx[k] && kNeighbourDy[k] &&
              (cls(c.x + kNeighbourDx[k], c.y) || cls(c.x, c.y + kNeighbourDy[k])))
            continue;
          if (lu(nx, ny) > best) {
            best = lu(nx, ny);
            nb = Cell{nx, ny};
          }
        }
        if (nb == c) break;
        c = nb;
      }
    }
  const ValidDescentResult vd = validDescent(lu, cls, goal);
  EXPECT_EQ(vd.cells_tested, tested);
  EXPECT_EQ(vd.discrete_reached, brute);
  EXPECT_LT(vd.discreteFraction(), 1.0);  // cells behind the wall are trapped by this field
  // the harmonic field of the same map has no trap
  HarmonicSolver s(cls, goal);
  ASSERT_TRUE(s.solve().converged());
  const ValidDescentResult hv = validDescent(s.logField(), cls, goal);
  EXPECT_EQ(hv.fraction(), 1.0) << hv.summary();
  EXPECT_EQ(hv.discreteFraction(), 1.0);
}

TEST(HarmonicDescent, PathMetrics) {
  const std::vector<Point2> pts = {{0, 0}, {3, 0}, {3, 4}};
  Grid<float> clear(5, 5, 0.1, 2.0f);
  clear(3, 4) = 0.5f;
  const PathMetrics m = pathMetrics(pts, 0.1, &clear);
  EXPECT_NEAR(m.length_m, 0.7, 1e-12);
  EXPECT_NEAR(m.total_turning_rad, M_PI / 2, 1e-12);
  EXPECT_FLOAT_EQ(m.min_clearance_m, 0.5);
  EXPECT_NEAR(m.mean_clearance_m, 1.5, 1e-6);
}

// The measurement behind the log storage: a 700-cell strip whose exact u falls to e^-920.
// Linear goal-high storage underflows to exactly 0 beyond about 565 cells; the textbook form
// (w = 1 - u) rounds to 1 beyond about 28 cells; both leave cells from which no descent
// starts. Log storage leads home from every cell.
TEST(HarmonicDescent, LogStorageKeepsTheFarFieldLinearStoragesLoseIt) {
  const Grid<std::uint8_t> g = corridor(700);
  const Cell goal{1, 1};
  double fraction[3];
  int i = 0;
  for (Representation rep :
       {Representation::kLog, Representation::kLinear, Representation::kLinearGoalLow}) {
    SolverOptions o;
    o.method = Method::kAdi;
    o.representation = rep;
    o.stop_rule = StopRule::kResidual;
    o.residual_tolerance = rep == Representation::kLog ? 1e-10 : 1e-300;
    o.initial_guess = InitialGuess::kCold;
    o.max_iterations = 50;
    HarmonicSolver s(g, goal, o);
    s.solve();
    const ValidDescentResult vd = validDescent(s.logField(), g, goal);
    fraction[i++] = vd.fraction();
  }
  EXPECT_EQ(fraction[0], 1.0);
  EXPECT_LT(fraction[1], 0.85);
  EXPECT_GT(fraction[1], 0.7);
  EXPECT_LT(fraction[2], 0.06);
}

// The central-difference option: continuous direction across cell-centre lines, so far less
// turning than the bilinear interpolant's gradient on the same harmonic field, and still home
// from every cell.
TEST(HarmonicDescent, CentralGradientOptionTurnsLess) {
  Grid<std::uint8_t> g(70, 50, 1.0, 0);
  for (int y = 0; y < 35; ++y) g(30, y) = g(31, y) = 1;
  for (int y = 15; y < 50; ++y) g(50, y) = 1;
  const Cell goal{62, 10};
  HarmonicSolver s(g, goal);
  ASSERT_TRUE(s.solve().converged());
  const Grid<double> lu = s.logField();
  DescentOptions bil, cen;
  cen.central_gradient = true;
  double turn_b = 0.0, turn_c = 0.0;
  for (const Point2 st : {Point2{5.5, 5.5}, Point2{10.5, 40.5}, Point2{40.5, 45.5}}) {
    const DescentResult db = followGradient(lu, goal, st, bil);
    const DescentResult dc = followGradient(lu, goal, st, cen);
    ASSERT_TRUE(db.reached() && dc.reached());
    turn_b += pathMetrics(db.points, 1.0).total_turning_rad;
    turn_c += pathMetrics(dc.points, 1.0).total_turning_rad;
  }
  EXPECT_LT(turn_c, 0.6 * turn_b) << "central " << turn_c << " bilinear " << turn_b;
  ValidDescentOptions vo;
  vo.descent = cen;
  EXPECT_EQ(validDescent(lu, g, goal, vo).fraction(), 1.0);
}
