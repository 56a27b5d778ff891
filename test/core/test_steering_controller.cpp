// The local window's controller (core/navigation/steering_controller.hpp): the arrival latch
// and the turn to the goal's yaw, the twist limits, the progress timeout, the steering command
// on a window field of lse_arena, the approach strategy's open-space test; then the steering
// laws, the approach strategy and the bias modes driving a unicycle through the whole
// LocalWindow (moved here from test_local_window: they test the steering, the window is their
// harness).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "harmonic_nav/core/cspace.hpp"
#include "harmonic_nav/core/navigation/hit_layer.hpp"
#include "harmonic_nav/core/navigation/local_window.hpp"
#include "harmonic_nav/core/navigation/steering_controller.hpp"
#include "harmonic_nav/core/navigation/window_field.hpp"
#include "harmonic_nav/core/sim/kinematics.hpp"
#include "local_window_test_maps.hpp"

using namespace harmonic_nav;
using harmonic_nav_test::cspaceOf;
using navigation::HitLayer;
using navigation::LocalWindow;
using navigation::LocalWindowOptions;
using navigation::NavStatus;
using navigation::NavStep;
using navigation::SteeringController;
using navigation::SteeringControllerOptions;
using navigation::WindowField;

namespace {

// A solved window field around `robot` on lse_arena's C-space with the goal inside.
void solvedField(WindowField& f, const HitLayer& hits, const Pose2D& robot, const Pose2D& goal) {
  f.recentre(robot, hits.info(), [&hits](double x, double y) { return hits.blockedAt(x, y); });
  f.setSubGoal(goal, {}, 0, hits.info());
  for (int i = 0; i < 200 && !f.converged(); ++i) f.solve({0, 50.0});
}

}  // namespace

TEST(SteeringController, ArrivalLatchesWithinTheToleranceUntilTwiceAsFar) {
  SteeringControllerOptions o;
  o.xy_goal_tolerance = 0.1;
  o.yaw_goal_tolerance = 0.1;
  o.heading_gain = 1.0;
  o.min_vel_theta = 0.2;
  SteeringController c(o);
  const Pose2D goal{1.0, 1.0, 0.0};
  EXPECT_FALSE(c.arrive(goal, Pose2D{1.15, 1.0, 0.0}, 0.05).at_goal);
  SteeringController::Arrival a = c.arrive(goal, Pose2D{1.05, 1.0, 0.05}, 0.05);
  EXPECT_TRUE(a.at_goal);
  EXPECT_TRUE(a.reached);
  EXPECT_NEAR(a.distance, 0.05, 1e-12);
  EXPECT_NEAR(a.yaw_error, -0.05, 1e-12);
  EXPECT_EQ(c.lastCommand().vx, 0.0);
  EXPECT_EQ(c.lastCommand().wz, 0.0);
  // Latched: 0.15 m off still counts, with the wrong yaw it turns on the spot toward it.
  a = c.arrive(goal, Pose2D{1.15, 1.0, -1.0}, 0.05);
  EXPECT_TRUE(a.at_goal);
  EXPECT_FALSE(a.reached);
  EXPECT_EQ(a.cmd.vx, 0.0);
  EXPECT_GT(a.cmd.wz, 0.0);
  EXPECT_LE(a.cmd.wz, o.limits.acc_lim_theta * 0.05 + 1e-12)
      << "from rest within the acceleration limit";
  // A small error turns at min_vel_theta (heading_gain * 0.12 < 0.2), the limits allowing.
  SteeringController d(o);
  d.arrive(goal, goal, 1.0);
  a = d.arrive(goal, Pose2D{1.0, 1.0, 0.12}, 1.0);
  EXPECT_NEAR(a.cmd.wz, -0.2, 1e-12);
  // Beyond twice the tolerance the latch is off.
  EXPECT_FALSE(c.arrive(goal, Pose2D{1.25, 1.0, 0.0}, 0.05).at_goal);
  EXPECT_FALSE(c.arrive(goal, Pose2D{1.15, 1.0, 0.0}, 0.05).at_goal);
  // ignore_goal_yaw: reached on position alone; reset() drops the latch.
  o.ignore_goal_yaw = true;
  c.setOptions(o);
  EXPECT_TRUE(c.arrive(goal, Pose2D{1.05, 1.0, 2.0}, 0.05).reached);
  c.reset();
  EXPECT_FALSE(c.arrive(goal, Pose2D{1.15, 1.0, 0.0}, 0.05).at_goal);
}

TEST(SteeringController, CommandsKeepTheVelocityAndAccelerationLimitsWithoutReversing) {
  SteeringControllerOptions o;
  o.limits.max_vel_x = 0.4;
  o.limits.max_vel_theta = 1.5;
  SteeringController c(o);
  sim::Twist2D want;
  want.vx = 10.0;
  want.wz = -10.0;
  sim::Twist2D got = c.limit(want, 0.1);
  EXPECT_NEAR(got.vx, o.limits.acc_lim_x * 0.1, 1e-12);
  EXPECT_NEAR(got.wz, -o.limits.acc_lim_theta * 0.1, 1e-12);
  for (int i = 0; i < 50; ++i) got = c.limit(want, 0.1);
  EXPECT_NEAR(got.vx, 0.4, 1e-12);
  EXPECT_NEAR(got.wz, -1.5, 1e-12);
  // Backwards is not allowed (min_vel_x 0): it brakes to 0.
  want.vx = -1.0;
  for (int i = 0; i < 50; ++i) got = c.limit(want, 0.1);
  EXPECT_EQ(got.vx, 0.0);
  // stop(): the next command starts from rest.
  c.stop();
  got = c.limit(sim::Twist2D{}, 0.1);
  EXPECT_EQ(got.vx, 0.0);
  EXPECT_EQ(got.wz, 0.0);
}

TEST(SteeringController, NoProgressWhenTheRemainingPathDoesNotShrinkInTime) {
  SteeringControllerOptions o;
  o.progress_distance = 0.1;
  o.progress_timeout = 2.0;
  SteeringController c(o);
  c.restartProgress(5.0, 0.0);
  EXPECT_TRUE(c.progress(4.95, 1.0)) << "not shrunk enough, but in time";
  EXPECT_TRUE(c.progress(4.95, 2.0));
  EXPECT_FALSE(c.progress(4.95, 2.1));
  EXPECT_TRUE(c.timedOut(2.1));
  // Shrunk by more than progress_distance: the clock starts again.
  EXPECT_TRUE(c.progress(4.8, 2.2));
  EXPECT_TRUE(c.progress(4.8, 4.1));
  EXPECT_FALSE(c.progress(4.8, 4.3));
  // A shorter path lowers the mark, not the clock.
  c.restartProgress(5.0, 0.0);
  c.notePath(3.0);
  EXPECT_TRUE(c.progress(2.95, 1.0));
  EXPECT_FALSE(c.progress(2.95, 2.5));
  EXPECT_TRUE(c.progress(2.85, 2.5));
  // Without a timeout: never.
  o.progress_timeout = 0.0;
  c.setOptions(o);
  EXPECT_FALSE(c.timedOut(1e9));
  EXPECT_TRUE(c.progress(100.0, 1e9));
}

TEST(SteeringController, SteersDownTheFieldAndTurnsOnTheSpotWhenFacingAway) {
  const CSpace cs = cspaceOf(0.15, 0.05);
  const HitLayer hits(cs);
  const Pose2D robot{1.0, 0.8, 0.0}, goal{1.8, 0.8, 0.0};
  for (const steering::Law law :
       {steering::Law::kSteepestDescent, steering::Law::kModifiedNewton}) {
    navigation::WindowFieldOptions fo;
    fo.steering_law = law;
    WindowField f(fo);
    solvedField(f, hits, robot, goal);
    ASSERT_TRUE(f.converged());
    SteeringControllerOptions o;
    o.steering_law = law;
    o.limits.max_vel_x = 0.4;
    SteeringController c(o);
    // Facing the goal, no acceleration limit to speak of (dt 10 s): full speed along the field,
    // which runs east here.
    SteeringController::Steer s = c.steer(goal, robot, f, hits, 10.0);
    ASSERT_TRUE(s.reaches) << steering::toString(law);
    EXPECT_LT(std::abs(s.heading), 0.2) << steering::toString(law);
    EXPECT_NEAR(s.cmd.vx, 0.4 * std::cos(s.heading), 1e-9);
    EXPECT_NEAR(s.cmd.wz, o.heading_gain * s.heading, 1e-9);
    EXPECT_EQ(s.approach_phase, steering::ApproachPhase::kNoBias);
    // Near the goal it slows down (slowdown_distance 0.3 m).
    c.reset();
    const Pose2D close{1.65, 0.8, 0.0};
    s = c.steer(goal, close, f, hits, 10.0);
    ASSERT_TRUE(s.reaches);
    EXPECT_NEAR(s.cmd.vx, 0.4 * std::cos(s.heading) * 0.15 / o.slowdown_distance, 1e-6);
    // Facing west: beyond turn_in_place_angle, it turns without driving.
    c.reset();
    s = c.steer(goal, Pose2D{robot.x, robot.y, harmonic::kPi}, f, hits, 10.0);
    ASSERT_TRUE(s.reaches);
    EXPECT_EQ(s.cmd.vx, 0.0);
    EXPECT_NE(s.cmd.wz, 0.0);
    // Where the field does not reach (outside the window): no heading, it brakes.
    s = c.steer(goal, Pose2D{-3.0, 0.8, 0.0}, f, hits, 0.05);
    EXPECT_FALSE(s.reaches);
    EXPECT_EQ(s.cmd.vx, 0.0);
  }
}

TEST(SteeringController, OpenSpaceNeedsRangeLineOfSightAndClearance) {
  const CSpace cs = cspaceOf(0.15, 0.05);
  HitLayer hits(cs);
  const Pose2D goal{1.8, 0.8, 0.0};
  const steering::Vec2 q(1.0, 0.8);
  SteeringControllerOptions o;
  SteeringController c(o);
  EXPECT_TRUE(c.openSpace(goal, q, hits));
  o.sensor_range = 0.5;  // the goal 0.8 m away
  c.setOptions(o);
  EXPECT_FALSE(c.openSpace(goal, q, hits));
  o = SteeringControllerOptions();
  o.approach_clearance = 10.0;  // no room to turn anywhere
  c.setOptions(o);
  EXPECT_FALSE(c.openSpace(goal, q, hits));
  // lse_arena's wall at y 1.45..1.5 (x < 0.8): a goal behind it is not in line of sight, one on
  // this side is (the clearance test off).
  o = SteeringControllerOptions();
  o.approach_clearance = 0.0;
  c.setOptions(o);
  EXPECT_TRUE(c.openSpace(Pose2D{0.5, 1.0, 0.0}, steering::Vec2(0.5, 1.2), hits));
  EXPECT_FALSE(c.openSpace(Pose2D{0.5, 1.75, 0.0}, steering::Vec2(0.5, 1.2), hits))
      << "behind a wall";
  c.setOptions(SteeringControllerOptions());
  hits.add({Pose2D{1.4, 0.8, 0.0}}, 0.0);
  EXPECT_FALSE(c.openSpace(goal, q, hits)) << "a laser hit in the line of sight";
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

// The unicycle of test_local_window's tests (0.4 m/s, 1.5 rad/s, acceleration limits) driven by the
// window.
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
    if (std::hypot(pose.x - d.track.back().x, pose.y - d.track.back().y) > 1e-4)
      d.track.push_back(pose);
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
      const std::string what = "from (" + std::to_string(start.x) + ", " + std::to_string(start.y) +
                               ") to yaw " + std::to_string(yaw);
      ASSERT_EQ(plain.last.status, NavStatus::kReached) << what << ": " << plain.last.summary;
      ASSERT_EQ(appr.last.status, NavStatus::kReached) << what << ": " << appr.last.summary;
      EXPECT_FALSE(plain.collided || appr.collided) << what;
      const double e_plain =
          std::abs(sim::wrapAngle(plain.headingError() - yaw)) * 180 / harmonic::kPi;
      const double e_appr =
          std::abs(sim::wrapAngle(appr.headingError() - yaw)) * 180 / harmonic::kPi;
      std::printf(
          "approach %s: heading error plain %.1f deg, approach %.1f deg, path %zu vs %zu poses\n",
          what.c_str(), e_plain, e_appr, plain.track.size(), appr.track.size());
      EXPECT_LE(e_appr, 10.0) << what;
      EXPECT_GE(e_plain, 30.0) << what;
    }
}

TEST(LocalWindowSteering, ModifiedNewtonReachesTheGoalsWithoutCollision) {
  LocalWindowOptions o = unicycleOptions();
  o.steering_law = steering::Law::kModifiedNewton;
  const Pose2D goal{1.0, 2.4, harmonic::kPi / 2};
  for (const Pose2D& start :
       std::vector<Pose2D>{{0.5, 0.5, 0.0}, {3.5, 0.4, harmonic::kPi}, {2.5, 1.1, -1.0}}) {
    const Drive d = drive(o, start, goal);
    EXPECT_EQ(d.last.status, NavStatus::kReached)
        << "from (" << start.x << ", " << start.y << "): " << d.last.summary;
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

namespace {
double trackLength(const std::vector<Pose2D>& t) {
  double l = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i)
    l += std::hypot(t[i].x - t[i - 1].x, t[i].y - t[i - 1].y);
  return l;
}
}  // namespace

TEST(LocalWindowSteering, ApproachInEightDirectionsReachesEveryGoalWithoutCollision) {
  // The table of docs/steering.md "local planner": lse_arena's south room, (0.5, 0.6) ->
  // (2.5, 0.75), each compass heading required. The room is 1 m of C-space across, so N and S
  // (arriving across it) are where the strategy has no room; every goal is still reached.
  const Pose2D start{0.5, 0.6, 0.0};
  std::printf(
      "| approach | plain err [deg] | strategy err [deg] | plain path [m] | strategy path [m] |\n");
  std::printf("|---|---|---|---|---|\n");
  for (const steering::Preposition p : steering::compassPrepositions()) {
    const double yaw = steering::compassHeading(p);
    const Pose2D goal{2.5, 0.75, yaw};
    LocalWindowOptions o = unicycleOptions();
    const Drive plain = drive(o, start, goal);
    o.approach = true;
    const Drive appr = drive(o, start, goal);
    EXPECT_EQ(plain.last.status, NavStatus::kReached)
        << steering::toString(p) << ": " << plain.last.summary;
    EXPECT_EQ(appr.last.status, NavStatus::kReached)
        << steering::toString(p) << ": " << appr.last.summary;
    EXPECT_FALSE(plain.collided || appr.collided) << steering::toString(p);
    std::printf("| %s | %.1f | %.1f | %.2f | %.2f |\n", steering::toString(p),
                sim::wrapAngle(plain.headingError() - yaw) * 180 / harmonic::kPi,
                sim::wrapAngle(appr.headingError() - yaw) * 180 / harmonic::kPi,
                trackLength(plain.track), trackLength(appr.track));
  }
}

TEST(LocalWindowSteering, NewtonAndSteepestPathFigures) {
  // Path length, total turning and zig-zag of the unicycle's true track with each law (printed
  // for docs/steering.md); both reach the goal.
  const Pose2D goal{1.0, 2.4, harmonic::kPi / 2};
  for (const Pose2D& start :
       std::vector<Pose2D>{{0.5, 0.5, 0.0}, {3.5, 0.4, harmonic::kPi}, {2.5, 1.1, -1.0}}) {
    for (const steering::Law law :
         {steering::Law::kSteepestDescent, steering::Law::kModifiedNewton}) {
      LocalWindowOptions o = unicycleOptions();
      o.steering_law = law;
      const Drive d = drive(o, start, goal);
      EXPECT_EQ(d.last.status, NavStatus::kReached) << d.last.summary;
      std::vector<steering::Vec2> pts;
      for (std::size_t i = 0; i < d.track.size(); i += 4)
        pts.emplace_back(d.track[i].x, d.track[i].y);  // 4 poses ~ 0.08 m
      const steering::PathMetrics m = steering::measurePath(pts, 0.01);
      std::printf("| (%.1f, %.1f) | %s | %.2f | %.0f | %d |\n", start.x, start.y,
                  steering::toString(law), trackLength(d.track),
                  m.total_turning * 180 / harmonic::kPi, m.zigzag);
    }
  }
}

