// The local window's field (core/navigation/window_field.hpp) on the real lse_arena C-space:
// recentring puts the window's corner on a global cell corner with the robot near its centre and
// takes every cell from the global map at its centre; the sub-goal is the goal's cell inside the
// window, else where the global path leaves it, on the border ring (also for a coarser window);
// blocking and freeing cells warm starts the solver to the field of a fresh solve; blocking the
// sub-goal drops the solver; phi = -log u, the descent direction and the local plan.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "harmonic_nav/core/cspace.hpp"
#include "harmonic_nav/core/harmonic/solver.hpp"
#include "harmonic_nav/core/navigation/window_field.hpp"
#include "harmonic_nav/core/planning/dijkstra.hpp"
#include "local_window_test_maps.hpp"

using namespace harmonic_nav;
using harmonic_nav_test::cspaceOf;
using navigation::WindowField;
using navigation::WindowFieldOptions;

namespace {

// The static C-space as the window's source: blocked where not free, or outside the map.
struct StaticMap {
  const CSpace& cs;
  bool operator()(double x, double y) const {
    Cell c;
    return !cs.cls.info().worldToCell(x, y, c) || cs.cls[c] != cspace::kFree;
  }
};

bool onRing(const Cell& c, const GridInfo& wi) {
  return c.x == 0 || c.y == 0 || c.x == wi.width - 1 || c.y == wi.height - 1;
}

harmonic::SolveResult solveFully(WindowField& f) {
  for (int i = 0; i < 200 && !f.converged(); ++i) f.solve({0, 50.0});
  return f.lastSolve();
}

// The largest relative difference of two log fields (finite at the same cells, else +inf).
double worstDifference(const Grid<double>& a, const Grid<double>& b) {
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::isfinite(a[i]) != std::isfinite(b[i])) return std::numeric_limits<double>::infinity();
    if (std::isfinite(a[i]))
      worst = std::max(worst, std::abs(a[i] - b[i]) / (1.0 + std::abs(b[i])));
  }
  return worst;
}

// The points of the disc of `radius` [m] around (x, y), one a global cell.
std::vector<Pose2D> disc(const GridInfo& gi, double x, double y, double radius) {
  std::vector<Pose2D> out;
  Cell h;
  gi.worldToCell(x, y, h);
  const int rc = static_cast<int>(std::ceil(radius / gi.resolution));
  for (int dy = -rc; dy <= rc; ++dy)
    for (int dx = -rc; dx <= rc; ++dx)
      if (std::hypot(dx, dy) * gi.resolution <= radius)
        out.push_back(gi.cellCentre(Cell{h.x + dx, h.y + dy}));
  return out;
}

}  // namespace

TEST(WindowField, RecentringTakesTheWindowFromTheGlobalMapAroundTheRobot) {
  const CSpace cs = cspaceOf(0.15, 0.05);
  const GridInfo& gi = cs.cls.info();
  for (const double res : {0.0, 0.1}) {
    WindowFieldOptions o;
    o.size = 1.5;
    o.resolution = res;
    o.recentre_margin = 0.4;
    WindowField f(o);
    EXPECT_FALSE(f.valid());
    const Pose2D robot{1.0, 0.8, 0.0};
    f.recentre(robot, gi, StaticMap{cs});
    ASSERT_TRUE(f.valid());
    EXPECT_EQ(f.mapVersion(), 1u);
    EXPECT_FALSE(f.hasSolver());
    EXPECT_TRUE(f.logField().empty());
    const GridInfo& wi = f.info();
    const double r = res > 0.0 ? res : gi.resolution;
    EXPECT_EQ(wi.width, static_cast<int>(std::lround(1.5 / r)));
    EXPECT_EQ(wi.height, wi.width);
    EXPECT_DOUBLE_EQ(wi.resolution, r);
    // The corner on a global cell corner, the robot within a global cell of the centre.
    double gx = 0.0, gy = 0.0;
    gi.worldToGrid(wi.origin.x, wi.origin.y, gx, gy);
    EXPECT_NEAR(gx, std::round(gx), 1e-9);
    EXPECT_NEAR(gy, std::round(gy), 1e-9);
    EXPECT_LE(std::abs(wi.origin.x + 0.5 * wi.width * r - robot.x), gi.resolution);
    EXPECT_LE(std::abs(wi.origin.y + 0.5 * wi.height * r - robot.y), gi.resolution);
    for (int y = 0; y < wi.height; ++y)
      for (int x = 0; x < wi.width; ++x) {
        const Pose2D c = wi.cellCentre(Cell{x, y});
        ASSERT_EQ(f.map()(x, y) != cspace::kFree, StaticMap{cs}(c.x, c.y)) << x << "," << y;
      }
    EXPECT_FALSE(f.nearEdge(robot));
    EXPECT_TRUE(f.nearEdge(Pose2D{wi.origin.x + 0.3, robot.y, 0.0}));
    EXPECT_TRUE(f.nearEdge(Pose2D{robot.x, wi.origin.y + wi.height * r - 0.3, 0.0}));
    // invalidate keeps the version, rebuild moves it on.
    f.invalidate();
    EXPECT_FALSE(f.valid());
    f.rebuild();
    EXPECT_EQ(f.mapVersion(), 2u);
  }
}

TEST(WindowField, TheSubGoalIsTheGoalInsideElseWhereThePathLeavesOnTheRing) {
  const CSpace cs = cspaceOf(0.15, 0.05);
  const GridInfo& gi = cs.cls.info();
  const Pose2D start{0.5, 0.5, 0.0}, far{0.6, 2.5, 0.0}, near{1.0, 0.6, 0.0};
  Cell s, g;
  ASSERT_TRUE(gi.worldToCell(start.x, start.y, s) && gi.worldToCell(far.x, far.y, g));
  planning::GridSearch search(planning::maskFromCSpace(cs));
  const planning::GridPlan p = search.dijkstra(s, g);
  ASSERT_TRUE(p.found()) << p.summary;
  for (const double res : {0.0, 0.1}) {
    WindowFieldOptions o;
    o.size = 1.5;
    o.resolution = res;
    WindowField f(o);
    f.recentre(start, gi, StaticMap{cs});
    f.setSubGoal(far, p.cells, 0, gi);
    ASSERT_TRUE(f.hasSolver());
    EXPECT_FALSE(f.subGoalIsGoal());
    EXPECT_FALSE(f.logField().empty());
    const Cell sg = f.subGoal();
    EXPECT_TRUE(onRing(sg, f.info())) << "resolution " << res << ": " << sg.x << "," << sg.y;
    EXPECT_EQ(f.map()[sg], cspace::kFree);
    if (res == 0.0) {  // equal resolutions: the centre of a path cell whose successor lies outside
      const Pose2D c = f.info().cellCentre(sg);
      const auto at = std::find_if(p.cells.begin(), p.cells.end(), [&](const Cell& pc) {
        const Pose2D q = gi.cellCentre(pc);
        return std::hypot(q.x - c.x, q.y - c.y) < 1e-9;
      });
      ASSERT_TRUE(at != p.cells.end() && at + 1 != p.cells.end())
          << "sub-goal not on the global path";
      const Pose2D n = gi.cellCentre(*(at + 1));
      Cell k;
      EXPECT_FALSE(f.info().worldToCell(n.x, n.y, k)) << "the path goes on inside the window";
    }
    // The same sub-goal again: the solver is kept (no rebuild, no new field).
    f.solve({5, 0.0});
    const int iterations = f.lastSolve().total_iterations;
    f.setSubGoal(far, p.cells, 0, gi);
    EXPECT_EQ(f.solve({1, 0.0}).total_iterations, iterations + 1);
    // A goal inside the window is held itself.
    f.setSubGoal(near, p.cells, 0, gi);
    EXPECT_TRUE(f.subGoalIsGoal());
    Cell gc;
    ASSERT_TRUE(f.info().worldToCell(near.x, near.y, gc));
    EXPECT_EQ(f.subGoal(), gc);
  }
}

TEST(WindowField, BlockedAndFreedCellsWarmStartToTheFieldOfAFreshSolve) {
  const CSpace cs = cspaceOf(0.15, 0.05);
  const GridInfo& gi = cs.cls.info();
  WindowFieldOptions o;
  o.solver.residual_tolerance = 1e-9;
  WindowField f(o);
  const Pose2D robot{1.0, 0.8, 0.0}, goal{1.8, 0.8, 0.0};
  EXPECT_EQ(f.solve().status, harmonic::SolveStatus::kInvalidGoal) << "no window, no solver";
  EXPECT_FALSE(f.blockAt({goal})) << "no window: nothing to block";
  f.recentre(robot, gi, StaticMap{cs});
  f.setSubGoal(goal, {}, 0, gi);
  ASSERT_TRUE(f.subGoalIsGoal());
  ASSERT_TRUE(solveFully(f).converged());
  EXPECT_EQ(f.fieldVersion(), f.mapVersion());
  const int before = f.lastSolve().total_iterations;
  // An obstacle between robot and goal.
  const std::vector<Pose2D> d = disc(gi, 1.4, 0.8, 0.2);
  const std::uint64_t v0 = f.mapVersion();
  ASSERT_TRUE(f.blockAt(d));
  EXPECT_EQ(f.mapVersion(), v0 + 1);
  EXPECT_LT(f.fieldVersion(), f.mapVersion());
  EXPECT_FALSE(f.converged());
  EXPECT_FALSE(f.blockAt(d)) << "already blocked";
  Cell k;
  ASSERT_TRUE(f.info().worldToCell(1.4, 0.8, k));
  EXPECT_NE(f.map()[k], cspace::kFree);
  const harmonic::SolveResult warm = solveFully(f);
  ASSERT_TRUE(warm.converged()) << warm.summary();
  EXPECT_GT(warm.total_iterations, before) << "warm started, not rebuilt";
  EXPECT_EQ(f.fieldVersion(), f.mapVersion());
  harmonic::HarmonicSolver fresh(f.map(), f.subGoal(), o.solver);
  ASSERT_TRUE(fresh.solve().converged());
  EXPECT_LT(worstDifference(f.logField(), fresh.logField()), 1e-5);
  // Freed again where the static map is free: the field of the empty window again.
  f.freeAt(d, StaticMap{cs});
  EXPECT_EQ(f.mapVersion(), v0 + 2);
  EXPECT_EQ(f.map()[k], cspace::kFree);
  ASSERT_TRUE(solveFully(f).converged());
  harmonic::HarmonicSolver fresh2(f.map(), f.subGoal(), o.solver);
  ASSERT_TRUE(fresh2.solve().converged());
  EXPECT_LT(worstDifference(f.logField(), fresh2.logField()), 1e-5);
  // A cell the source still blocks stays blocked.
  ASSERT_TRUE(f.blockAt({Pose2D{1.4, 0.8, 0.0}}));
  f.freeAt({Pose2D{1.4, 0.8, 0.0}}, [](double, double) { return true; });
  EXPECT_NE(f.map()[k], cspace::kFree);
}

TEST(WindowField, BlockingTheSubGoalDropsTheSolverUntilANewOne) {
  const CSpace cs = cspaceOf(0.15, 0.05);
  const GridInfo& gi = cs.cls.info();
  WindowField f;
  const Pose2D robot{1.0, 0.8, 0.0}, goal{1.8, 0.8, 0.0};
  f.recentre(robot, gi, StaticMap{cs});
  f.setSubGoal(goal, {}, 0, gi);
  const Cell sg = f.subGoal();
  ASSERT_TRUE(f.blockAt({f.info().cellCentre(sg)}));
  EXPECT_FALSE(f.hasSolver());
  EXPECT_EQ(f.solve().status, harmonic::SolveStatus::kInvalidGoal);
  // The goal's cell is blocked: the nearest free cell is held instead.
  f.setSubGoal(goal, {}, 0, gi);
  ASSERT_TRUE(f.hasSolver());
  EXPECT_FALSE(f.subGoal() == sg);
  EXPECT_EQ(f.map()[f.subGoal()], cspace::kFree);
  EXPECT_LE(std::hypot(f.subGoal().x - sg.x, f.subGoal().y - sg.y), 1.5);
  // drop: no window and no solver.
  f.drop();
  EXPECT_FALSE(f.valid());
  EXPECT_FALSE(f.hasSolver());
}

TEST(WindowField, PhiIsMinusLogUAndDescendsTowardTheSubGoal) {
  const CSpace cs = cspaceOf(0.15, 0.05);
  const GridInfo& gi = cs.cls.info();
  for (const steering::Law law :
       {steering::Law::kSteepestDescent, steering::Law::kModifiedNewton}) {
    WindowFieldOptions o;
    o.steering_law = law;
    WindowField f(o);
    const Pose2D robot{1.0, 0.8, 0.0}, goal{1.8, 0.8, 0.0};
    EXPECT_EQ(f.potentialField(), nullptr);
    EXPECT_EQ(f.descentDirection({robot.x, robot.y}).norm(), 0.0);
    f.recentre(robot, gi, StaticMap{cs});
    f.setSubGoal(goal, {}, 0, gi);
    ASSERT_TRUE(solveFully(f).converged());
    const fields::GridField* phi = f.potentialField();
    ASSERT_NE(phi, nullptr);
    EXPECT_EQ(phi, f.potentialField()) << "built once per field";
    const Grid<double>& lf = f.logField();
    for (std::size_t i = 0; i < lf.size(); ++i) {
      const double want =
          lf[i] > harmonic::kNegInf ? -lf[i] : std::numeric_limits<double>::infinity();
      ASSERT_EQ(phi->grid()[i], want) << i;
    }
    EXPECT_TRUE(f.reaches(robot.x, robot.y));
    const steering::Vec2 d = f.descentDirection({robot.x, robot.y});
    EXPECT_NEAR(d.norm(), 1.0, 1e-9);
    EXPECT_GT(d.x(), 0.9) << "toward the goal, east";
    // Outside the window or where u = 0: no direction.
    EXPECT_EQ(f.descentDirection({-5.0, 0.8}).norm(), 0.0);
    EXPECT_FALSE(f.reaches(-5.0, 0.8));
    // The local plan runs from the robot to the sub-goal.
    const std::vector<Pose2D> plan = f.localPlan(robot);
    ASSERT_GE(plan.size(), 2u);
    EXPECT_LT(std::hypot(plan.front().x - robot.x, plan.front().y - robot.y), 0.05);
    EXPECT_LT(std::hypot(plan.back().x - goal.x, plan.back().y - goal.y), 0.05);
  }
}
