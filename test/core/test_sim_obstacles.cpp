// Moving obstacles of the simulator: painting, laser, collisions, bouncing, waiting for the
// robot, turning away after `patience`, the gap kept to the robot, random placement.
#include "harmonic_nav/core/sim/obstacles.hpp"
#include "harmonic_nav/core/sim/sim_base.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace harmonic_nav;
using namespace harmonic_nav::sim;

namespace {

// 3 m x 2 m box, walls' inner faces at x = 0.05, 2.95 and y = 0.05, 1.95.
OccupancyGrid boxMap() {
  OccupancyGrid g(60, 40, 0.05, occupancy::kFree);
  for (int x = 0; x < 60; ++x) g(x, 0) = g(x, 39) = occupancy::kOccupied;
  for (int y = 0; y < 40; ++y) g(0, y) = g(59, y) = occupancy::kOccupied;
  return g;
}

MovingObstacle disc(const std::string& id, double x, double y, double r, double vx = 0,
                    double vy = 0) {
  MovingObstacle o;
  o.id = id;
  o.shape.radius = r;
  o.pose = {x, y, 0.0};
  o.velocity = {vx, vy, 0.0};
  return o;
}

bool shareCell(const GridInfo& info, const Footprint& a, const Pose2D& pa, const Footprint& b,
               const Pose2D& pb) {
  for (const Cell& c : overlappingCells(info, a, pa))
    for (const Cell& d : overlappingCells(info, b, pb))
      if (c == d) return true;
  return false;
}
}  // namespace

TEST(OverlappingCells, EqualsTheCollisionCheckOnAFullyOccupiedGrid) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  GridInfo info;
  info.width = 30;
  info.height = 20;
  info.resolution = 0.1;
  info.origin = {-0.5, 0.3, 0.2};
  const OccupancyGrid full(info, occupancy::kOccupied);
  for (int k = 0; k < 50; ++k) {
    Footprint f;
    if (k % 2) f.polygon = {{0.25, 0.0}, {-0.1, 0.2}, {-0.2, -0.15}};
    else f.radius = 0.05 + 0.3 * u(rng);
    double wx, wy;
    info.gridToWorld(30 * u(rng), 20 * u(rng), wx, wy);  // also near and across the border
    const Pose2D p{wx, wy, 6 * u(rng)};
    const std::vector<Cell> cells = overlappingCells(info, f, p);
    CollisionOptions o;
    o.outside_is_obstacle = false;
    const CollisionResult r = checkCollision(full, f, p, o, true);
    ASSERT_EQ(cells.size(), r.cells.size()) << k;
    for (std::size_t i = 0; i < cells.size(); ++i) EXPECT_EQ(cells[i], r.cells[i]) << k;
  }
}

TEST(ObstacleLayer, LaserSeesAnObstacleAtItsPaintedCellsAndNotAfterRemoval) {
  SimBaseOptions so;
  so.laser.angle_min = -0.1;
  so.laser.angle_max = 0.1;
  so.laser.num_beams = 3;
  SimBase base(so, Pose2D{1.0, 1.0, 0.0});
  base.setMap(boxMap());
  EXPECT_NEAR(base.scan().ranges[1], 1.95, 1e-6);  // the east wall
  // A disc of 0.1 m at x = 2.005 covers x in [1.905, 2.105]: cells 38..42, so the beam stops at
  // cell 38's west face, x = 1.90, 0.90 m from the robot.
  EXPECT_EQ(base.addObstacle(disc("box", 2.005, 1.0, 0.1)), ObstacleStatus::kAdded);
  EXPECT_NEAR(base.scan().ranges[1], 0.90, 1e-6);
  EXPECT_EQ(base.map()(38, 20), occupancy::kOccupied);
  EXPECT_EQ(base.map()(37, 20), occupancy::kFree);
  // Replacing by id moves it.
  EXPECT_EQ(base.addObstacle(disc("box", 2.505, 1.0, 0.1)), ObstacleStatus::kReplaced);
  EXPECT_NEAR(base.scan().ranges[1], 1.40, 1e-6);
  EXPECT_EQ(base.map()(38, 20), occupancy::kFree);
  EXPECT_EQ(base.removeObstacle("box"), 1u);
  EXPECT_NEAR(base.scan().ranges[1], 1.95, 1e-6);
  EXPECT_EQ(base.map().data(), boxMap().data());  // the static map is restored exactly
}

TEST(ObstacleLayer, RefusesObstaclesOnTheRobotOrWithBadShapes) {
  SimBase base(SimBaseOptions(), Pose2D{1.0, 1.0, 0.0});
  base.setMap(boxMap());
  EXPECT_EQ(base.addObstacle(disc("a", 1.2, 1.0, 0.1)), ObstacleStatus::kOverlapsRobot);
  EXPECT_EQ(base.addObstacle(disc("b", 1.5, 1.0, 0.0)), ObstacleStatus::kInvalid);
  MovingObstacle nan = disc("c", 1.5, 1.0, 0.1);
  nan.velocity.vx = std::nan("");
  EXPECT_EQ(base.addObstacle(nan), ObstacleStatus::kInvalid);
  EXPECT_TRUE(base.obstacles().empty());
}

TEST(ObstacleLayer, TheRobotCollidesWithAnObstacleAsWithAWall) {
  SimBaseOptions so;
  so.footprint.radius = 0.2;
  SimBase base(so, Pose2D{0.5, 1.0, 0.0});
  base.setMap(boxMap());
  ASSERT_EQ(base.addObstacle(disc("block", 1.505, 1.0, 0.1)),
            ObstacleStatus::kAdded);  // face at x = 1.40
  base.step(0.0);
  bool collided = false;
  for (int i = 1; i <= 500 && !collided; ++i) {
    base.command({0.4, 0.0, 0.0}, i * 0.01);
    const StepResult r = base.step(i * 0.01);
    collided = r.status == StepStatus::kCollision;
    EXPECT_LE(base.truePose().x + 0.2, 1.40 + 1e-9);
  }
  EXPECT_TRUE(collided);
  EXPECT_GT(base.truePose().x + 0.2, 1.40 - 0.01);
}

TEST(ObstacleLayer, MovesAtItsVelocityAndBouncesOffWalls) {
  SimBase base(SimBaseOptions(), Pose2D{0.5, 0.5, 0.0});
  base.setMap(boxMap());
  ASSERT_EQ(base.addObstacle(disc("walker", 1.5, 1.5, 0.15, 0.5, 0.0)), ObstacleStatus::kAdded);
  base.step(0.0);
  for (int i = 1; i <= 100; ++i) base.step(i * 0.01);
  EXPECT_NEAR(base.obstacles()[0].pose.x, 2.0, 1e-9);  // 1 s at 0.5 m/s
  EXPECT_NEAR(base.obstacles()[0].pose.y, 1.5, 1e-12);
  double min_x = 10, max_x = -10;
  for (int i = 101; i <= 2000; ++i) {
    base.step(i * 0.01);
    const Pose2D& p = base.obstacles()[0].pose;
    min_x = std::min(min_x, p.x);
    max_x = std::max(max_x, p.x);
    ASSERT_GE(p.x - 0.15, 0.05 - 1e-9);  // never into the walls
    ASSERT_LE(p.x + 0.15, 2.95 + 1e-9);
  }
  // It went back and forth across the room, turning at the walls.
  EXPECT_LT(max_x + 0.15, 2.95 + 1e-9);
  EXPECT_GT(max_x + 0.15, 2.95 - 0.02);
  EXPECT_LT(min_x - 0.15, 0.05 + 0.02);  // and the west wall
}

TEST(ObstacleLayer, ADiagonalObstacleReflectsOffWallsAndCoversTheRoom) {
  SimBase base(SimBaseOptions(), Pose2D{0.3, 1.7, 0.0});
  base.setMap(boxMap());
  // Heading south-east towards the south wall (inner face y = 0.05).
  ASSERT_EQ(base.addObstacle(disc("billiard", 1.0, 0.6, 0.15, 0.3, -0.2)), ObstacleStatus::kAdded);
  base.step(0.0);
  bool reflected_south = false;
  double min_x = 10, max_x = -10, min_y = 10, max_y = -10;
  for (int i = 1; i <= 4000; ++i) {
    const Twist2D before = base.obstacles()[0].velocity;
    base.step(i * 0.01);
    const MovingObstacle& o = base.obstacles()[0];
    if (o.velocity.vx != before.vx || o.velocity.vy != before.vy) {
      // Only the component into the wall flips, or both in a corner; the speed stays.
      EXPECT_NEAR(std::abs(o.velocity.vx), 0.3, 1e-12);
      EXPECT_NEAR(std::abs(o.velocity.vy), 0.2, 1e-12);
      if (!reflected_south) {
        EXPECT_EQ(o.velocity.vx, before.vx);  // the first wall met is the south wall
        EXPECT_EQ(o.velocity.vy, -before.vy);
        EXPECT_LT(o.pose.y - 0.15, 0.05 + 0.02);
        reflected_south = true;
      }
    }
    ASSERT_FALSE(checkCollision(boxMap(), o.shape, o.pose).collides());
    min_x = std::min(min_x, o.pose.x);
    max_x = std::max(max_x, o.pose.x);
    min_y = std::min(min_y, o.pose.y);
    max_y = std::max(max_y, o.pose.y);
  }
  EXPECT_TRUE(reflected_south);
  // 40 s at 0.36 m/s: it reached all four walls (reversing instead would keep it on one line).
  EXPECT_LT(min_x - 0.15, 0.05 + 0.02);
  EXPECT_GT(max_x + 0.15, 2.95 - 0.02);
  EXPECT_LT(min_y - 0.15, 0.05 + 0.02);
  EXPECT_GT(max_y + 0.15, 1.95 - 0.02);
}

TEST(ObstacleLayer, AnObstacleWaitsRatherThanRunIntoTheRobot) {
  SimBaseOptions so;
  so.footprint.radius = 0.2;
  so.obstacle_motion.patience = 0.0;  // waits for ever
  SimBase base(so, Pose2D{1.0, 1.0, 0.0});
  base.setMap(boxMap());
  ASSERT_EQ(base.addObstacle(disc("pusher", 2.0, 1.0, 0.15, -0.4, 0.0)), ObstacleStatus::kAdded);
  base.step(0.0);
  for (int i = 1; i <= 500; ++i) {
    base.step(i * 0.01);
    ASSERT_FALSE(shareCell(base.map().info(), so.footprint, base.truePose(),
                           base.obstacles()[0].shape, base.obstacles()[0].pose));
  }
  EXPECT_FALSE(base.inCollision());
  EXPECT_EQ(base.collisionCount(), 0);
  // It stopped close in front of the robot.
  EXPECT_LT(base.obstacles()[0].pose.x, 1.0 + 0.2 + 0.15 + 0.1 + 0.02);
}

TEST(ObstacleLayer, AfterPatienceAWaitingObstacleTurnsAwayAtItsSpeed) {
  SimBaseOptions so;
  so.footprint.radius = 0.2;
  so.obstacle_motion.patience = 1.0;
  const Pose2D robot{1.0, 1.0, 0.0};
  SimBase base(so, robot);
  base.setMap(boxMap());
  ASSERT_EQ(base.addObstacle(disc("pusher", 2.0, 1.0, 0.15, -0.4, 0.0)), ObstacleStatus::kAdded);
  base.step(0.0);
  const double dt = 0.01;
  double first_wait = -1.0, turned_at = -1.0, closest = 10.0;
  Twist2D turned_velocity;
  Pose2D turned_pose;
  for (int i = 1; i <= 800; ++i) {
    base.step(i * dt);
    const MovingObstacle& o = base.obstacles()[0];
    ASSERT_FALSE(shareCell(base.map().info(), so.footprint, base.truePose(), o.shape, o.pose));
    ASSERT_LE(o.waited, so.obstacle_motion.patience + 1e-9);
    closest = std::min(closest, std::hypot(o.pose.x - robot.x, o.pose.y - robot.y));
    if (first_wait < 0 && o.waited > 0) first_wait = i * dt;
    if (turned_at < 0 && base.obstacleTurnsAway() == 1) {
      turned_at = i * dt;
      turned_velocity = o.velocity;
      turned_pose = o.pose;
    }
  }
  ASSERT_GT(first_wait, 0.0);
  ASSERT_GT(turned_at, 0.0);
  // It reached the robot (centres 0.35 m apart, less up to one 5 cm cell: the grid test) after
  // 1.5 .. 1.625 s at 0.4 m/s, waited one patience, then turned.
  EXPECT_GE(first_wait, (1.0 - 0.35 - 0.05) / 0.4 - 1e-9);
  EXPECT_LE(first_wait, (1.0 - 0.35) / 0.4 + dt + 1e-9);
  EXPECT_NEAR(turned_at - first_wait, so.obstacle_motion.patience, 2 * dt + 1e-9);
  // At the same speed, at most 60 degrees off the direction from the robot to the obstacle.
  EXPECT_NEAR(std::hypot(turned_velocity.vx, turned_velocity.vy), 0.4, 1e-12);
  const double away = std::atan2(turned_pose.y - robot.y, turned_pose.x - robot.x);
  const double off = std::abs(wrapAngle(std::atan2(turned_velocity.vy, turned_velocity.vx) - away));
  EXPECT_LE(off, kPi / 3 + 1e-9);
  // And it went: in the next 5 s it gets at least 0.3 m farther from the robot than it ever
  // came (it bounces around the box).
  EXPECT_FALSE(base.inCollision());
  double far = 0.0;
  for (int i = 801; i <= 1300; ++i) {
    base.step(i * dt);
    const Pose2D& p = base.obstacles()[0].pose;
    far = std::max(far, std::hypot(p.x - robot.x, p.y - robot.y));
  }
  EXPECT_GT(far, closest + 0.3);
}

// The deadlock of the ROS demo (docs/ros.md, seed 2): obstacles bouncing in a small room around
// a robot that stands still. Waiting for ever, some obstacle stays parked at the robot; with a
// patience of 2 s none waits longer than that, every one keeps travelling, and the robot is
// never touched.
TEST(ObstacleLayer, WithPatienceNoObstacleStaysParkedAtAStandingRobot) {
  for (const double patience : {0.0, 2.0}) {
    int parked_runs = 0;
    for (std::uint32_t seed = 1; seed <= 8; ++seed) {
      SimBaseOptions so;
      so.footprint.radius = 0.15;
      so.obstacle_motion.patience = patience;
      so.obstacle_motion.seed = seed;
      const Pose2D robot{0.6, 1.0, 0.0};  // near the west wall of the 3 m x 2 m box
      SimBase base(so, robot);
      base.setMap(boxMap());
      RandomObstacleOptions r;
      r.count = 5;
      r.radius = 0.1;
      r.speed = 0.3;
      r.clearance = 0.1;
      r.seed = seed;
      ASSERT_EQ(base.addRandomObstacles(r), 5);
      std::vector<double> longest(5, 0.0), travelled(5, 0.0);
      std::vector<Pose2D> last(5);
      for (int k = 0; k < 5; ++k) last[k] = base.obstacles()[k].pose;
      base.step(0.0);
      const int steps = 2000;  // 40 s at 50 Hz (sim_base's rate)
      bool parked_at_end = false;
      for (int i = 1; i <= steps; ++i) {
        base.step(i * 0.02);
        for (int k = 0; k < 5; ++k) {
          const MovingObstacle& o = base.obstacles()[k];
          ASSERT_FALSE(shareCell(base.map().info(), so.footprint, robot, o.shape, o.pose))
              << "seed " << seed;
          longest[k] = std::max(longest[k], o.waited);
          if (i > steps / 2) travelled[k] += std::hypot(o.pose.x - last[k].x, o.pose.y - last[k].y);
          last[k] = o.pose;
          if (i == steps && o.waited > 10.0) parked_at_end = true;
        }
      }
      EXPECT_FALSE(base.inCollision());
      if (patience > 0.0) {
        for (int k = 0; k < 5; ++k) {
          EXPECT_LE(longest[k], patience + 0.021) << "seed " << seed << " obstacle " << k;
          // In the last 20 s at 0.3 m/s, it moved well over a room's width.
          EXPECT_GT(travelled[k], 3.0) << "seed " << seed << " obstacle " << k;
        }
        EXPECT_FALSE(parked_at_end) << "seed " << seed;
      }
      parked_runs += parked_at_end;
    }
    if (patience == 0.0) {
      EXPECT_GT(parked_runs, 0) << "the deadlock this guards against did not occur";
    }
  }
}

TEST(ObstacleLayer, ObstaclesKeepTheGapToTheRobotAndTurnAwaysAreSeeded) {
  std::vector<std::vector<double>> runs;
  for (const std::uint32_t seed : {3u, 3u, 4u}) {
    SimBaseOptions so;
    so.footprint.radius = 0.15;
    so.obstacle_motion.patience = 0.5;
    so.obstacle_motion.robot_gap = 0.25;
    so.obstacle_motion.seed = seed;
    const Pose2D robot{1.5, 1.0, 0.0};
    SimBase base(so, robot);
    base.setMap(boxMap());
    // Four discs heading straight at the robot from four sides (the same in every run: only
    // the turns differ).
    ASSERT_EQ(base.addObstacle(disc("e", 2.5, 1.0, 0.1, -0.4, 0.0)), ObstacleStatus::kAdded);
    ASSERT_EQ(base.addObstacle(disc("w", 0.5, 1.0, 0.1, 0.4, 0.0)), ObstacleStatus::kAdded);
    ASSERT_EQ(base.addObstacle(disc("n", 1.5, 1.8, 0.1, 0.0, -0.4)), ObstacleStatus::kAdded);
    ASSERT_EQ(base.addObstacle(disc("s", 1.4, 0.2, 0.1, 0.05, 0.4)), ObstacleStatus::kAdded);
    base.step(0.0);
    std::vector<double> trace;
    for (int i = 1; i <= 3000; ++i) {
      base.step(i * 0.01);
      for (const MovingObstacle& o : base.obstacles()) {
        const double gap = std::hypot(o.pose.x - robot.x, o.pose.y - robot.y) - 0.1 - 0.15;
        ASSERT_GE(gap, 0.25 - 1e-9) << "seed " << seed << " step " << i;
        if (i % 100 == 0) trace.push_back(o.pose.x);
      }
    }
    EXPECT_GE(base.obstacleTurnsAway(), 4) << "seed " << seed;
    runs.push_back(trace);
  }
  EXPECT_EQ(runs[0], runs[1]);  // same seed, same run
  EXPECT_NE(runs[0], runs[2]);
}

TEST(ObstacleLayer, MotionOptionsNameABadValue) {
  ObstacleMotionOptions m;
  m.patience = -1.0;
  try {
    m.validate();
    FAIL() << "accepted a negative patience";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("patience"), std::string::npos);
  }
  m.patience = 1.0;
  m.robot_gap = std::nan("");
  EXPECT_THROW(m.validate(), std::invalid_argument);
  SimBaseOptions so;
  so.obstacle_motion.robot_gap = -0.1;
  EXPECT_THROW(SimBase base(so), std::invalid_argument);
}

TEST(ObstacleLayer, RandomObstaclesAreFreeApartSeededAndAwayFromTheRobot) {
  RandomObstacleOptions r;
  r.count = 6;
  r.radius = 0.1;
  r.seed = 9;
  SimBase a(SimBaseOptions(), Pose2D{0.5, 0.5, 0.0});
  a.setMap(boxMap());
  ASSERT_EQ(a.addRandomObstacles(r), 6);
  SimBase b(SimBaseOptions(), Pose2D{0.5, 0.5, 0.0});
  b.setMap(boxMap());
  ASSERT_EQ(b.addRandomObstacles(r), 6);
  r.seed = 10;
  SimBase c(SimBaseOptions(), Pose2D{0.5, 0.5, 0.0});
  c.setMap(boxMap());
  ASSERT_EQ(c.addRandomObstacles(r), 6);
  bool differs = false;
  for (int i = 0; i < 6; ++i) {
    const MovingObstacle& o = a.obstacles()[i];
    EXPECT_EQ(o.pose.x, b.obstacles()[i].pose.x);  // same seed, same run
    differs = differs || o.pose.x != c.obstacles()[i].pose.x;
    EXPECT_NEAR(std::hypot(o.velocity.vx, o.velocity.vy), r.speed, 1e-12);
    EXPECT_GE(std::hypot(o.pose.x - 0.5, o.pose.y - 0.5), 0.1 + 0.2 + r.clearance);
    EXPECT_FALSE(checkCollision(boxMap(), o.shape, o.pose).collides());
    for (int j = 0; j < i; ++j)
      EXPECT_GE(std::hypot(o.pose.x - a.obstacles()[j].pose.x, o.pose.y - a.obstacles()[j].pose.y),
                0.2);
  }
  EXPECT_TRUE(differs);
  r.radius = 0.0;
  EXPECT_THROW(r.validate(), std::invalid_argument);
}
