// navigation/apf_planner.hpp: the repulsion grid against Khatib's formula on the EDT distance,
// the scaling of the defaults with the cell size (the same path in cells), a U trap on a grid
// where plain APF stops inside and the vortex escape gets out, and every path point free.
#include <gtest/gtest.h>

#include <cmath>

#include "harmonic_nav/core/cspace.hpp"
#include "harmonic_nav/core/navigation/apf_planner.hpp"

using namespace harmonic_nav;
namespace hf = harmonic_nav::fields;
namespace hs = harmonic_nav::steering;
namespace nav = harmonic_nav::navigation;

namespace {

// A 6 x 4 m room (5 cm cells) with border walls and, when `trap`, a U open toward the west
// around x 3.0-3.6, y 1.2-2.8.
OccupancyGrid room(bool trap, double resolution = 0.05) {
  const int W = static_cast<int>(std::lround(6.0 / resolution)),
            H = static_cast<int>(std::lround(4.0 / resolution));
  OccupancyGrid g(W, H, resolution, 0);
  auto block = [&](double x0, double y0, double x1, double y1) {
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const double cx = (x + 0.5) * resolution, cy = (y + 0.5) * resolution;
        if (cx >= x0 && cx < x1 && cy >= y0 && cy < y1) g(x, y) = 100;
      }
  };
  block(0, 0, 6, 0.1);
  block(0, 3.9, 6, 4);
  block(0, 0, 0.1, 4);
  block(5.9, 0, 6, 4);
  if (trap) {
    block(3.4, 1.2, 3.6, 2.8);  // back of the U (east)
    block(2.4, 1.2, 3.6, 1.4);  // lower arm
    block(2.4, 2.6, 3.6, 2.8);  // upper arm
  }
  return g;
}

bool allFree(const CSpace& cs, const std::vector<hf::Vec2>& path) {
  for (const hf::Vec2& p : path) {
    Cell c;
    if (!cs.cls.info().worldToCell(p.x(), p.y(), c) || !cs.isFree(c)) return false;
  }
  return true;
}

}  // namespace

TEST(ApfPlanner, RepulsionGridIsKhatibOnTheDistanceToTheGrownObstacles) {
  const CSpace cs = buildCSpace(room(true));
  nav::ApfPlanOptions o;
  const hf::Vec2 goal(4.5, 2.0);
  const Grid<double> rep = nav::apfRepulsionGrid(cs, goal, o);
  o.gnron = true;
  const Grid<double> repg = nav::apfRepulsionGrid(cs, goal, o);
  int inside = 0, linear = 0;
  for (int y = 0; y < rep.height(); ++y)
    for (int x = 0; x < rep.width(); ++x) {
      const double rho = cs.clearance(x, y) - cs.grow_radius;
      double expect = 0.0;
      if (rho < o.rho0 && rho >= o.min_distance) {
        expect = 0.5 * o.zeta * std::pow(1.0 / rho - 1.0 / o.rho0, 2);
        ++inside;
      } else if (rho < o.min_distance) {
        // linear continuation: value and slope of the formula at min_distance
        const double m = o.min_distance, a = 1.0 / m - 1.0 / o.rho0;
        expect = 0.5 * o.zeta * a * a - o.zeta * a / (m * m) * (rho - m);
        ++linear;
      }
      ASSERT_NEAR(rep(x, y), expect, 1e-9 * (1 + expect)) << x << "," << y;
      const Pose2D c = rep.info().cellCentre(Cell{x, y});
      const double d2 = (c.x - goal.x()) * (c.x - goal.x()) + (c.y - goal.y()) * (c.y - goal.y());
      ASSERT_NEAR(repg(x, y), expect * d2, 1e-9 * (1 + expect * d2));
    }
  EXPECT_GT(inside, 1000);
  EXPECT_GT(linear, 100);
}

TEST(ApfPlanner, DefaultsScaledWithTheCellSizeGiveTheSamePathInCells) {
  // The same room at 5 cm and at 1 m cells (robot radius scaled too): the field differs by the
  // constant factor s^2, so the unit-step descent visits the same points in cells.
  const double r0 = 0.05, r1 = 1.0, s = r1 / r0;
  CSpaceOptions c0, c1;
  c0.robot_radius = 0.2;
  c1.robot_radius = 0.2 * s;
  c1.inflation_radius = c0.inflation_radius * s;
  const CSpace cs0 = buildCSpace(room(false, r0), c0);
  OccupancyGrid big = room(false, r0);
  GridInfo bi = big.info();
  bi.resolution = r1;
  const CSpace cs1 =
      buildCSpace(OccupancyGrid(bi, std::vector<std::int8_t>(big.begin(), big.end())), c1);
  const hf::Vec2 start0(0.6, 0.6), goal0(5.2, 3.1);
  nav::ApfPlanOptions o0 = nav::apfDefaultsForResolution(r0),
                      o1 = nav::apfDefaultsForResolution(r1);
  o0.gnron = o1.gnron = true;
  EXPECT_DOUBLE_EQ(o1.rho0, o0.rho0 * s);
  EXPECT_DOUBLE_EQ(o1.zeta, o0.zeta * s * s * s * s);
  const nav::ApfPlanResult p0 = nav::planApf(cs0, start0, goal0, o0);
  const nav::ApfPlanResult p1 = nav::planApf(cs1, start0 * s, goal0 * s, o1);
  ASSERT_TRUE(p0.reached()) << p0.summary();
  ASSERT_TRUE(p1.reached()) << p1.summary();
  ASSERT_EQ(p0.nav.path.size(), p1.nav.path.size());
  for (std::size_t i = 0; i < p0.nav.path.size(); ++i)
    ASSERT_LT((p0.nav.path[i] * s - p1.nav.path[i]).norm(), 1e-6 * s) << i;
  EXPECT_TRUE(allFree(cs0, p0.nav.path));
}

TEST(ApfPlanner, UTrapStopsPlainApfAndTheVortexEscapes) {
  const CSpace cs = buildCSpace(room(true));
  const hf::Vec2 start(1.0, 2.0), goal(4.5, 2.0);  // the U between them, open toward the start
  nav::ApfPlanOptions o;
  o.gnron = true;
  const nav::ApfPlanResult plain = nav::planApf(cs, start, goal, o);
  EXPECT_EQ(plain.nav.status, hs::NavigationStatus::kStuck) << plain.summary();
  ASSERT_FALSE(plain.nav.minima.empty());
  const hf::Vec2 m = plain.nav.minima.front();
  EXPECT_GT(m.x(), 1.8);  // inside the mouth of the U
  EXPECT_LT(m.x(), 3.4);
  EXPECT_NEAR(m.y(), 2.0, 0.5);
  o.escape.escape = hs::Escape::kVortex;
  const nav::ApfPlanResult vortex = nav::planApf(cs, start, goal, o);
  ASSERT_TRUE(vortex.reached()) << vortex.summary();
  EXPECT_GE(vortex.nav.escapes, 1);
  EXPECT_TRUE(allFree(cs, vortex.nav.path));
  EXPECT_LE((vortex.nav.path.back() - goal).norm(), 2 * 0.05 + 1e-9);
}

TEST(ApfPlanner, OptionsAreValidatedByName) {
  nav::ApfPlanOptions o;
  o.rho0 = -1;
  try {
    o.validate(0.05);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rho0"), std::string::npos);
  }
  o = nav::ApfPlanOptions();
  o.escape.rollout.max_steps = 0;
  EXPECT_THROW(o.validate(0.05), std::invalid_argument);
  o = nav::ApfPlanOptions();
  EXPECT_NO_THROW(o.validate(0.05));
  EXPECT_DOUBLE_EQ(o.resolved(0.05).escape.rollout.step, 0.025);
  EXPECT_DOUBLE_EQ(o.resolved(0.05).escape.rollout.goal_tolerance, 0.1);
}
