// Kinematics of the simulated base: limits, exact integration (against closed forms and a fine
// numerical integration), and the SimBase's drive, timeout, drift and re-localisation.
#include "harmonic_nav/core/sim/kinematics.hpp"
#include "harmonic_nav/core/sim/sim_base.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace harmonic_nav;
using namespace harmonic_nav::sim;

namespace {

// Reference: integrate the constant body twist with many tiny Euler steps.
Pose2D integrateFine(Pose2D p, const Twist2D& v, double dt, int steps) {
  const double h = dt / steps;
  for (int i = 0; i < steps; ++i) {
    const double yaw = p.yaw + 0.5 * v.wz * h;  // midpoint heading
    p.x += (std::cos(yaw) * v.vx - std::sin(yaw) * v.vy) * h;
    p.y += (std::sin(yaw) * v.vx + std::cos(yaw) * v.vy) * h;
    p.yaw += v.wz * h;
  }
  p.yaw = wrapAngle(p.yaw);
  return p;
}
}  // namespace

TEST(Kinematics, ClampsToVelocityLimitsAndDropsSidewaysForDifferential) {
  KinematicsOptions o;
  o.max_vel_x = 0.5;
  o.min_vel_x = -0.2;
  o.max_vel_y = 0.3;
  o.max_vel_theta = 1.0;
  Twist2D t = clampVelocity({2.0, 1.0, -5.0}, o);
  EXPECT_DOUBLE_EQ(t.vx, 0.5);
  EXPECT_DOUBLE_EQ(t.vy, 0.0);
  EXPECT_DOUBLE_EQ(t.wz, -1.0);
  t = clampVelocity({-1.0, 0.0, 0.4}, o);
  EXPECT_DOUBLE_EQ(t.vx, -0.2);
  EXPECT_DOUBLE_EQ(t.wz, 0.4);
  o.model = DriveModel::kHolonomic;
  t = clampVelocity({0.1, -1.0, 0.0}, o);
  EXPECT_DOUBLE_EQ(t.vx, 0.1);
  EXPECT_DOUBLE_EQ(t.vy, -0.3);
  t = clampVelocity({std::nan(""), 0.1, INFINITY}, o);
  EXPECT_DOUBLE_EQ(t.vx, 0.0);
  EXPECT_DOUBLE_EQ(t.wz, 0.0);
}

TEST(Kinematics, AccelerationLimitBoundsEachStepAndReachesTarget) {
  KinematicsOptions o;
  o.acc_lim_x = 1.0;
  o.acc_lim_theta = 2.0;
  Twist2D v;
  const Twist2D cmd{0.5, 0.0, 1.0};
  const double dt = 0.01;
  for (int i = 1; i <= 100; ++i) {
    const Twist2D n = limitTwist(cmd, v, o, dt);
    EXPECT_LE(std::abs(n.vx - v.vx), o.acc_lim_x * dt + 1e-12);
    EXPECT_LE(std::abs(n.wz - v.wz), o.acc_lim_theta * dt + 1e-12);
    v = n;
    if (i == 20) {
      EXPECT_NEAR(v.vx, 0.2, 1e-12);  // still ramping: 1 m/s^2 * 0.2 s
      EXPECT_NEAR(v.wz, 0.4, 1e-12);
    }
  }
  EXPECT_NEAR(v.vx, 0.5, 1e-12);
  EXPECT_NEAR(v.wz, 1.0, 1e-12);
}

TEST(Kinematics, IntegrateMatchesClosedForms) {
  // Straight line.
  Pose2D p = integrate({1.0, 2.0, kPi / 2}, {0.2, 0.0, 0.0}, 1.0);
  EXPECT_NEAR(p.x, 1.0, 1e-12);
  EXPECT_NEAR(p.y, 2.2, 1e-12);
  // Pure rotation in place.
  p = integrate({0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}, kPi / 2);
  EXPECT_NEAR(p.x, 0.0, 1e-12);
  EXPECT_NEAR(p.y, 0.0, 1e-12);
  EXPECT_NEAR(p.yaw, kPi / 2, 1e-12);
  // Half a circle of radius v/w = 1 ends 2 m to the left, heading back.
  p = integrate({0.0, 0.0, 0.0}, {1.0, 0.0, 1.0}, kPi);
  EXPECT_NEAR(p.x, 0.0, 1e-12);
  EXPECT_NEAR(p.y, 2.0, 1e-12);
  EXPECT_NEAR(std::abs(p.yaw), kPi, 1e-12);
}

TEST(Kinematics, IntegrateMatchesFineNumericalIntegration) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 50; ++k) {
    const Pose2D start{u(rng) * 5, u(rng) * 5, u(rng) * kPi};
    const Twist2D v{u(rng), u(rng), u(rng) * 2.0};
    const double dt = 0.5 + 0.5 * (u(rng) + 1.0);
    const Pose2D a = integrate(start, v, dt);
    const Pose2D b = integrateFine(start, v, dt, 20000);
    EXPECT_NEAR(a.x, b.x, 1e-7);
    EXPECT_NEAR(a.y, b.y, 1e-7);
    EXPECT_NEAR(wrapAngle(a.yaw - b.yaw), 0.0, 1e-9);
  }
  // The tiny-angle series agrees with the exact form near wz = 0.
  const Pose2D s = integrate({0, 0, 0.3}, {0.7, -0.2, 1e-10}, 1.0);
  const Pose2D f = integrateFine({0, 0, 0.3}, {0.7, -0.2, 1e-10}, 1.0, 10);
  EXPECT_NEAR(s.x, f.x, 1e-12);
  EXPECT_NEAR(s.y, f.y, 1e-12);
}

TEST(Kinematics, ComposeAndInverseAreRigidTransforms) {
  const Pose2D a{1.0, -2.0, 0.7}, b{0.3, 0.4, -2.0};
  const Pose2D id = compose(a, inverse(a));
  EXPECT_NEAR(id.x, 0.0, 1e-12);
  EXPECT_NEAR(id.y, 0.0, 1e-12);
  EXPECT_NEAR(id.yaw, 0.0, 1e-12);
  const Pose2D back = compose(inverse(a), compose(a, b));
  EXPECT_NEAR(back.x, b.x, 1e-12);
  EXPECT_NEAR(back.y, b.y, 1e-12);
  EXPECT_NEAR(back.yaw, b.yaw, 1e-12);
  EXPECT_NEAR(wrapAngle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrapAngle(-kPi / 2 - 4 * kPi), -kPi / 2, 1e-12);
}

TEST(Kinematics, OptionsValidateNameTheField) {
  KinematicsOptions o;
  o.acc_lim_x = 0.0;
  try {
    o.validate();
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("acc_lim_x"), std::string::npos) << e.what();
  }
  o = KinematicsOptions();
  o.min_vel_x = 0.1;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  EXPECT_EQ(driveModelFromString("holonomic"), DriveModel::kHolonomic);
  EXPECT_EQ(driveModelFromString("diff"), DriveModel::kDifferential);
  EXPECT_THROW(driveModelFromString("car"), std::invalid_argument);
}

// Drive straight for 1 s at 0.2 m/s (acceleration 1 m/s^2): the ramps up and down cancel, so
// the base stops after exactly 0.2 m (a trapezoid of area 0.2).
TEST(SimBase, DrivesStraightTheCommandedDistance) {
  SimBaseOptions o;
  o.kinematics.acc_lim_x = 1.0;
  SimBase base(o, Pose2D{1.0, 1.0, 0.0});
  const double dt = 0.01;
  base.step(0.0);
  for (int i = 1; i <= 200; ++i) {
    const double t = i * dt;
    if (t <= 1.0 + 1e-9) base.command({0.2, 0.0, 0.0}, t);
    else base.command({0.0, 0.0, 0.0}, t);
    base.step(t);
  }
  EXPECT_NEAR(base.truePose().x, 1.2, 1e-9);
  EXPECT_NEAR(base.truePose().y, 1.0, 1e-12);
  EXPECT_NEAR(base.odomPose().x, 0.2, 1e-9);
  EXPECT_DOUBLE_EQ(base.velocity().vx, 0.0);
  // No drift: the estimate is the truth.
  EXPECT_NEAR(base.estimatedPose().x, base.truePose().x, 1e-12);
}

TEST(SimBase, RotatesInPlaceAndStopsWhenCommandsTimeOut) {
  SimBaseOptions o;
  o.kinematics.acc_lim_theta = 100.0;
  o.cmd_timeout = 0.5;
  SimBase base(o);
  base.step(0.0);
  base.command({0.0, 0.0, 1.0}, 0.0);  // one command only
  for (int i = 1; i <= 200; ++i) base.step(i * 0.01);
  // Turns at 1 rad/s while the command is fresh (0.5 s, plus ramps of 0.01 s), then stops.
  EXPECT_NEAR(base.truePose().yaw, 0.5, 0.011);
  EXPECT_NEAR(base.truePose().x, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(base.velocity().wz, 0.0);
}

TEST(SimBase, HolonomicBaseMovesSideways) {
  SimBaseOptions o;
  o.kinematics.model = DriveModel::kHolonomic;
  o.kinematics.acc_lim_y = 1000.0;
  SimBase base(o, Pose2D{0, 0, kPi / 2});
  base.step(0.0);
  for (int i = 1; i <= 100; ++i) {
    base.command({0.0, 0.3, 0.0}, i * 0.01);
    base.step(i * 0.01);
  }
  // Body +y is map -x when facing north.
  EXPECT_NEAR(base.truePose().x, -0.3, 0.002);
  EXPECT_NEAR(base.truePose().y, 0.0, 1e-9);
}

TEST(SimBase, DriftSeparatesEstimateFromTruthUntilRelocalised) {
  SimBaseOptions o;
  o.kinematics.acc_lim_x = 1000.0;
  o.drift.linear_scale_error = 0.1;
  SimBase base(o, Pose2D{2.0, 0.0, 0.0});
  base.step(0.0);
  for (int i = 1; i <= 200; ++i) {
    base.command({0.5, 0.0, 0.0}, i * 0.01);
    base.step(i * 0.01);
  }
  EXPECT_NEAR(base.truePose().x, 3.0, 0.01);
  // The odometry over-counts by 10 %.
  EXPECT_NEAR(base.odomPose().x, 1.1 * (base.truePose().x - 2.0), 1e-9);
  EXPECT_NEAR(base.estimatedPose().x - base.truePose().x, 0.1 * (base.truePose().x - 2.0), 1e-9);
  base.relocalize();
  EXPECT_NEAR(base.estimatedPose().x, base.truePose().x, 1e-12);
  EXPECT_NEAR(base.estimatedPose().y, base.truePose().y, 1e-12);
}

TEST(SimBase, PeriodicRelocalisationBoundsTheError) {
  SimBaseOptions o;
  o.kinematics.acc_lim_x = 1000.0;
  o.kinematics.acc_lim_theta = 1000.0;
  o.drift.angular_bias = 0.05;
  o.drift.linear_noise = 0.05;
  o.relocalization_period = 1.0;
  SimBase base(o);
  base.step(0.0);
  double worst = 0.0;
  int relocs = 0;
  for (int i = 1; i <= 1000; ++i) {
    base.command({0.4, 0.0, 0.3}, i * 0.01);
    const StepResult r = base.step(i * 0.01);
    relocs += r.relocalized;
    const Pose2D e = base.estimatedPose(), t = base.truePose();
    worst = std::max(worst, std::hypot(e.x - t.x, e.y - t.y));
    if (r.relocalized) {
      EXPECT_NEAR(std::hypot(e.x - t.x, e.y - t.y), 0.0, 1e-9);
    }
  }
  EXPECT_EQ(relocs, 10);
  EXPECT_GT(worst, 1e-4);  // it did drift
  EXPECT_LT(worst, 0.05);  // but never for more than a second
}

TEST(SimBase, CollisionStopsTheBaseAtTheWallAndLatches) {
  // 3 m x 1 m corridor at 0.05 m/cell, closed by a wall in columns 50.. (x >= 2.5 m).
  OccupancyGrid map(60, 20, 0.05, occupancy::kFree);
  for (int y = 0; y < 20; ++y)
    for (int x = 50; x < 60; ++x) map(x, y) = occupancy::kOccupied;
  SimBaseOptions o;
  o.footprint.radius = 0.2;
  o.collision.outside_is_obstacle = false;
  SimBase base(o, Pose2D{1.0, 0.5, 0.0});
  base.setMap(map);
  base.step(0.0);
  int collisions = 0;
  double first_collision_x = -1.0;
  for (int i = 1; i <= 1000; ++i) {
    base.command({0.5, 0.0, 0.0}, i * 0.01);
    const StepResult r = base.step(i * 0.01);
    EXPECT_LE(base.truePose().x + 0.2, 2.5 + 1e-12);  // never overlaps the wall
    if (r.status == StepStatus::kCollision) {
      ++collisions;
      first_collision_x = base.truePose().x;
      EXPECT_FALSE(r.collision.cells.empty());
      EXPECT_EQ(r.collision.cells[0].x, 50);
    }
  }
  EXPECT_EQ(collisions, 1);                  // then latched: kBlocked
  EXPECT_GT(first_collision_x + 0.2, 2.49);  // stopped within one step (0.005 m) of the wall
  EXPECT_TRUE(base.inCollision());
  EXPECT_DOUBLE_EQ(base.velocity().vx, 0.0);
  // Cleared, it may back away.
  base.clearCollision();
  for (int i = 1001; i <= 1100; ++i) {
    base.command({-0.2, 0.0, 0.0}, i * 0.01);
    EXPECT_EQ(base.step(i * 0.01).status, StepStatus::kMoved);
  }
  EXPECT_LT(base.truePose().x, first_collision_x - 0.1);
}
