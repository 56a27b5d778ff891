// The local planner's threads without ROS: LocalWindow and its solver driven from several
// threads exactly as local_planner_node.cpp drives them (one mutex around every call; the solver
// thread solves in budgeted slices while the window has an unconverged goal; the control loop
// steps and integrates a unicycle, and gives a new goal at each arrival; scans with a moving
// obstacle arrive and clear; the visualisation reads the field), for 3 s on the real lse_arena
// map. scripts/test
// runs it under ThreadSanitizer (build/tsan), where any data race fails the run; in the plain
// build it checks that the threaded loop still drives the robot towards the goal without
// touching an obstacle.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "harmonic_nav/core/cspace.hpp"
#include "harmonic_nav/core/map_io.hpp"
#include "harmonic_nav/core/navigation/local_window.hpp"
#include "harmonic_nav/core/sim/kinematics.hpp"
#include "harmonic_nav/core/sim/raycast.hpp"

using namespace harmonic_nav;
using navigation::LocalWindow;
using navigation::LocalWindowOptions;
using navigation::NavStatus;
using navigation::NavStep;

namespace {

OccupancyGrid arena() {
  return loadMap(std::string(HARMONIC_NAV_SOURCE_DIR) + "/maps/lse_arena/lse_arena.yaml").grid;
}

/// The static map with a disc of `radius` [m] at (x, y) marked occupied.
OccupancyGrid withDisc(const OccupancyGrid& base, double x, double y, double radius) {
  OccupancyGrid g = base;
  const GridInfo& gi = g.info();
  for (int cy = 0; cy < gi.height; ++cy)
    for (int cx = 0; cx < gi.width; ++cx) {
      const Pose2D c = gi.cellCentre(Cell{cx, cy});
      if (std::hypot(c.x - x, c.y - y) <= radius) g(cx, cy) = 100;
    }
  return g;
}

}  // namespace

TEST(LocalWindowThreads, SolverControlAndScansInThreadsAsTheNodeRunsThem) {
  const OccupancyGrid map = arena();
  CSpaceOptions co;
  co.robot_radius = 0.15;
  co.tolerance = 0.05;
  const CSpace plan = buildCSpace(map, co);
  co.tolerance = 0.0;
  const CSpace truth = buildCSpace(map, co);  // the robot's disc touches no obstacle cell

  LocalWindowOptions o;
  o.limits.max_vel_x = 0.4;
  std::mutex mutex;  // the node's mutex_: every call on the window holds it
  LocalWindow window(plan, o);
  const Pose2D goal{1.0, 2.4, 1.5707963};
  Pose2D pose{0.5, 0.5, 0.0};
  double t = 0.0;  // simulated time [s], advanced by the control loop
  {
    std::lock_guard<std::mutex> lock(mutex);
    const NavStep s = window.setGoal(goal, pose, t);
    ASSERT_EQ(s.status, NavStatus::kRunning) << s.summary;
  }
  const double start_distance = std::hypot(goal.x - pose.x, goal.y - pose.y);

  std::atomic<bool> running{true};
  std::atomic<int> solves{0}, steps{0}, scans{0}, reads{0}, collisions{0};
  int reached = 0;  // goals reached (the robot then drives back to the other end)
  double closest = start_distance;
  const Pose2D ends[2] = {goal, Pose2D{0.5, 0.5, 0.0}};

  // The solver thread (HarmonicController::solverLoop).
  std::thread solver([&] {
    while (running) {
      bool worked = false;
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (window.hasGoal() && !window.converged()) {
          harmonic::Budget b;
          b.time_ms = 5.0;
          window.solve(b);
          worked = true;
          ++solves;
        }
      }
      if (!worked) std::this_thread::sleep_for(std::chrono::milliseconds(2));
      else std::this_thread::yield();
    }
  });

  // Scans (HarmonicController::onScan): the static map and a disc that moves east-west across
  // the arena's south part, hits and no-return beams, at 20 Hz of simulated time.
  std::thread scanner([&] {
    sim::LaserOptions lo;
    lo.range_max = 4.0;
    while (running) {
      Pose2D laser;
      double now = 0.0;
      {
        std::lock_guard<std::mutex> lock(mutex);
        laser = pose;
        now = t;
      }
      const double ox = 2.6 + 0.5 * std::sin(now);
      const OccupancyGrid seen = withDisc(map, ox, 0.45, 0.12);
      const sim::ScanResult r = sim::simulateScan(seen, laser, lo);
      std::vector<Pose2D> hits, misses;
      for (int i = 0; i < lo.num_beams; ++i) {
        const double a = laser.yaw + lo.angle_min + i * lo.angleIncrement();
        const double range = r.ranges[static_cast<std::size_t>(i)];
        const double d = std::isfinite(range) ? range : lo.range_max;
        (std::isfinite(range) ? hits : misses)
            .push_back(Pose2D{laser.x + d * std::cos(a), laser.y + d * std::sin(a), 0.0});
      }
      {
        std::lock_guard<std::mutex> lock(mutex);
        window.addScan(laser, hits, misses, t);
        ++scans;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  });

  // The visualisation (HarmonicController::publishVisualization): reads the field and the plan.
  std::thread viewer([&] {
    while (running) {
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (window.windowValid()) {
          const Grid<double>& f = window.logField();
          volatile double sum = 0.0;
          for (std::size_t i = 0; i < f.size(); i += 97) sum = sum + f[i];
          (void)sum;
          (void)window.localPlan(pose);
          ++reads;
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });

  // The control loop (HarmonicController::computeCommand at controller_frequency) in this
  // thread: step, limit and integrate the unicycle, check for collision with the true map.
  const double dt = 0.05;
  sim::Twist2D vel;
  const auto wall0 = std::chrono::steady_clock::now();
  const auto wall_limit = std::chrono::seconds(3);  // the threads run together this long
  while (std::chrono::steady_clock::now() - wall0 < wall_limit) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      const NavStep s = window.step(pose, t, dt);
      ++steps;
      if (s.status == NavStatus::kReached) {
        ++reached;
        const NavStep n = window.setGoal(ends[reached % 2], pose, t);  // a new goal while solving
        EXPECT_EQ(n.status, NavStatus::kRunning) << n.summary;
      } else {
        EXPECT_TRUE(s.status == NavStatus::kRunning || s.status == NavStatus::kWaiting)
            << s.summary;
        vel = sim::limitTwist(s.cmd, vel, o.limits, dt);
        pose = sim::integrate(pose, vel, dt);
        t += dt;
        const GridInfo& gi = truth.cls.info();
        Cell c;
        if (!gi.worldToCell(pose.x, pose.y, c) || !truth.isFree(c)) ++collisions;
        if (reached == 0) closest = std::min(closest, std::hypot(goal.x - pose.x, goal.y - pose.y));
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  running = false;
  solver.join();
  scanner.join();
  viewer.join();

  EXPECT_GT(solves.load(), 0);
  EXPECT_GT(scans.load(), 0);
  EXPECT_GT(reads.load(), 0);
  EXPECT_GT(steps.load(), 0);
  EXPECT_EQ(collisions.load(), 0);
  // The threads really ran together: the robot moved towards the goal (reached it, or at least
  // 0.3 m closer: under ThreadSanitizer the loop runs several times slower).
  EXPECT_TRUE(reached > 0 || closest < start_distance - 0.3)
      << reached << " goals reached, closest " << closest << " m of " << start_distance << " m, "
      << steps << " steps, " << solves << " solves, " << scans << " scans";
}
