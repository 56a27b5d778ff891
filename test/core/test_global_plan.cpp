// navigation::GlobalPlanner on lse_arena: the four methods find paths from the same start to the
// same goal; Dijkstra's and A*'s lengths agree (both optimal) and the transforms are no shorter;
// every path is a valid chain of free cells; a goal in an obstacle is refused without tolerance
// and replaced by a free cell within the tolerance with it.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "harmonic_nav/core/map_io.hpp"
#include "harmonic_nav/core/navigation/global_plan.hpp"

using namespace harmonic_nav;
using navigation::GlobalMethod;
using navigation::GlobalPlanner;
using navigation::GlobalPlannerOptions;

namespace {
CSpace arenaCSpace() {
  const OccupancyGrid g = loadMap(std::string(HARMONIC_NAV_SOURCE_DIR) + "/maps/lse_arena/lse_arena.yaml").grid;
  CSpaceOptions o;
  o.robot_radius = 0.15;
  return buildCSpace(g, o);
}
}  // namespace

TEST(GlobalPlanner, MethodsAgreeOnOptimalLengthAndGiveValidPaths) {
  const CSpace cs = arenaCSpace();
  const Grid<std::uint8_t> mask = planning::maskFromCSpace(cs);
  const Pose2D start{0.5, 0.5, 0.0}, goal{0.31, 2.41, 1.0};
  double lengths[4] = {0, 0, 0, 0};
  const GlobalMethod methods[4] = {GlobalMethod::kDijkstra, GlobalMethod::kAStar, GlobalMethod::kDistanceTransform,
                                   GlobalMethod::kPathTransform};
  for (int i = 0; i < 4; ++i) {
    GlobalPlannerOptions o;
    o.method = methods[i];
    GlobalPlanner gp(cs, o);
    const navigation::GlobalPlanResult r = gp.plan(start, goal);
    ASSERT_TRUE(r.found()) << toString(methods[i]) << ": " << r.summary();
    EXPECT_EQ(planning::checkPath(mask, r.plan.cells, planning::Connectivity::kEight), "") << toString(methods[i]);
    ASSERT_EQ(r.poses.size(), r.plan.cells.size());
    EXPECT_NEAR(r.poses.front().x, 0.525, 1e-9);
    EXPECT_NEAR(r.poses.back().x, 0.325, 1e-9);
    EXPECT_NEAR(r.poses.back().y, 2.425, 1e-9);
    EXPECT_DOUBLE_EQ(r.poses.back().yaw, 1.0);
    double len = 0.0;
    for (std::size_t k = 1; k < r.poses.size(); ++k)
      len += std::hypot(r.poses[k].x - r.poses[k - 1].x, r.poses[k].y - r.poses[k - 1].y);
    lengths[i] = len;
  }
  EXPECT_NEAR(lengths[0], lengths[1], 1e-9);
  EXPECT_GE(lengths[2], lengths[0] - 1e-9);
  EXPECT_GE(lengths[3], lengths[0] - 1e-9);
  // The path has to go around the west wall (y = 1.5, x < 0.8): longer than the straight line.
  EXPECT_GT(lengths[0], std::hypot(0.2, 1.91) + 0.2);
}

TEST(GlobalPlanner, GoalToleranceReplacesABlockedGoal) {
  const CSpace cs = arenaCSpace();
  GlobalPlanner gp(cs);
  const Pose2D start{0.5, 0.5, 0.0}, in_wall{0.02, 1.0, 0.0};
  EXPECT_FALSE(gp.plan(start, in_wall, 0.0).found());
  const navigation::GlobalPlanResult r = gp.plan(start, in_wall, 0.3);
  ASSERT_TRUE(r.found()) << r.summary();
  const Pose2D end = r.poses.back();
  EXPECT_LE(std::hypot(end.x - in_wall.x, end.y - in_wall.y), 0.3 + 1e-9);
  EXPECT_TRUE(cs.isFree(r.plan.goal_used));
  EXPECT_FALSE(gp.plan(start, Pose2D{9.0, 9.0, 0.0}).found());
  GlobalPlannerOptions bad;
  bad.default_tolerance = -1.0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

TEST(GlobalPlanner, PotentialIsTheCostToTheGoalAndAMaskBlocks) {
  const CSpace cs = arenaCSpace();
  GlobalPlanner gp(cs);
  const Pose2D start{0.5, 0.5, 0.0}, goal{0.31, 2.41, 1.0};
  const navigation::GlobalPlanResult r = gp.plan(start, goal);
  ASSERT_TRUE(r.found()) << r.summary();
  const Grid<double> pot = gp.potential(r.plan.goal_used);
  // navfn's potential: 0 at the goal, the optimal path's cost at the start (Dijkstra from the
  // start gives the same cost, the moves being symmetric), infinite in obstacles.
  EXPECT_DOUBLE_EQ(pot[r.plan.goal_used], 0.0);
  EXPECT_NEAR(pot[r.plan.cells.front()], r.plan.cost, 1e-9);
  std::size_t finite = 0;
  for (std::size_t i = 0; i < pot.size(); ++i) {
    if (!cs.isFree(cs.cls.info().cellOf(i))) {
      EXPECT_FALSE(std::isfinite(pot[i]));
    }
    finite += std::isfinite(pot[i]);
  }
  EXPECT_GT(finite, 1000u);
  // A mask that closes the passage east of the west wall's end (x 0.85 .. 1.35 at y 1.45):
  // no path, and the potential no longer reaches the start.
  Grid<std::uint8_t> mask = planning::maskFromCSpace(cs);
  for (int y = 26; y <= 32; ++y)
    for (int x = 0; x < mask.width(); ++x) mask(x, y) = 0;
  gp.setMask(mask);
  EXPECT_FALSE(gp.plan(start, goal).found());
  EXPECT_FALSE(std::isfinite(gp.potential(r.plan.goal_used)[r.plan.cells.front()]));
  gp.setMask(planning::maskFromCSpace(cs));
  EXPECT_TRUE(gp.plan(start, goal).found());
  EXPECT_THROW(gp.setMask(Grid<std::uint8_t>(GridInfo{3, 3, 0.05, {}}, 1)), std::invalid_argument);
}
