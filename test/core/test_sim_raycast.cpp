// Ray casting and the simulated laser: against hand-computed wall distances and against a
// brute-force oracle that intersects the ray with every blocking cell's square.
#include "harmonic_nav/core/geometry.hpp"
#include "harmonic_nav/core/sim/raycast.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

using namespace harmonic_nav;
using namespace harmonic_nav::sim;

namespace {

// Brute force: smallest entry distance of the ray into any blocking cell's square.
double bruteForceRange(const OccupancyGrid& g, double x, double y, double angle, double max_range) {
  const GridInfo& info = g.info();
  double px, py;
  info.worldToGrid(x, y, px, py);
  const double a = angle - info.origin.yaw;
  const double dx = std::cos(a), dy = std::sin(a);
  double best = std::numeric_limits<double>::infinity();
  for (int cy = 0; cy < g.height(); ++cy)
    for (int cx = 0; cx < g.width(); ++cx) {
      if (g(cx, cy) < 65) continue;
      double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
      bool ok = true;
      auto slab = [&](double p, double d, double lo, double hi) {
        if (d == 0.0) {
          if (p < lo || p > hi) ok = false;
          return;
        }
        double ta = (lo - p) / d, tb = (hi - p) / d;
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
      };
      slab(px, dx, cx, cx + 1.0);
      slab(py, dy, cy, cy + 1.0);
      if (ok && t0 <= t1) best = std::min(best, t0 * info.resolution);
    }
  return best <= max_range ? best : std::numeric_limits<double>::infinity();
}

OccupancyGrid boxMap() {
  // 60 x 40 cells of 0.05 m (3 m x 2 m), a one-cell wall all round.
  OccupancyGrid g(60, 40, 0.05, occupancy::kFree);
  for (int x = 0; x < 60; ++x) g(x, 0) = g(x, 39) = occupancy::kOccupied;
  for (int y = 0; y < 40; ++y) g(0, y) = g(59, y) = occupancy::kOccupied;
  return g;
}
}  // namespace

TEST(Raycast, HandComputedDistancesToTheWallsOfABox) {
  const OccupancyGrid g = boxMap();
  // Inner faces: x = 0.05 and x = 2.95, y = 0.05 and y = 1.95.
  EXPECT_NEAR(castRay(g, 1.0, 1.0, 0.0, 10.0).range, 1.95, 1e-12);
  EXPECT_NEAR(castRay(g, 1.0, 1.0, kPi, 10.0).range, 0.95, 1e-12);
  EXPECT_NEAR(castRay(g, 1.0, 1.0, kPi / 2, 10.0).range, 0.95, 1e-12);
  EXPECT_NEAR(castRay(g, 1.0, 1.0, -kPi / 2, 10.0).range, 0.95, 1e-12);
  // 20 degrees: the ray meets x = 2.95 at 1.95 / cos 20 = 2.075 m, before y = 1.95 (at
  // 0.95 / sin 20 = 2.778 m).
  EXPECT_NEAR(castRay(g, 1.0, 1.0, kPi / 9, 10.0).range, 1.95 / std::cos(kPi / 9), 1e-12);
  // 30 degrees: y = 1.95 comes first, at 0.95 / sin 30 = 1.9 m (x = 2.95 only at 2.252 m).
  EXPECT_NEAR(castRay(g, 1.0, 1.0, kPi / 6, 10.0).range, 1.9, 1e-12);
  // 60 degrees: it meets y = 1.95 first, at 0.95 / sin 60.
  EXPECT_NEAR(castRay(g, 1.0, 1.0, kPi / 3, 10.0).range, 0.95 / std::sin(kPi / 3), 1e-12);
  const RayResult r = castRay(g, 1.0, 1.0, 0.0, 10.0);
  EXPECT_EQ(r.status, RayStatus::kHit);
  EXPECT_EQ(r.cell, (Cell{59, 20}));
  // Beyond max_range: no hit.
  EXPECT_EQ(castRay(g, 1.0, 1.0, 0.0, 1.9).status, RayStatus::kNoHit);
  EXPECT_TRUE(std::isinf(castRay(g, 1.0, 1.0, 0.0, 1.9).range));
  // A start inside a wall hits at 0.
  EXPECT_DOUBLE_EQ(castRay(g, 0.02, 1.0, 0.0, 10.0).range, 0.0);
}

TEST(Raycast, RaysFromOutsideEnterTheMapAndRaysLeavingItEnd) {
  const OccupancyGrid g = boxMap();
  // From x = -1 heading east: the outer face of the west wall is x = 0, 1 m away.
  EXPECT_NEAR(castRay(g, -1.0, 1.0, 0.0, 10.0).range, 1.0, 1e-12);
  // Heading west from outside: nothing.
  EXPECT_EQ(castRay(g, -1.0, 1.0, kPi, 10.0).status, RayStatus::kNoHit);
  OccupancyGrid open(20, 20, 0.1, occupancy::kFree);
  EXPECT_EQ(castRay(open, 1.0, 1.0, 0.3, 100.0).status, RayStatus::kNoHit);
}

TEST(Raycast, MatchesBruteForceOnRandomMaps) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int m = 0; m < 8; ++m) {
    GridInfo info;
    info.width = 30 + m;
    info.height = 25;
    info.resolution = 0.1 + 0.05 * m;
    info.origin = {-1.0 + 0.3 * m, 0.5, m % 2 ? 0.4 * m : 0.0};
    OccupancyGrid g(info, occupancy::kFree);
    for (auto& v : g)
      v = u(rng) < 0.08 ? occupancy::kOccupied : (u(rng) < 0.1 ? occupancy::kUnknown : 0);
    for (int k = 0; k < 150; ++k) {
      double wx, wy;
      info.gridToWorld(u(rng) * info.width, u(rng) * info.height, wx, wy);
      const double angle = (u(rng) * 2 - 1) * kPi;
      const double max_range = 1.0 + 4.0 * u(rng);
      const RayResult r = castRay(g, wx, wy, angle, max_range);
      const double want = bruteForceRange(g, wx, wy, angle, max_range);
      if (std::isinf(want)) {
        EXPECT_EQ(r.status, RayStatus::kNoHit) << "map " << m << " ray " << k;
      } else {
        ASSERT_EQ(r.status, RayStatus::kHit) << "map " << m << " ray " << k;
        EXPECT_NEAR(r.range, want, 1e-9) << "map " << m << " ray " << k;
      }
    }
  }
}

TEST(Raycast, UnknownCellsBlockOnlyWhenAsked) {
  OccupancyGrid g(20, 5, 0.1, occupancy::kFree);
  g(10, 2) = occupancy::kUnknown;
  g(15, 2) = occupancy::kOccupied;
  EXPECT_NEAR(castRay(g, 0.05, 0.25, 0.0, 5.0).range, 1.45, 1e-12);
  BlockingOptions b;
  b.unknown_is_obstacle = true;
  EXPECT_NEAR(castRay(g, 0.05, 0.25, 0.0, 5.0, b).range, 0.95, 1e-12);
  // Values below the threshold are free.
  g(15, 2) = 50;
  EXPECT_EQ(castRay(g, 0.05, 0.25, 0.0, 5.0).status, RayStatus::kNoHit);
}

TEST(LaserScan, BeamsFollowTheSensorPoseAndRep117) {
  const OccupancyGrid g = boxMap();
  LaserOptions o;
  o.angle_min = -kPi / 2;
  o.angle_max = kPi / 2;
  o.num_beams = 3;
  o.range_max = 1.5;
  EXPECT_DOUBLE_EQ(o.angleIncrement(), kPi / 2);
  // Sensor at (1, 1) facing north: beams east, north, west.
  const ScanResult s = simulateScan(g, Pose2D{1.0, 1.0, kPi / 2}, o);
  ASSERT_EQ(s.ranges.size(), 3u);
  EXPECT_TRUE(std::isinf(s.ranges[0]) && s.ranges[0] > 0);  // east wall is 1.95 m: beyond range_max
  EXPECT_NEAR(s.ranges[1], 0.95, 1e-6);
  EXPECT_NEAR(s.ranges[2], 0.95, 1e-6);
  EXPECT_EQ(s.hits, 2);
  // Too close: -inf.
  o.range_min = 1.0;
  const ScanResult c = simulateScan(g, Pose2D{1.0, 1.0, kPi / 2}, o);
  EXPECT_TRUE(std::isinf(c.ranges[1]) && c.ranges[1] < 0);
}

TEST(LaserScan, NoiseIsUnbiasedWithTheRequestedSpread) {
  const OccupancyGrid g = boxMap();
  LaserOptions o;
  o.angle_min = -0.01;
  o.angle_max = 0.01;
  o.num_beams = 2;
  o.noise_stddev = 0.02;
  std::mt19937 rng(5);
  double sum = 0, sum2 = 0;
  int n = 0;
  const double exact = 1.95 / std::cos(0.01);
  for (int k = 0; k < 4000; ++k) {
    const ScanResult s = simulateScan(g, Pose2D{1.0, 1.0, 0.0}, o, rng);
    for (float r : s.ranges) {
      sum += r - exact;
      sum2 += (r - exact) * (r - exact);
      ++n;
    }
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.002);   // 4 standard errors of 0.02/sqrt(8000)
  EXPECT_NEAR(sd, 0.02, 0.001);
}

TEST(LaserScan, OptionsValidateNameTheField) {
  LaserOptions o;
  o.num_beams = 1;
  try {
    o.validate();
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("num_beams"), std::string::npos) << e.what();
  }
  o = LaserOptions();
  o.range_max = 0.01;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = LaserOptions();
  o.blocking.occupied_threshold = 101;
  EXPECT_THROW(o.validate(), std::invalid_argument);
}
