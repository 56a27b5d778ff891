// navigation::GlobalPlanner on lse_arena: the six methods find paths from the same start to the
// same goal; Dijkstra's and A*'s lengths agree (both optimal) and the others are no shorter;
// every path is a valid chain of free cells; a goal in an obstacle is refused without tolerance
// and replaced by a free cell within the tolerance with it.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "harmonic_nav/core/map_io.hpp"
#include "harmonic_nav/core/navigation/global_plan.hpp"
#include "harmonic_nav/core/planning/distance_transform.hpp"
#include "harmonic_nav/core/planning/path_transform.hpp"
#include "harmonic_nav/core/planning/voronoi.hpp"
#include "harmonic_nav/core/planning/wavefront.hpp"

using namespace harmonic_nav;
using navigation::GlobalMethod;
using navigation::GlobalPlanner;
using navigation::GlobalPlannerOptions;

namespace {
CSpace arenaCSpace() {
  const OccupancyGrid g =
      loadMap(std::string(HARMONIC_NAV_SOURCE_DIR) + "/maps/lse_arena/lse_arena.yaml").grid;
  CSpaceOptions o;
  o.robot_radius = 0.15;
  return buildCSpace(g, o);
}
}  // namespace

TEST(GlobalPlanner, MethodsAgreeOnOptimalLengthAndGiveValidPaths) {
  const CSpace cs = arenaCSpace();
  const Grid<std::uint8_t> mask = planning::maskFromCSpace(cs);
  const Pose2D start{0.5, 0.5, 0.0}, goal{0.31, 2.41, 1.0};
  constexpr int kMethods = 6;
  double lengths[kMethods] = {};
  const GlobalMethod methods[kMethods] = {
      GlobalMethod::kDijkstra,      GlobalMethod::kAStar,     GlobalMethod::kDistanceTransform,
      GlobalMethod::kPathTransform, GlobalMethod::kWavefront, GlobalMethod::kVoronoi};
  for (int i = 0; i < kMethods; ++i) {
    GlobalPlannerOptions o;
    o.method = methods[i];
    GlobalPlanner gp(cs, o);
    const navigation::GlobalPlanResult r = gp.plan(start, goal);
    ASSERT_TRUE(r.found()) << toString(methods[i]) << ": " << r.summary();
    EXPECT_EQ(planning::checkPath(mask, r.plan.cells, planning::Connectivity::kEight), "")
        << toString(methods[i]);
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
  for (int i = 2; i < kMethods; ++i)
    EXPECT_GE(lengths[i], lengths[0] - 1e-9) << toString(methods[i]);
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

TEST(GlobalPlanner, EachMethodIsTheSameAsItsPlannerCalledDirectly) {
  // The dispatcher adds the start/goal rule and nothing else: with a free start and goal, each
  // method's path is the one its planner (planning/) gives on the same mask.
  const CSpace cs = arenaCSpace();
  const Grid<std::uint8_t> mask = planning::maskFromCSpace(cs);
  const Pose2D start{0.5, 0.5, 0.0}, goal{2.3, 2.4, 0.0};
  Cell s, g;
  ASSERT_TRUE(cs.cls.info().worldToCell(start.x, start.y, s));
  ASSERT_TRUE(cs.cls.info().worldToCell(goal.x, goal.y, g));
  ASSERT_TRUE(cs.isFree(s) && cs.isFree(g));
  auto cells = [&](GlobalMethod m) {
    GlobalPlannerOptions o;
    o.method = m;
    GlobalPlanner gp(cs, o);
    const navigation::GlobalPlanResult r = gp.plan(start, goal, 0.0, true);
    EXPECT_TRUE(r.found()) << toString(m) << ": " << r.summary();
    EXPECT_EQ(r.field.width(), mask.width()) << toString(m) << ": the field was asked for";
    return r.plan.cells;
  };
  planning::GridSearch gs(mask);
  EXPECT_EQ(cells(GlobalMethod::kDijkstra), gs.dijkstra(s, g).cells);
  EXPECT_EQ(cells(GlobalMethod::kAStar), gs.astar(s, g).cells);
  EXPECT_EQ(cells(GlobalMethod::kDistanceTransform),
            planning::planDistanceTransform(mask, s, g).cells);
  EXPECT_EQ(cells(GlobalMethod::kPathTransform), planning::planPathTransform(cs, mask, s, g).cells);
  EXPECT_EQ(cells(GlobalMethod::kWavefront), planning::planWavefront(mask, s, g).cells);
  EXPECT_EQ(cells(GlobalMethod::kVoronoi),
            planning::planVoronoi(planning::buildVoronoiRoadmap(mask), mask, s, g).cells);
}

TEST(GlobalPlanner, StartInTheMarginIsClearedOrRefusedAsAsked) {
  const CSpace cs = arenaCSpace();
  // A cell in the margin: blocked in the C-space, free on the map (its own clearance > 0),
  // next to a free cell.
  Cell margin{-1, -1};
  for (int y = 1; y + 1 < cs.cls.height() && margin.x < 0; ++y)
    for (int x = 1; x + 1 < cs.cls.width(); ++x)
      if (cs.cls(x, y) == cspace::kObstacle && cs.clearance(x, y) > 0.0f && cs.isFree(x + 1, y)) {
        margin = Cell{x, y};
        break;
      }
  ASSERT_GE(margin.x, 0) << "lse_arena's C-space has no margin cell";
  const Pose2D start = cs.cls.info().cellCentre(margin), goal{2.3, 2.4, 0.0};
  for (GlobalMethod m :
       {GlobalMethod::kDijkstra, GlobalMethod::kDistanceTransform, GlobalMethod::kWavefront}) {
    GlobalPlannerOptions o;
    o.method = m;
    const navigation::GlobalPlanResult cleared = GlobalPlanner(cs, o).plan(start, goal);
    ASSERT_TRUE(cleared.found()) << toString(m) << ": " << cleared.summary();
    EXPECT_EQ(cleared.plan.cells.front(), margin)
        << toString(m) << ": the path starts where the robot is";
    o.clear_start = false;
    EXPECT_EQ(GlobalPlanner(cs, o).plan(start, goal).plan.status,
              planning::PlanStatus::kInvalidStart)
        << toString(m);
  }
}

TEST(GlobalPlanner, GradedCostsKeepTheDijkstraPathFartherFromWalls) {
  const CSpace cs = arenaCSpace();
  const Pose2D start{0.5, 0.5, 0.0}, goal{0.31, 2.41, 0.0};
  auto meanClearance = [&](double w) {
    GlobalPlannerOptions o;
    o.cost_weight = w;
    const navigation::GlobalPlanResult r = GlobalPlanner(cs, o).plan(start, goal);
    EXPECT_TRUE(r.found()) << r.summary();
    double sum = 0.0;
    for (const Cell& c : r.plan.cells) sum += cs.clearance[c];
    return sum / static_cast<double>(r.plan.cells.size());
  };
  EXPECT_GT(meanClearance(20.0), meanClearance(0.0));
  GlobalPlannerOptions bad;
  bad.cost_weight = -0.5;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  EXPECT_THROW(navigation::globalMethodFromString("navfn"), std::invalid_argument);
  EXPECT_EQ(navigation::globalMethodFromString("voronoi"), GlobalMethod::kVoronoi);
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
