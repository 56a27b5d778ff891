// Moving obstacles of the simulator: painting, laser, collisions, bouncing, waiting for the
// robot, random placement.
#include "harmonic_nav/core/sim/obstacles.hpp"
#include "harmonic_nav/core/sim/sim_base.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace harmonic_nav;
using namespace harmonic_nav::sim;

namespace {
constexpr double kPi = 3.14159265358979323846;

// 3 m x 2 m box, walls' inner faces at x = 0.05, 2.95 and y = 0.05, 1.95.
OccupancyGrid boxMap() {
  OccupancyGrid g(60, 40, 0.05, occupancy::kFree);
  for (int x = 0; x < 60; ++x) g(x, 0) = g(x, 39) = occupancy::kOccupied;
  for (int y = 0; y < 40; ++y) g(0, y) = g(59, y) = occupancy::kOccupied;
  return g;
}

MovingObstacle disc(const std::string& id, double x, double y, double r, double vx = 0, double vy = 0) {
  MovingObstacle o;
  o.id = id;
  o.shape.radius = r;
  o.pose = {x, y, 0.0};
  o.velocity = {vx, vy, 0.0};
  return o;
}

bool shareCell(const GridInfo& info, const Footprint& a, const Pose2D& pa, const Footprint& b, const Pose2D& pb) {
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
  ASSERT_EQ(base.addObstacle(disc("block", 1.505, 1.0, 0.1)), ObstacleStatus::kAdded);  // face at x = 1.40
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

TEST(ObstacleLayer, AnObstacleWaitsRatherThanRunIntoTheRobot) {
  SimBaseOptions so;
  so.footprint.radius = 0.2;
  SimBase base(so, Pose2D{1.0, 1.0, 0.0});
  base.setMap(boxMap());
  ASSERT_EQ(base.addObstacle(disc("pusher", 2.0, 1.0, 0.15, -0.4, 0.0)), ObstacleStatus::kAdded);
  base.step(0.0);
  for (int i = 1; i <= 500; ++i) {
    base.step(i * 0.01);
    ASSERT_FALSE(shareCell(base.map().info(), so.footprint, base.truePose(), base.obstacles()[0].shape,
                           base.obstacles()[0].pose));
  }
  EXPECT_FALSE(base.inCollision());
  EXPECT_EQ(base.collisionCount(), 0);
  // It stopped close in front of the robot.
  EXPECT_LT(base.obstacles()[0].pose.x, 1.0 + 0.2 + 0.15 + 0.1 + 0.02);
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
      EXPECT_GE(std::hypot(o.pose.x - a.obstacles()[j].pose.x, o.pose.y - a.obstacles()[j].pose.y), 0.2);
  }
  EXPECT_TRUE(differs);
  r.radius = 0.0;
  EXPECT_THROW(r.validate(), std::invalid_argument);
}
