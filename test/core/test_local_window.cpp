// The local window (core/navigation/local_window.hpp) on the real lse_arena map: the sub-goal
// lies on the window's border ring and on the global path; recentring rebuilds the window from
// the global C-space and keeps the laser hits; a warm-started field (hits entered after the
// solve) equals a fresh solve of the same window; a simulated unicycle reaches the goal from
// several starts without entering an obstacle (and on intel_lab between seeded start/goal pairs
// 4..12 m apart); unreachable goals and lack of progress are reported with a reason.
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

using namespace harmonic_nav;
using navigation::LocalWindow;
using navigation::LocalWindowOptions;
using navigation::NavStatus;
using navigation::NavStep;

namespace {

const OccupancyGrid& arena() {
  static const OccupancyGrid g =
      loadMap(std::string(HARMONIC_NAV_SOURCE_DIR) + "/maps/lse_arena/lse_arena.yaml").grid;
  return g;
}

CSpace cspaceOf(double radius, double tolerance) {
  CSpaceOptions o;
  o.robot_radius = radius;
  o.tolerance = tolerance;
  return buildCSpace(arena(), o);
}

bool onRing(const Cell& c, const GridInfo& wi) {
  return c.x == 0 || c.y == 0 || c.x == wi.width - 1 || c.y == wi.height - 1;
}

// Solves until converged (bounded).
harmonic::SolveResult solveFully(LocalWindow& w) {
  harmonic::SolveResult r;
  for (int i = 0; i < 200 && !w.converged(); ++i) r = w.solve({0, 50.0});
  return w.lastSolve();
}

}  // namespace

// --- raytrace clearing (addScan): a beam through a hit cell frees it at once.

namespace {

// A fan of beams from `origin` over [a0, a1] (rad), `n` beams ending `range` [m] away: the
// points where they end.
std::vector<Pose2D> fan(const Pose2D& origin, double a0, double a1, int n, double range) {
  std::vector<Pose2D> out;
  for (int i = 0; i < n; ++i) {
    const double a = a0 + (a1 - a0) * i / (n - 1);
    out.push_back(Pose2D{origin.x + range * std::cos(a), origin.y + range * std::sin(a), 0.0});
  }
  return out;
}

// The hit cells (blocked in the global map with hits, free in the static C-space).
std::vector<Cell> hitCellsOf(const LocalWindow& w, const CSpace& cs) {
  std::vector<Cell> out;
  const GridInfo& gi = w.globalInfo();
  for (int y = 0; y < gi.height; ++y)
    for (int x = 0; x < gi.width; ++x)
      if (cs.cls(x, y) == cspace::kFree && w.globalBlocked(Cell{x, y})) out.push_back(Cell{x, y});
  return out;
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
    if (std::isfinite(a[i])) worst = std::max(worst, std::abs(a[i] - b[i]) / (1.0 + std::abs(b[i])));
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
  const std::vector<Pose2D> starts = {{0.5, 0.5, 0.0}, {3.5, 0.4, harmonic::kPi}, {2.5, 1.1, -1.0}, {0.4, 2.7, 0.0}};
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
      ASSERT_TRUE(truth.isFree(Cell{static_cast<int>(std::floor(pose.x / 0.05)), static_cast<int>(std::floor(pose.y / 0.05))}))
          << "collision at (" << pose.x << ", " << pose.y << ") from (" << start.x << ", " << start.y << ")";
    }
    EXPECT_EQ(s.status, NavStatus::kReached) << "from (" << start.x << ", " << start.y << "): " << s.summary
                                             << " at (" << pose.x << ", " << pose.y << ")";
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
  const harmonic::SolveResult r = solveFully(w);
  ASSERT_TRUE(r.converged()) << r.summary();
  harmonic::HarmonicSolver fresh(w.windowMap(), w.subGoal(), o.solver);
  ASSERT_TRUE(fresh.solve().converged());
  EXPECT_TRUE(std::isfinite(w.logField()[k]));
  EXPECT_NEAR(w.logField()[k], fresh.logField()[k], 1e-3 * (1.0 + std::abs(fresh.logField()[k])));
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
    ring.push_back(Pose2D{robot.x + 0.35 * std::cos(k * harmonic::kPi / 45), robot.y + 0.35 * std::sin(k * harmonic::kPi / 45), 0.0});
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
  const OccupancyGrid map = loadMap(std::string(HARMONIC_NAV_SOURCE_DIR) + "/maps/intel_lab/intel.yaml").grid;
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
      ASSERT_TRUE(st.status == NavStatus::kRunning || st.status == NavStatus::kWaiting) << st.summary;
      vel = sim::limitTwist(st.cmd, vel, LocalWindowOptions().limits, dt);
      pose = sim::integrate(pose, vel, dt);
      Cell c;
      ASSERT_TRUE(gi.worldToCell(pose.x, pose.y, c) && truth.isFree(c)) << "collision at (" << pose.x << ", " << pose.y << ")";
    }
    EXPECT_EQ(st.status, NavStatus::kReached) << st.summary << " path " << p.length_m << " m";
    std::printf("run %d: %.2f m path, %.1f s\n", runs, p.length_m, steps * dt);
  }
  EXPECT_EQ(runs, 6);
}

// --- steering laws, the approach strategy and the bias modes (issue 7) in the local window.
namespace {

struct Drive {
  NavStep last;
  std::vector<Pose2D> track;  // the true poses, a new one whenever the robot moved
  bool collided = false;
  double headingError() const {  // direction of travel over the last 0.3 m minus `yaw`
    double acc = 0.0;
    std::size_t i = track.size() - 1;
    while (i > 0 && acc < 0.3) {
      acc += std::hypot(track[i].x - track[i - 1].x, track[i].y - track[i - 1].y);
      --i;
    }
    return std::atan2(track.back().y - track[i].y, track.back().x - track[i].x);
  }
};

// The unicycle of the tests above (0.4 m/s, 1.5 rad/s, acceleration limits) driven by the window.
Drive drive(const LocalWindowOptions& o, const Pose2D& start, const Pose2D& goal) {
  const CSpace plan = cspaceOf(0.15, 0.05), truth = cspaceOf(0.15, 0.0);
  LocalWindow w(plan, o);
  Drive d;
  Pose2D pose = start;
  d.track.push_back(pose);
  sim::Twist2D vel;
  const double dt = 0.05;
  d.last = w.setGoal(goal, pose, 0.0);
  for (int k = 0; k < 2400; ++k) {
    w.solve({0, 20.0});
    d.last = w.step(pose, k * dt, dt);
    if (d.last.status != NavStatus::kRunning && d.last.status != NavStatus::kWaiting) break;
    vel = sim::limitTwist(d.last.cmd, vel, o.limits, dt);
    pose = sim::integrate(pose, vel, dt);
    if (std::hypot(pose.x - d.track.back().x, pose.y - d.track.back().y) > 1e-4) d.track.push_back(pose);
    d.collided = d.collided || !truth.isFree(Cell{static_cast<int>(std::floor(pose.x / 0.05)),
                                                  static_cast<int>(std::floor(pose.y / 0.05))});
  }
  return d;
}

LocalWindowOptions unicycleOptions() {
  LocalWindowOptions o;
  o.limits.max_vel_x = 0.4;
  o.limits.max_vel_theta = 1.5;
  o.hit_radius = 0.16;
  return o;
}

}  // namespace

TEST(LocalWindowSteering, ApproachArrivesAlongTheGoalYawWherePlainDescentDoesNot) {
  // lse_arena's south room (1 m of C-space across): a goal 2 m east of the robot with a required
  // heading of +-45 deg. Plain descent arrives travelling about east (38-52 deg off); the seed's
  // strategy swings out first and arrives within 10 deg.
  const std::vector<std::pair<Pose2D, double>> cases = {  // start, goal x (goal y 0.75)
      {{0.5, 0.75, 0.0}, 2.5}, {{0.5, 0.6, 0.0}, 2.5}, {{0.5, 0.5, 0.0}, 3.0}};
  for (const auto& [start, goal_x] : cases)
    for (const double yaw : {harmonic::kPi / 4, -harmonic::kPi / 4}) {
      const Pose2D goal{goal_x, 0.75, yaw};
      LocalWindowOptions o = unicycleOptions();
      const Drive plain = drive(o, start, goal);
      o.approach = true;
      const Drive appr = drive(o, start, goal);
      const std::string what = "from (" + std::to_string(start.x) + ", " + std::to_string(start.y) + ") to yaw " +
                               std::to_string(yaw);
      ASSERT_EQ(plain.last.status, NavStatus::kReached) << what << ": " << plain.last.summary;
      ASSERT_EQ(appr.last.status, NavStatus::kReached) << what << ": " << appr.last.summary;
      EXPECT_FALSE(plain.collided || appr.collided) << what;
      const double e_plain = std::abs(sim::wrapAngle(plain.headingError() - yaw)) * 180 / harmonic::kPi;
      const double e_appr = std::abs(sim::wrapAngle(appr.headingError() - yaw)) * 180 / harmonic::kPi;
      std::printf("approach %s: heading error plain %.1f deg, approach %.1f deg, path %zu vs %zu poses\n",
                  what.c_str(), e_plain, e_appr, plain.track.size(), appr.track.size());
      EXPECT_LE(e_appr, 10.0) << what;
      EXPECT_GE(e_plain, 30.0) << what;
    }
}

TEST(LocalWindowSteering, ModifiedNewtonReachesTheGoalsWithoutCollision) {
  LocalWindowOptions o = unicycleOptions();
  o.steering_law = steering::Law::kModifiedNewton;
  const Pose2D goal{1.0, 2.4, harmonic::kPi / 2};
  for (const Pose2D& start : std::vector<Pose2D>{{0.5, 0.5, 0.0}, {3.5, 0.4, harmonic::kPi}, {2.5, 1.1, -1.0}}) {
    const Drive d = drive(o, start, goal);
    EXPECT_EQ(d.last.status, NavStatus::kReached) << "from (" << start.x << ", " << start.y << "): " << d.last.summary;
    EXPECT_FALSE(d.collided);
  }
}

TEST(LocalWindowSteering, PrepositionBiasBendsThePathInsideTheCone) {
  // Across the south room, W -> E: a bias N keeps the robot north of the steepest path, S south.
  const Pose2D start{0.5, 0.75, 0.0}, goal{3.0, 0.75, 0.0};
  LocalWindowOptions o = unicycleOptions();
  const Drive plain = drive(o, start, goal);
  double y_plain = 0.0, y_n = 0.0, y_s = 0.0;
  for (const Pose2D& p : plain.track) y_plain = std::max(y_plain, p.y);
  o.bias = steering::Preposition::kN;
  const Drive north = drive(o, start, goal);
  for (const Pose2D& p : north.track) y_n = std::max(y_n, p.y);
  o.bias = steering::Preposition::kS;
  const Drive south = drive(o, start, goal);
  y_s = 1e9;
  for (const Pose2D& p : south.track) y_s = std::min(y_s, p.y);
  double y_plain_min = 1e9;
  for (const Pose2D& p : plain.track) y_plain_min = std::min(y_plain_min, p.y);
  EXPECT_FALSE(plain.collided || north.collided || south.collided);
  EXPECT_GT(y_n, y_plain + 0.1) << north.last.summary;
  EXPECT_LT(y_s, y_plain_min - 0.1) << south.last.summary;
  std::printf("bias: max y plain %.2f, N %.2f (%s); min y plain %.2f, S %.2f (%s)\n", y_plain, y_n,
              toString(north.last.status), y_plain_min, y_s, toString(south.last.status));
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
  LocalWindowOptions o = unicycleOptions();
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

namespace {
double trackLength(const std::vector<Pose2D>& t) {
  double l = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i) l += std::hypot(t[i].x - t[i - 1].x, t[i].y - t[i - 1].y);
  return l;
}
}  // namespace

TEST(LocalWindowSteering, ApproachInEightDirectionsReachesEveryGoalWithoutCollision) {
  // The table of docs/steering.md "local planner": lse_arena's south room, (0.5, 0.6) ->
  // (2.5, 0.75), each compass heading required. The room is 1 m of C-space across, so N and S
  // (arriving across it) are where the strategy has no room; every goal is still reached.
  const Pose2D start{0.5, 0.6, 0.0};
  std::printf("| approach | plain err [deg] | strategy err [deg] | plain path [m] | strategy path [m] |\n");
  std::printf("|---|---|---|---|---|\n");
  for (const steering::Preposition p : steering::compassPrepositions()) {
    const double yaw = steering::compassHeading(p);
    const Pose2D goal{2.5, 0.75, yaw};
    LocalWindowOptions o = unicycleOptions();
    const Drive plain = drive(o, start, goal);
    o.approach = true;
    const Drive appr = drive(o, start, goal);
    EXPECT_EQ(plain.last.status, NavStatus::kReached) << steering::toString(p) << ": " << plain.last.summary;
    EXPECT_EQ(appr.last.status, NavStatus::kReached) << steering::toString(p) << ": " << appr.last.summary;
    EXPECT_FALSE(plain.collided || appr.collided) << steering::toString(p);
    std::printf("| %s | %.1f | %.1f | %.2f | %.2f |\n", steering::toString(p),
                sim::wrapAngle(plain.headingError() - yaw) * 180 / harmonic::kPi,
                sim::wrapAngle(appr.headingError() - yaw) * 180 / harmonic::kPi, trackLength(plain.track),
                trackLength(appr.track));
  }
}

TEST(LocalWindowSteering, NewtonAndSteepestPathFigures) {
  // Path length, total turning and zig-zag of the unicycle's true track with each law (printed
  // for docs/steering.md); both reach the goal.
  const Pose2D goal{1.0, 2.4, harmonic::kPi / 2};
  for (const Pose2D& start : std::vector<Pose2D>{{0.5, 0.5, 0.0}, {3.5, 0.4, harmonic::kPi}, {2.5, 1.1, -1.0}}) {
    for (const steering::Law law : {steering::Law::kSteepestDescent, steering::Law::kModifiedNewton}) {
      LocalWindowOptions o = unicycleOptions();
      o.steering_law = law;
      const Drive d = drive(o, start, goal);
      EXPECT_EQ(d.last.status, NavStatus::kReached) << d.last.summary;
      std::vector<steering::Vec2> pts;
      for (std::size_t i = 0; i < d.track.size(); i += 4) pts.emplace_back(d.track[i].x, d.track[i].y);  // 4 poses ~ 0.08 m
      const steering::PathMetrics m = steering::measurePath(pts, 0.01);
      std::printf("| (%.1f, %.1f) | %s | %.2f | %.0f | %d |\n", start.x, start.y, steering::toString(law),
                  trackLength(d.track), m.total_turning * 180 / harmonic::kPi, m.zigzag);
    }
  }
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
      const bool free = gi.worldToCell(c.x, c.y, g) && cs.cls[g] == cspace::kFree;  // outside the map: blocked
      EXPECT_EQ(w.windowMap()(x, y) == cspace::kFree, free) << x << "," << y;
    }
  const harmonic::SolveResult r = solveFully(w);
  ASSERT_TRUE(r.converged()) << r.summary();
  harmonic::HarmonicSolver fresh(w.windowMap(), w.subGoal(), o.solver);
  ASSERT_TRUE(fresh.solve().converged());
  EXPECT_TRUE(std::isfinite(w.logField()[k]));
  EXPECT_NEAR(w.logField()[k], fresh.logField()[k], 1e-3 * (1.0 + std::abs(fresh.logField()[k])));
}

TEST(LocalWindow, ABeamEndingInAHitCellOrNearThisScansReturnsKeepsIt) {
  const CSpace cs = cspaceOf(0.15, 0.05);
  LocalWindow w(cs, LocalWindowOptions{});
  const Pose2D robot{1.0, 0.8, 0.0};
  const std::size_t added = w.addHits({Pose2D{1.4, 0.8, 0.0}}, 0.0);
  ASSERT_GT(added, 0u);
  // The obstacle is still there: beams over the disc all end on it (the same return again,
  // and returns on its near side). Nothing is freed.
  std::vector<Pose2D> returns{Pose2D{1.4, 0.8, 0.0}};
  for (double y = 0.7; y <= 0.9 + 1e-9; y += 0.02) returns.push_back(Pose2D{1.35, y, 0.0});
  LocalWindow::ScanUpdate u = w.addScan(robot, returns, {}, 0.1);
  EXPECT_EQ(u.cleared, 0u);
  EXPECT_EQ(w.hitCells(), added + u.added);
  // A beam that ends in a hit cell at the disc's far edge, (1.6, 0.8), 0.2 m from the first
  // return: it passes through the disc, but every cell it passes is within the hit radius of
  // its own return or of (1.4, 0.8) seen in the same scan, so nothing is freed either.
  const std::size_t n = w.hitCells();
  u = w.addScan(robot, {Pose2D{1.4, 0.8, 0.0}, Pose2D{1.6, 0.8, 0.0}}, {}, 0.2);
  EXPECT_EQ(u.cleared, 0u);
  EXPECT_EQ(w.hitCells(), n + u.added);
  // The obstacle moved 0.15 m on (a return at 1.55): cells of the old disc within the hit radius
  // of the new return stay, those the beam passes beyond it (x < 1.35) are freed.
  const GridInfo& gi = w.globalInfo();
  const std::vector<Cell> before = hitCellsOf(w, cs);
  Cell rc;
  ASSERT_TRUE(gi.worldToCell(robot.x, robot.y, rc));
  u = w.addScan(robot, {Pose2D{1.55, 0.8, 0.0}}, {}, 0.3);
  std::size_t freed = 0;
  for (const Cell& c : before) {
    const Pose2D p = gi.cellCentre(c);
    Cell h;
    ASSERT_TRUE(gi.worldToCell(1.55, 0.8, h));
    const bool near_return = std::hypot(c.x - h.x, c.y - h.y) * gi.resolution <= cs.grow_radius;
    const bool on_beam = c.y == rc.y && p.x > robot.x && p.x < 1.55;
    if (on_beam && !near_return) {
      EXPECT_FALSE(w.globalBlocked(c)) << "cell (" << c.x << ", " << c.y << ") on the beam";
      ++freed;
    } else {
      EXPECT_TRUE(w.globalBlocked(c)) << "cell (" << c.x << ", " << c.y << ")";
    }
  }
  EXPECT_GT(freed, 0u);
  EXPECT_EQ(u.cleared, freed);
  // With scan_clearing off, beams free nothing.
  LocalWindowOptions off;
  off.scan_clearing = false;
  LocalWindow w2(cs, off);
  const std::size_t a2 = w2.addHits({Pose2D{1.4, 0.8, 0.0}}, 0.0);
  EXPECT_EQ(w2.addScan(robot, {}, fan(robot, -0.6, 0.6, 400, 0.75), 0.1).cleared, 0u);
  EXPECT_EQ(w2.hitCells(), a2);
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
  const LocalWindow::ScanUpdate u = w.addScan(robot, {}, fan(robot, -harmonic::kPi, harmonic::kPi, 1440, 3.0), 0.1);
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
  const LocalWindow::ScanUpdate v = w.addScan(north, {}, fan(north, -harmonic::kPi, harmonic::kPi, 1440, 3.0), 0.2);
  EXPECT_EQ(v.cleared, a);
  EXPECT_EQ(w.hitCells(), 0u);
  // The ray traversal itself, against a brute-force oracle: the cells a densely sampled segment
  // visits, in order, the end cell excluded.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-3.0, 23.0);
  for (int trial = 0; trial < 300; ++trial) {
    const double x0 = U(rng), y0 = U(rng), x1 = U(rng), y1 = U(rng);
    std::vector<Cell> got;
    navigation::forEachCellOnRay(x0, y0, x1, y1, 20, 20, [&](const Cell& c) {
      got.push_back(c);
      return true;
    });
    std::vector<Cell> want;
    const Cell end{static_cast<int>(std::floor(x1)), static_cast<int>(std::floor(y1))};
    const int m = 20000;
    for (int i = 0; i <= m; ++i) {
      const double t = static_cast<double>(i) / m;
      const double x = x0 + t * (x1 - x0), y = y0 + t * (y1 - y0);
      const Cell c{static_cast<int>(std::floor(x)), static_cast<int>(std::floor(y))};
      if (c == end) break;
      if (c.x < 0 || c.y < 0 || c.x >= 20 || c.y >= 20) continue;
      if (want.empty() || !(want.back() == c)) want.push_back(c);
    }
    // Corner grazes the sampling may miss: compare as sets of the sampled cells being visited.
    std::size_t j = 0;
    for (const Cell& c : want) {
      while (j < got.size() && !(got[j] == c)) ++j;
      ASSERT_LT(j, got.size()) << "trial " << trial << ": cell (" << c.x << ", " << c.y << ") not visited in order";
    }
    EXPECT_LE(got.size(), want.size() + 2) << "trial " << trial;
    for (const Cell& c : got) {
      EXPECT_TRUE(c.x >= 0 && c.y >= 0 && c.x < 20 && c.y < 20);
      EXPECT_FALSE(c == end) << "trial " << trial;
    }
  }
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
