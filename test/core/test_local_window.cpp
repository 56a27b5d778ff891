// The local window (core/navigation/local_window.hpp) on the real lse_arena map: the sub-goal
// lies on the window's border ring and on the global path; recentring rebuilds the window from
// the global C-space and keeps the laser hits; a warm-started field (hits entered after the
// solve) equals a fresh solve of the same window; a simulated unicycle reaches the goal from
// several starts without entering an obstacle (and on intel_lab between seeded start/goal pairs
// 4..12 m apart); unreachable goals and lack of progress are reported with a reason; an external
// global plan; scans' beams free hits in the window. Its parts' own tests: test_hit_layer (the
// hits, ray clearing and the ray traversal), test_window_field, test_steering_controller (with
// the steering laws, approach and bias driving the window).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "harmonic_nav/core/cspace.hpp"
#include "harmonic_nav/core/map_io.hpp"
#include "harmonic_nav/core/navigation/global_plan.hpp"
#include "harmonic_nav/core/navigation/local_window.hpp"
#include "harmonic_nav/core/sim/kinematics.hpp"
#include "local_window_test_maps.hpp"

using namespace harmonic_nav;
using navigation::LocalWindow;
using navigation::LocalWindowOptions;
using navigation::NavStatus;
using navigation::NavStep;
using harmonic_nav_test::arena;
using harmonic_nav_test::cspaceOf;
using harmonic_nav_test::fan;

namespace {

bool onRing(const Cell& c, const GridInfo& wi) {
  return c.x == 0 || c.y == 0 || c.x == wi.width - 1 || c.y == wi.height - 1;
}

// Solves until converged (bounded).
harmonic::SolveResult solveFully(LocalWindow& w) {
  harmonic::SolveResult r;
  for (int i = 0; i < 200 && !w.converged(); ++i) r = w.solve({0, 50.0});
  return w.lastSolve();
}

// The window's field, solved to convergence, at cell k against a fresh solve of the window's
// map to its sub-goal with the window's solver options (the warm start's oracle).
void expectFreshFieldAt(LocalWindow& w, const harmonic::SolverOptions& so, const Cell& k) {
  const harmonic::SolveResult r = solveFully(w);
  ASSERT_TRUE(r.converged()) << r.summary();
  harmonic::HarmonicSolver fresh(w.windowMap(), w.subGoal(), so);
  ASSERT_TRUE(fresh.solve().converged());
  EXPECT_TRUE(std::isfinite(w.logField()[k]));
  EXPECT_NEAR(w.logField()[k], fresh.logField()[k], 1e-3 * (1.0 + std::abs(fresh.logField()[k])));
}

}  // namespace

// --- raytrace clearing (addScan): a beam through a hit cell frees it at once (the layer's
// own tests: test_hit_layer).

namespace {

// The hit cells (blocked in the global map with hits, free in the static C-space).
std::vector<Cell> hitCellsOf(const LocalWindow& w, const CSpace& cs) {
  return harmonic_nav_test::hitCellsOf([&w](const Cell& c) { return w.globalBlocked(c); }, cs);
}

}  // namespace

TEST(LocalWindow, SubGoalLiesOnTheBorderRingAndOnTheGlobalPath) {
  const CSpace cs = cspaceOf(0.15, 0.05);
  LocalWindowOptions o;
  o.size = 1.5;
  LocalWindow w(cs, o);
  const Pose2D start{0.5, 0.5, 0.0}, goal{0.6, 2.5, 0.0};
  ASSERT_EQ(w.setGoal(goal, start, 0.0).status, NavStatus::kRunning);
  w.step(start, 0.0, 0.05);
  ASSERT_TRUE(w.windowValid());
  EXPECT_FALSE(w.subGoalIsGoal());
  const GridInfo& wi = w.windowInfo();
  const Cell sg = w.subGoal();
  EXPECT_TRUE(onRing(sg, wi)) << sg.x << "," << sg.y;
  // Its centre is the centre of a global path cell, and the path's next cell lies outside.
  const Pose2D c = wi.cellCentre(sg);
  const auto& path = w.globalPath();
  bool found = false;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Pose2D p = w.globalInfo().cellCentre(path[i]);
    if (std::hypot(p.x - c.x, p.y - c.y) < 1e-9) {
      found = true;
      const Pose2D q = w.globalInfo().cellCentre(path[i + 1]);
      Cell k;
      EXPECT_FALSE(wi.worldToCell(q.x, q.y, k)) << "the path goes on inside the window";
      break;
    }
  }
  EXPECT_TRUE(found) << "sub-goal not on the global path";
  // The path from the robot to the exit stays inside the window up to the sub-goal.
  // With the goal inside the window, the goal itself is held.
  LocalWindow w2(cs, o);
  const Pose2D near_goal{1.0, 0.6, 0.0};
  ASSERT_EQ(w2.setGoal(near_goal, start, 0.0).status, NavStatus::kRunning);
  w2.step(start, 0.0, 0.05);
  EXPECT_TRUE(w2.subGoalIsGoal());
  Cell gc;
  ASSERT_TRUE(w2.windowInfo().worldToCell(near_goal.x, near_goal.y, gc));
  EXPECT_EQ(w2.subGoal(), gc);
}

TEST(LocalWindow, RecentringRebuildsFromTheGlobalMapAndKeepsHits) {
  const CSpace cs = cspaceOf(0.15, 0.05);
  LocalWindowOptions o;
  o.size = 1.5;
  o.recentre_margin = 0.4;
  LocalWindow w(cs, o);
  Pose2D robot{0.5, 0.5, 0.0};
  ASSERT_EQ(w.setGoal(Pose2D{3.5, 0.5, 0.0}, robot, 0.0).status, NavStatus::kRunning);
  NavStep s = w.step(robot, 0.0, 0.05);
  EXPECT_TRUE(s.recentred);
  // A laser hit (an unknown box at 1.6, 1.0), then drive east until the window recentres.
  ASSERT_GT(w.addHits({Pose2D{1.6, 1.0, 0.0}}), 0u);
  const Pose2D first_origin = w.windowInfo().origin;
  s.recentred = false;
  for (int i = 1; i < 40 && !s.recentred; ++i) {
    robot.x += 0.05;
    s = w.step(robot, 0.05 * i, 0.05);
  }
  ASSERT_TRUE(s.recentred);
  EXPECT_GT(w.windowInfo().origin.x, first_origin.x);
  // Every window cell is what the global map plus hits says at its centre.
  const GridInfo& wi = w.windowInfo();
  std::size_t blocked_by_hit = 0;
  for (int y = 0; y < wi.height; ++y)
    for (int x = 0; x < wi.width; ++x) {
      const Pose2D p = wi.cellCentre(Cell{x, y});
      Cell g;
      const bool inside = w.globalInfo().worldToCell(p.x, p.y, g);
      const bool blocked = !inside || w.globalBlocked(g);
      ASSERT_EQ(w.windowMap()(x, y) != cspace::kFree, blocked) << x << "," << y;
      if (inside && blocked && cs.cls[g] == cspace::kFree) ++blocked_by_hit;
    }
  EXPECT_GT(blocked_by_hit, 0u) << "the laser hit was lost in recentring";
  // The new window's field converges with the descent certificate.
  const harmonic::SolveResult r = solveFully(w);
  EXPECT_TRUE(r.converged()) << r.summary();
  EXPECT_TRUE(r.descent_certified);
}

TEST(LocalWindow, WarmStartedFieldAfterHitsEqualsAFreshSolve) {
  const CSpace cs = cspaceOf(0.15, 0.05);
  LocalWindowOptions o;
  o.size = 2.0;
  o.solver.residual_tolerance = 1e-9;
  LocalWindow w(cs, o);
  const Pose2D robot{1.0, 0.8, 0.0};
  ASSERT_EQ(w.setGoal(Pose2D{1.8, 0.8, 0.0}, robot, 0.0).status, NavStatus::kRunning);
  w.step(robot, 0.0, 0.05);
  ASSERT_TRUE(solveFully(w).converged());
  const int before = w.lastSolve().total_iterations;
  ASSERT_GT(w.addHits({Pose2D{1.4, 0.8, 0.0}}), 0u);  // an obstacle between robot and goal
  EXPECT_FALSE(w.converged());
  const harmonic::SolveResult warm = solveFully(w);
  ASSERT_TRUE(warm.converged()) << warm.summary();
  EXPECT_GT(warm.total_iterations, before);
  harmonic::SolverOptions so = o.solver;
  harmonic::HarmonicSolver fresh(w.windowMap(), w.subGoal(), so);
  ASSERT_TRUE(fresh.solve().converged());
  const Grid<double> a = w.logField(), b = fresh.logField();
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(std::isfinite(a[i]), std::isfinite(b[i])) << i;
    if (std::isfinite(a[i]))
      worst = std::max(worst, std::abs(a[i] - b[i]) / (1.0 + std::abs(b[i])));
  }
  EXPECT_LT(worst, 1e-5);
}

TEST(LocalWindow, UnicycleReachesTheGoalFromSeveralStartsWithoutCollision) {
  const double radius = 0.15;
  const CSpace plan = cspaceOf(radius, 0.05);
  const CSpace truth = cspaceOf(radius, 0.0);  // the robot's disk touches no obstacle cell
  LocalWindowOptions o;
  o.limits.max_vel_x = 0.4;
  o.limits.max_vel_theta = 1.5;
  const Pose2D goal{1.0, 2.4, harmonic::kPi / 2};
  const std::vector<Pose2D> starts = {
      {0.5, 0.5, 0.0}, {3.5, 0.4, harmonic::kPi}, {2.5, 1.1, -1.0}, {0.4, 2.7, 0.0}};
  for (const Pose2D& start : starts) {
    LocalWindow w(plan, o);
    Pose2D pose = start;
    sim::Twist2D vel;
    const double dt = 0.05;
    NavStep s = w.setGoal(goal, pose, 0.0);
    ASSERT_EQ(s.status, NavStatus::kRunning) << s.summary;
    int steps = 0, recentres = 0;
    for (; steps < 2400; ++steps) {
      w.solve({0, 20.0});
      s = w.step(pose, steps * dt, dt);
      recentres += s.recentred;
      if (s.status == NavStatus::kReached) break;
      ASSERT_TRUE(s.status == NavStatus::kRunning || s.status == NavStatus::kWaiting) << s.summary;
      sim::KinematicsOptions k = o.limits;
      vel = sim::limitTwist(s.cmd, vel, k, dt);
      pose = sim::integrate(pose, vel, dt);
      ASSERT_TRUE(truth.isFree(Cell{static_cast<int>(std::floor(pose.x / 0.05)),
                                    static_cast<int>(std::floor(pose.y / 0.05))}))
          << "collision at (" << pose.x << ", " << pose.y << ") from (" << start.x << ", "
          << start.y << ")";
    }
    EXPECT_EQ(s.status, NavStatus::kReached)
        << "from (" << start.x << ", " << start.y << "): " << s.summary << " at (" << pose.x << ", "
        << pose.y << ")";
    EXPECT_LE(std::hypot(pose.x - goal.x, pose.y - goal.y), o.xy_goal_tolerance + 0.02);
    EXPECT_LE(std::abs(sim::wrapAngle(pose.yaw - goal.yaw)), o.yaw_goal_tolerance + 0.02);
    EXPECT_GT(recentres, 1) << "the window never moved";
  }
}

TEST(LocalWindow, HitsExpireAfterTheirLifetimeAndTheFieldFollows) {
  const CSpace cs = cspaceOf(0.15, 0.05);
  LocalWindowOptions o;
  o.hit_lifetime = 1.0;
  LocalWindow w(cs, o);
  const Pose2D robot{1.0, 0.8, 0.0};
  ASSERT_EQ(w.setGoal(Pose2D{1.8, 0.8, 0.0}, robot, 0.0).status, NavStatus::kRunning);
  w.step(robot, 0.0, 0.05);
  const std::size_t added = w.addHits({Pose2D{1.4, 0.8, 0.0}}, 0.0);
  ASSERT_GT(added, 0u);
  Cell k;
  ASSERT_TRUE(w.windowInfo().worldToCell(1.4, 0.8, k));
  EXPECT_NE(w.windowMap()[k], cspace::kFree);
  w.step(robot, 0.5, 0.05);  // seen 0.5 s ago: kept
  EXPECT_EQ(w.hitCells(), added);
  w.addHits({Pose2D{1.4, 0.8, 0.0}}, 0.9);  // seen again: refreshed, nothing new
  EXPECT_EQ(w.hitCells(), added);
  w.step(robot, 1.5, 0.05);  // 0.6 s since: kept
  EXPECT_EQ(w.hitCells(), added);
  NavStep s = w.step(robot, 2.0, 0.05);  // 1.1 s since: freed, the path replanned
  EXPECT_EQ(w.hitCells(), 0u);
  EXPECT_TRUE(s.replanned);
  EXPECT_EQ(w.windowMap()[k], cspace::kFree);
  // The warm-started field equals a fresh solve of the freed window.
  expectFreshFieldAt(w, o.solver, k);
}

TEST(LocalWindow, ExpiringHitsOnTheGoalAreWaitedForNotAborted) {
  const CSpace cs = cspaceOf(0.15, 0.05);
  LocalWindowOptions o;
  o.hit_lifetime = 1.0;
  o.progress_timeout = 5.0;
  LocalWindow w(cs, o);
  const Pose2D robot{0.5, 0.5, 0.0}, goal{1.5, 0.5, 0.0};
  ASSERT_EQ(w.setGoal(goal, robot, 0.0).status, NavStatus::kRunning);
  ASSERT_GT(w.addHits({goal}, 0.0), 0u);  // something stands on the goal
  NavStep s = w.step(robot, 0.1, 0.05);
  EXPECT_EQ(s.status, NavStatus::kWaiting) << s.summary;
  EXPECT_NE(s.summary.find("waiting"), std::string::npos) << s.summary;
  EXPECT_EQ(s.cmd.vx, 0.0);
  // It leaves: after hit_lifetime the hits expire and the robot drives again.
  for (double t = 0.2; t < 1.6; t += 0.1) {
    s = w.step(robot, t, 0.05);
    w.solve({0, 20.0});
  }
  EXPECT_EQ(w.hitCells(), 0u);
  EXPECT_EQ(s.status, NavStatus::kRunning) << s.summary;
  // If it stays (seen again and again), the goal ends in no_progress after progress_timeout.
  LocalWindow w2(cs, o);
  ASSERT_EQ(w2.setGoal(goal, robot, 0.0).status, NavStatus::kRunning);
  double t = 0.0;
  for (; t < 8.0; t += 0.1) {
    w2.addHits({goal}, t);
    s = w2.step(robot, t, 0.05);
    if (s.status != NavStatus::kWaiting) break;
  }
  EXPECT_EQ(s.status, NavStatus::kNoProgress) << s.summary;
  EXPECT_NEAR(t, 5.0, 0.35);
}

TEST(LocalWindow, UnreachableGoalsAreReportedWithAReason) {
  const CSpace cs = cspaceOf(0.15, 0.05);
  LocalWindow w(cs);
  const Pose2D robot{0.5, 0.5, 0.0};
  NavStep s = w.setGoal(Pose2D{5.0, 1.0, 0.0}, robot, 0.0);
  EXPECT_EQ(s.status, NavStatus::kUnreachable);
  EXPECT_NE(s.summary.find("outside the map"), std::string::npos) << s.summary;
  s = w.setGoal(Pose2D{0.02, 1.0, 0.0}, robot, 0.0);  // in the west wall's margin
  EXPECT_EQ(s.status, NavStatus::kUnreachable);
  EXPECT_NE(s.summary.find("obstacle"), std::string::npos) << s.summary;
  EXPECT_FALSE(w.hasGoal());
  // Wall the robot in with laser hits: the goal is no longer connected.
  ASSERT_EQ(w.setGoal(Pose2D{3.0, 0.5, 0.0}, robot, 0.0).status, NavStatus::kRunning);
  std::vector<Pose2D> ring;
  for (int k = 0; k < 90; ++k)
    ring.push_back(Pose2D{robot.x + 0.35 * std::cos(k * harmonic::kPi / 45),
                          robot.y + 0.35 * std::sin(k * harmonic::kPi / 45), 0.0});
  ASSERT_GT(w.addHits(ring), 0u);
  s = w.step(robot, 0.1, 0.05);
  EXPECT_EQ(s.status, NavStatus::kUnreachable) << s.summary;
  EXPECT_NE(s.summary.find("not connected"), std::string::npos) << s.summary;
  EXPECT_NE(s.summary.find("laser-hit"), std::string::npos) << s.summary;
}

TEST(LocalWindow, NoProgressIsReportedAfterTheTimeout) {
  const CSpace cs = cspaceOf(0.15, 0.05);
  LocalWindowOptions o;
  o.progress_timeout = 2.0;
  LocalWindow w(cs, o);
  const Pose2D robot{0.5, 0.5, 0.0};
  ASSERT_EQ(w.setGoal(Pose2D{3.0, 0.5, 0.0}, robot, 0.0).status, NavStatus::kRunning);
  NavStep s;
  double t = 0.0;
  for (; t < 5.0; t += 0.1) {  // the robot never moves (a stuck wheel)
    w.solve({0, 20.0});
    s = w.step(robot, t, 0.1);
    if (s.status == NavStatus::kNoProgress) break;
    ASSERT_EQ(s.status, NavStatus::kRunning) << s.summary;
    EXPECT_GT(s.cmd.vx + std::abs(s.cmd.wz), 0.0);
  }
  EXPECT_EQ(s.status, NavStatus::kNoProgress);
  EXPECT_GT(t, 2.0 - 1e-9);
  EXPECT_LT(t, 2.3);
  EXPECT_NE(s.summary.find("no progress"), std::string::npos);
}

TEST(LocalWindow, OptionsNameTheBadField) {
  LocalWindowOptions o;
  o.recentre_margin = 5.0;
  try {
    o.validate();
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("recentre_margin"), std::string::npos);
  }
  o = LocalWindowOptions();
  o.hit_radius = -0.1;
  try {
    o.validate();
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("hit_radius"), std::string::npos);
  }
  o = LocalWindowOptions();
  o.limits.max_vel_x = -1.0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
}

TEST(LocalWindow, UnicycleReachesSeededGoalsOnIntelLab) {
  const OccupancyGrid map =
      loadMap(std::string(HARMONIC_NAV_SOURCE_DIR) + "/maps/intel_lab/intel.yaml").grid;
  CSpaceOptions po, to;
  po.robot_radius = to.robot_radius = 0.15;
  po.tolerance = 0.05;
  const CSpace plan = buildCSpace(map, po), truth = buildCSpace(map, to);
  // Seeded start/goal pairs in the start's component, 4..12 m apart along the path.
  std::mt19937 rng(7);
  const GridInfo& gi = plan.cls.info();
  planning::GridSearch gs(planning::maskFromCSpace(plan));
  int runs = 0;
  for (int attempt = 0; attempt < 20000 && runs < 6; ++attempt) {
    const Cell s{static_cast<int>(rng() % gi.width), static_cast<int>(rng() % gi.height)};
    const Cell g{static_cast<int>(rng() % gi.width), static_cast<int>(rng() % gi.height)};
    if (!plan.isFree(s) || !plan.isFree(g)) continue;
    const planning::GridPlan p = gs.dijkstra(s, g);
    if (!p.found() || p.length_m < 4.0 || p.length_m > 12.0) continue;
    ++runs;
    LocalWindow w(plan);
    Pose2D pose = gi.cellCentre(s);
    const Pose2D goal = gi.cellCentre(g);
    sim::Twist2D vel;
    const double dt = 0.05;
    NavStep st = w.setGoal(goal, pose, 0.0);
    ASSERT_EQ(st.status, NavStatus::kRunning) << st.summary;
    int steps = 0;
    for (; steps < 4000; ++steps) {
      w.solve({0, 20.0});
      st = w.step(pose, steps * dt, dt);
      if (st.status == NavStatus::kReached) break;
      ASSERT_TRUE(st.status == NavStatus::kRunning || st.status == NavStatus::kWaiting)
          << st.summary;
      vel = sim::limitTwist(st.cmd, vel, LocalWindowOptions().limits, dt);
      pose = sim::integrate(pose, vel, dt);
      Cell c;
      ASSERT_TRUE(gi.worldToCell(pose.x, pose.y, c) && truth.isFree(c))
          << "collision at (" << pose.x << ", " << pose.y << ")";
    }
    EXPECT_EQ(st.status, NavStatus::kReached) << st.summary << " path " << p.length_m << " m";
    std::printf("run %d: %.2f m path, %.1f s\n", runs, p.length_m, steps * dt);
  }
  EXPECT_EQ(runs, 6);
}

TEST(LocalWindowSteering, ApproachAndBiasExcludeEachOther) {
  LocalWindowOptions o;
  o.approach = true;
  o.bias = steering::Preposition::kLeft;
  try {
    o.validate();
    FAIL() << "accepted approach with a bias";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("approach and bias"), std::string::npos) << e.what();
  }
  o.bias = steering::Preposition::kNone;
  o.turning_radius = 0.0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
}

TEST(LocalWindowGlobalPath, AnExternalPlanIsFollowedUntilHitsBlockIt) {
  // The global_planner node's plan (here the core GlobalPlanner with the path transform, which
  // keeps off the walls, unlike the window's own Dijkstra) replaces the window's path.
  const CSpace plan = cspaceOf(0.15, 0.05);
  const Pose2D start{0.5, 0.5, 0.0}, goal{1.0, 2.4, harmonic::kPi / 2};
  navigation::GlobalPlannerOptions go;
  go.method = navigation::GlobalMethod::kPathTransform;
  navigation::GlobalPlanner gp(plan, go);
  const navigation::GlobalPlanResult r = gp.plan(start, goal);
  ASSERT_TRUE(r.found()) << r.summary();
  LocalWindowOptions o;  // the unicycle of test_steering_controller's drive()
  o.limits.max_vel_x = 0.4;
  o.limits.max_vel_theta = 1.5;
  o.hit_radius = 0.16;
  LocalWindow w(plan, o);
  ASSERT_EQ(w.setGoal(goal, start, 0.0).status, NavStatus::kRunning);
  const std::vector<Cell> own = w.globalPath();
  std::string why;
  // Refused: ends elsewhere, has a gap, starts far from the robot.
  std::vector<Pose2D> bad(r.poses.begin(), r.poses.end() - 10);
  EXPECT_FALSE(w.setGlobalPath(bad, start, why));
  EXPECT_NE(why.find("from the goal"), std::string::npos) << why;
  bad = r.poses;
  bad.erase(bad.begin() + 5, bad.begin() + 8);
  EXPECT_FALSE(w.setGlobalPath(bad, start, why));
  EXPECT_NE(why.find("8-connected"), std::string::npos) << why;
  EXPECT_FALSE(w.setGlobalPath(r.poses, Pose2D{2.0, 0.5, 0.0}, why));
  EXPECT_NE(why.find("from the robot"), std::string::npos) << why;
  EXPECT_FALSE(w.externalPath());
  EXPECT_EQ(w.globalPath(), own);
  // Accepted: the window follows the plan's cells.
  ASSERT_TRUE(w.setGlobalPath(r.poses, start, why)) << why;
  EXPECT_TRUE(w.externalPath());
  EXPECT_EQ(w.globalPath(), r.plan.cells);
  EXPECT_NE(w.globalPath(), own);
  // Hit cells off the plan (a disc at (1.4, 0.8)) freed by beams leave it followed: freeing
  // cells cannot block it.
  {
    LocalWindow w2(plan, o);
    ASSERT_EQ(w2.setGoal(goal, start, 0.0).status, NavStatus::kRunning);
    ASSERT_GT(w2.addHits({Pose2D{1.4, 0.8, 0.0}}, 0.0), 0u);
    w2.step(start, 0.0, 0.05);
    ASSERT_TRUE(w2.setGlobalPath(r.poses, start, why)) << why;
    EXPECT_GT(w2.addScan(start, {}, fan(start, 0.0, 0.6, 400, 1.5), 0.1).cleared, 0u);
    const NavStep s2 = w2.step(start, 0.2, 0.05);
    EXPECT_FALSE(s2.replanned) << s2.summary;
    EXPECT_TRUE(w2.externalPath());
    EXPECT_EQ(w2.globalPath(), r.plan.cells);
  }
  // Drive; laser hits on the plan make the window replan with its own Dijkstra.
  Pose2D pose = start;
  sim::Twist2D vel;
  const double dt = 0.05;
  NavStep s;
  bool blocked = false;
  for (int k = 0; k < 2400; ++k) {
    if (k == 20) {
      const Pose2D& p = gp.cspace().cls.info().cellCentre(r.plan.cells[r.plan.cells.size() / 2]);
      EXPECT_GT(w.addHits({p}, k * dt), 0u);
      blocked = true;
    }
    w.solve({0, 20.0});
    s = w.step(pose, k * dt, dt);
    if (blocked) {
      EXPECT_FALSE(w.externalPath());
    }
    if (s.status == NavStatus::kReached) break;
    ASSERT_TRUE(s.status == NavStatus::kRunning || s.status == NavStatus::kWaiting) << s.summary;
    vel = sim::limitTwist(s.cmd, vel, o.limits, dt);
    pose = sim::integrate(pose, vel, dt);
  }
  EXPECT_EQ(s.status, NavStatus::kReached) << s.summary;
}

TEST(LocalWindow, ABeamThroughAHitCellFreesItAndTheFieldFollows) {
  const CSpace cs = cspaceOf(0.15, 0.05);
  LocalWindowOptions o;  // hit_lifetime 0: hits never expire, only beams free them
  LocalWindow w(cs, o);
  const Pose2D robot{1.0, 0.8, 0.0}, goal{1.8, 0.8, 0.0};
  ASSERT_EQ(w.setGoal(goal, robot, 0.0).status, NavStatus::kRunning);
  w.step(robot, 0.0, 0.05);
  solveFully(w);
  const std::size_t added = w.addHits({Pose2D{1.4, 0.8, 0.0}}, 0.0);
  ASSERT_GT(added, 0u);
  const std::vector<Cell> before = hitCellsOf(w, cs);
  ASSERT_FALSE(before.empty());
  Cell k;
  ASSERT_TRUE(w.windowInfo().worldToCell(1.4, 0.8, k));
  ASSERT_NE(w.windowMap()[k], cspace::kFree);
  w.step(robot, 0.1, 0.05);  // replanned around the hits
  // One beam along y = 0.8 (its row's centre line) with no return, ending 1.0 m away at
  // (2.0, 0.8), beyond the hit disc (radius 0.2 m around (1.4, 0.8)).
  const GridInfo& gi = w.globalInfo();
  const LocalWindow::ScanUpdate u = w.addScan(robot, {}, {Pose2D{2.0, 0.8, 0.0}}, 0.2);
  EXPECT_EQ(u.added, 0u);
  // Oracle: the hit cells of the beam's row between the robot and x = 2.0 are freed, and only
  // those.
  Cell rc;
  ASSERT_TRUE(gi.worldToCell(robot.x, robot.y, rc));
  std::size_t on_row = 0;
  for (const Cell& c : before) {
    const Pose2D p = gi.cellCentre(c);
    const bool on_beam = c.y == rc.y && p.x > robot.x && p.x < 2.0;
    on_row += on_beam;
    EXPECT_EQ(w.globalBlocked(c), !on_beam) << "cell (" << c.x << ", " << c.y << ")";
  }
  EXPECT_GT(on_row, 3u);
  EXPECT_EQ(u.cleared, on_row);
  EXPECT_EQ(w.hitCells(), added - on_row);
  EXPECT_EQ(w.windowMap()[k], cspace::kFree) << "the disc's centre row is on the beam";
  // A fan over the whole disc frees every hit cell; the path is redone and the warm-started
  // field equals a fresh solve of the freed window.
  const LocalWindow::ScanUpdate v = w.addScan(robot, {}, fan(robot, -0.6, 0.6, 400, 0.75), 0.3);
  EXPECT_EQ(v.cleared, added - on_row);
  EXPECT_EQ(w.hitCells(), 0u);
  const NavStep s = w.step(robot, 0.4, 0.05);
  EXPECT_TRUE(s.replanned) << s.summary;
  for (int y = 0; y < w.windowInfo().height; ++y)
    for (int x = 0; x < w.windowInfo().width; ++x) {
      const Pose2D c = w.windowInfo().cellCentre(Cell{x, y});
      Cell g;
      const bool free =
          gi.worldToCell(c.x, c.y, g) && cs.cls[g] == cspace::kFree;  // outside the map: blocked
      EXPECT_EQ(w.windowMap()(x, y) == cspace::kFree, free) << x << "," << y;
    }
  expectFreshFieldAt(w, o.solver, k);
}

TEST(LocalWindow, BeamsNeverFreeTheStaticMapNorPassThroughWalls) {
  const CSpace cs = cspaceOf(0.15, 0.05);
  const GridInfo& gi = cs.cls.info();
  // lse_arena: a wall along row 29 (y 1.45..1.5 m) for x < 0.8 m, free space on both sides.
  const Pose2D robot{0.5, 1.2, 0.0};
  Cell wc;
  ASSERT_TRUE(gi.worldToCell(0.5, 1.475, wc));
  ASSERT_LE(cs.clearance[wc], 0.0f) << "the map changed: no wall at (0.5, 1.475)";
  LocalWindowOptions o;
  o.size = 3.0;
  o.recentre_margin = 0.5;
  LocalWindow w(cs, o);
  ASSERT_EQ(w.setGoal(Pose2D{1.5, 1.0, 0.0}, robot, 0.0).status, NavStatus::kRunning);
  w.step(robot, 0.0, 0.05);
  // A hit disc behind the wall, at (0.5, 1.75): 0.3 m beyond it, in free space.
  const std::size_t a = w.addHits({Pose2D{0.5, 1.75, 0.0}}, 0.0);
  ASSERT_GT(a, 0u);
  // Miss beams all round, 3 m long (through the walls' cells were they not stopped): every
  // static obstacle and margin cell stays blocked, in the global map and the window, and the
  // hits behind the wall stay (the beams north stop at the wall).
  const LocalWindow::ScanUpdate u =
      w.addScan(robot, {}, fan(robot, -harmonic::kPi, harmonic::kPi, 1440, 3.0), 0.1);
  EXPECT_EQ(u.cleared, 0u);
  EXPECT_EQ(w.hitCells(), a);
  for (int y = 0; y < gi.height; ++y)
    for (int x = 0; x < gi.width; ++x)
      if (cs.cls(x, y) != cspace::kFree) {
        ASSERT_TRUE(w.globalBlocked(Cell{x, y})) << x << "," << y;
      }
  std::size_t static_in_window = 0;
  for (int y = 0; y < w.windowInfo().height; ++y)
    for (int x = 0; x < w.windowInfo().width; ++x) {
      const Pose2D c = w.windowInfo().cellCentre(Cell{x, y});
      Cell g;
      if (gi.worldToCell(c.x, c.y, g) && cs.cls[g] != cspace::kFree) {
        ++static_in_window;
        EXPECT_NE(w.windowMap()(x, y), cspace::kFree) << x << "," << y;
      }
    }
  EXPECT_GT(static_in_window, 50u);
  // The same beams from beyond the wall (north of it, at (0.5, 2.3)) do free the disc: the
  // wall is what stopped them.
  const Pose2D north{0.5, 2.3, 0.0};
  const LocalWindow::ScanUpdate v =
      w.addScan(north, {}, fan(north, -harmonic::kPi, harmonic::kPi, 1440, 3.0), 0.2);
  EXPECT_EQ(v.cleared, a);
  EXPECT_EQ(w.hitCells(), 0u);
}

TEST(LocalWindow, AWaitForHitsOnTheGoalEndsAtTheScanThatClearsThem) {
  const CSpace cs = cspaceOf(0.15, 0.05);
  LocalWindowOptions o;
  o.hit_lifetime = 3.0;
  LocalWindow w(cs, o);
  const Pose2D robot{0.5, 0.5, 0.0}, goal{1.5, 0.5, 0.0};
  ASSERT_GT(w.addHits({goal}, 0.0), 0u);  // something stands on the goal
  NavStep s = w.setGoal(goal, robot, 0.0);
  ASSERT_EQ(s.status, NavStatus::kWaiting) << s.summary;
  s = w.step(robot, 0.05, 0.05);
  EXPECT_EQ(s.status, NavStatus::kWaiting) << s.summary;
  EXPECT_TRUE(s.blocked_by_hits);
  // It left: a scan whose beams pass over the goal (returns from the far wall, at x = 3.9)
  // frees the hits, and the next step replans and drives, long before hit_lifetime and without
  // the 0.25 s pause between replans of a wait.
  const LocalWindow::ScanUpdate u = w.addScan(robot, {}, fan(robot, -0.5, 0.5, 400, 3.0), 0.1);
  EXPECT_GT(u.cleared, 0u);
  EXPECT_EQ(w.hitCells(), 0u);
  s = w.step(robot, 0.11, 0.05);
  EXPECT_TRUE(s.replanned) << s.summary;
  EXPECT_FALSE(s.blocked_by_hits) << s.summary;
  EXPECT_NE(s.status, NavStatus::kUnreachable) << s.summary;
}
