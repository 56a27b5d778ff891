// The trivial straight-line follower in closed loop with the simulated base's kinematics.
#include "harmonic_nav/core/control/loop_stats.hpp"
#include "harmonic_nav/core/control/straight_line.hpp"
#include "harmonic_nav/core/sim/sim_base.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <random>
#include <vector>

using namespace harmonic_nav;
using namespace harmonic_nav::control;

namespace {

struct DriveOutcome {
  bool reached = false;
  double time = 0.0;
  double path_length = 0.0;
  Pose2D final_pose;
};

// Closed loop: follower at 20 Hz, base integrated at 100 Hz with acceleration limits.
DriveOutcome drive(const Pose2D& start, const Pose2D& goal, const StraightLineOptions& o,
                   double max_time = 60.0) {
  sim::SimBaseOptions so;
  so.kinematics.max_vel_x = 0.5;
  so.kinematics.max_vel_theta = 1.5;
  sim::SimBase base(so, start);
  StraightLineFollower f(o);
  f.setGoal(goal);
  base.step(0.0);
  DriveOutcome r;
  Pose2D last = start;
  for (int i = 1; i * 0.01 <= max_time; ++i) {
    const double t = i * 0.01;
    if (i % 5 == 0) {
      const FollowCommand c = f.update(base.truePose());
      if (c.status == FollowStatus::kReached) {
        r.reached = true;
        r.time = t;
        break;
      }
      base.command(c.cmd, t);
    }
    base.step(t);
    r.path_length += std::hypot(base.truePose().x - last.x, base.truePose().y - last.y);
    last = base.truePose();
  }
  r.final_pose = base.truePose();
  return r;
}
}  // namespace

TEST(StraightLineFollower, ReachesRandomGoalsWithinTolerancesAlongNearlyStraightPaths) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  StraightLineOptions o;
  for (int k = 0; k < 40; ++k) {
    const Pose2D start{u(rng) * 3, u(rng) * 3, u(rng) * kPi};
    const Pose2D goal{u(rng) * 3, u(rng) * 3, u(rng) * kPi};
    const DriveOutcome r = drive(start, goal, o);
    ASSERT_TRUE(r.reached) << "goal " << k;
    // Stopped inside the tolerances (the last command before kReached may coast a few mm).
    EXPECT_LE(std::hypot(r.final_pose.x - goal.x, r.final_pose.y - goal.y),
              o.xy_goal_tolerance + 0.02)
        << k;
    EXPECT_LE(std::abs(sim::wrapAngle(r.final_pose.yaw - goal.yaw)), o.yaw_goal_tolerance + 0.05)
        << k;
    // Straight: the path is not much longer than the straight line.
    const double straight = std::hypot(goal.x - start.x, goal.y - start.y);
    EXPECT_LE(r.path_length, 1.1 * straight + 0.05) << k;
  }
}

TEST(StraightLineFollower, TurnsFirstWhenTheGoalIsBehind) {
  StraightLineFollower f;
  f.setGoal(Pose2D{-2.0, 0.0, 0.0});
  const FollowCommand c = f.update(Pose2D{0, 0, 0});
  EXPECT_EQ(c.status, FollowStatus::kTurningToGoal);
  EXPECT_EQ(c.cmd.vx, 0.0);
  EXPECT_NEAR(std::abs(c.cmd.wz), f.options().max_vel_theta, 1e-12);
  EXPECT_NEAR(c.distance, 2.0, 1e-12);
}

TEST(StraightLineFollower, AtThePositionItOnlyTurnsThenReports) {
  StraightLineFollower f;
  f.setGoal(Pose2D{1.0, 1.0, kPi / 2});
  FollowCommand c = f.update(Pose2D{1.05, 1.0, 0.0});
  EXPECT_EQ(c.status, FollowStatus::kTurningToHeading);
  EXPECT_EQ(c.cmd.vx, 0.0);
  EXPECT_GT(c.cmd.wz, 0.0);
  // Drifting just outside the xy tolerance while turning does not restart the approach.
  c = f.update(Pose2D{1.12, 1.0, 1.0});
  EXPECT_EQ(c.status, FollowStatus::kTurningToHeading);
  c = f.update(Pose2D{1.12, 1.0, kPi / 2 - 0.05});
  EXPECT_EQ(c.status, FollowStatus::kReached);
  EXPECT_EQ(c.cmd.wz, 0.0);
  // A small heading error still turns at min_vel_theta (no stall).
  f.setGoal(Pose2D{1.12, 1.0, kPi / 2 + 0.15});
  c = f.update(Pose2D{1.12, 1.0, kPi / 2});
  EXPECT_NEAR(c.cmd.wz, 2.0 * 0.15, 1e-12);
  StraightLineOptions slow;
  slow.heading_gain = 0.5;
  StraightLineFollower g(slow);
  g.setGoal(Pose2D{0, 0, 0.12});
  EXPECT_NEAR(g.update(Pose2D{0, 0, 0}).cmd.wz, slow.min_vel_theta, 1e-12);
}

TEST(StraightLineFollower, OptionsValidateNameTheField) {
  StraightLineOptions o;
  o.xy_goal_tolerance = 0.0;
  try {
    o.validate();
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("xy_goal_tolerance"), std::string::npos);
  }
  o = StraightLineOptions();
  o.min_vel_theta = 5.0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
}

TEST(StraightLineFollower, SetOptionsValidatesAndKeepsTheGoal) {
  StraightLineFollower f;
  f.setGoal(Pose2D{2.0, 0.0, 0.0});
  StraightLineOptions o;
  o.max_vel_x = 0.05;
  f.setOptions(o);
  EXPECT_EQ(f.goal().x, 2.0);
  const FollowCommand c = f.update(Pose2D{0, 0, 0});
  EXPECT_EQ(c.status, FollowStatus::kDriving);
  EXPECT_NEAR(c.cmd.vx, 0.05, 1e-12);
  o.max_vel_x = -1.0;
  EXPECT_THROW(f.setOptions(o), std::invalid_argument);
  EXPECT_EQ(f.options().max_vel_x, 0.05);
}

// LoopStats against a direct two-pass computation over the same periods.
TEST(LoopStats, MatchesTwoPassStatistics) {
  std::mt19937 rng(8);
  std::normal_distribution<double> jitter(0.0, 0.004);
  LoopStats s;
  std::vector<double> ticks;
  double t = 100.0;
  for (int i = 0; i < 500; ++i) {
    ticks.push_back(t);
    s.tick(t);
    s.work(0.001 * (i % 7));
    t += 0.05 + jitter(rng);
  }
  std::vector<double> p;
  for (std::size_t i = 1; i < ticks.size(); ++i) p.push_back(ticks[i] - ticks[i - 1]);
  double mean = 0, var = 0;
  for (double v : p) mean += v;
  mean /= p.size();
  for (double v : p) var += (v - mean) * (v - mean);
  var /= (p.size() - 1);
  EXPECT_EQ(s.periods(), p.size());
  EXPECT_NEAR(s.meanPeriod(), mean, 1e-12);
  EXPECT_NEAR(s.rate(), 1.0 / mean, 1e-9);
  EXPECT_NEAR(s.periodStddev(), std::sqrt(var), 1e-12);
  EXPECT_EQ(s.maxPeriod(), *std::max_element(p.begin(), p.end()));
  EXPECT_EQ(s.minPeriod(), *std::min_element(p.begin(), p.end()));
  EXPECT_NEAR(s.meanWork(), 0.001 * 3.0, 2e-5);  // (0+1+...+6)/7 ms, 500 cycles
  EXPECT_NEAR(s.maxWork(), 0.006, 1e-15);
  s.reset();
  EXPECT_EQ(s.periods(), 0u);
  EXPECT_EQ(s.rate(), 0.0);
}
