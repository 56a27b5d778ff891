// Footprint collision checks against hand-made cases and a dense point-sampling oracle.
#include "harmonic_nav/core/sim/footprint.hpp"
#include "harmonic_nav/core/collision/collision.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <utility>

using namespace harmonic_nav;
using namespace harmonic_nav::sim;

namespace {

bool pointInFootprint(const Footprint& f, const Pose2D& pose, double wx, double wy, double grow) {
  // Into the footprint's frame.
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  const double dx = wx - pose.x, dy = wy - pose.y;
  const double lx = c * dx + s * dy, ly = -s * dx + c * dy;
  if (!f.isPolygon()) return std::hypot(lx, ly) < f.radius + grow;
  // Signed distance to each edge of a counter-clockwise or clockwise convex polygon.
  const std::size_t n = f.polygon.size();
  double area = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Point2D &a = f.polygon[i], &b = f.polygon[(i + 1) % n];
    area += a.x * b.y - b.x * a.y;
  }
  const double orient = area > 0 ? 1.0 : -1.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Point2D &a = f.polygon[i], &b = f.polygon[(i + 1) % n];
    const double ex = b.x - a.x, ey = b.y - a.y, len = std::hypot(ex, ey);
    const double side = orient * (ex * (ly - a.y) - ey * (lx - a.x)) / len;  // > 0 inside
    if (side <= -grow) return false;
  }
  return true;
}

// Cells (blocking) that contain a sample point inside the footprint grown by `grow`.
std::set<std::pair<int, int>> sampled(const OccupancyGrid& g, const Footprint& f,
                                      const Pose2D& pose, double grow, int k) {
  std::set<std::pair<int, int>> out;
  const GridInfo& info = g.info();
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) {
      if (g(x, y) < 65) continue;
      bool hit = false;
      for (int i = 0; i < k && !hit; ++i)
        for (int j = 0; j < k && !hit; ++j) {
          double wx, wy;
          info.gridToWorld(x + (i + 0.5) / k, y + (j + 0.5) / k, wx, wy);
          hit = pointInFootprint(f, pose, wx, wy, grow);
        }
      if (hit) out.insert({x, y});
    }
  return out;
}
}  // namespace

TEST(FootprintCollision, DiscAgainstOneCellByHand) {
  OccupancyGrid g(4, 4, 1.0, occupancy::kFree);
  g(2, 1) = occupancy::kOccupied;  // square [2, 3] x [1, 2]
  Footprint f;
  CollisionOptions o;
  f.radius = 0.49;
  EXPECT_FALSE(checkCollision(g, f, Pose2D{1.5, 1.5, 0}, o).collides());
  f.radius = 0.51;
  const CollisionResult r = checkCollision(g, f, Pose2D{1.5, 1.5, 0}, o);
  EXPECT_EQ(r.status, CollisionStatus::kCollision);
  ASSERT_EQ(r.cells.size(), 1u);
  EXPECT_EQ(r.cells[0], (Cell{2, 1}));
  // Diagonal: the corner (2, 2) is sqrt(0.5) = 0.7071 from (1.5, 2.5).
  f.radius = 0.70;
  EXPECT_FALSE(checkCollision(g, f, Pose2D{1.5, 2.5, 0}, o).collides());
  f.radius = 0.72;
  EXPECT_TRUE(checkCollision(g, f, Pose2D{1.5, 2.5, 0}, o).collides());
  // Touching is not a collision.
  f.radius = 0.5;
  EXPECT_FALSE(checkCollision(g, f, Pose2D{1.5, 1.5, 0}, o).collides());
}

TEST(FootprintCollision, RotatedRectangleByHand) {
  OccupancyGrid g(10, 10, 0.1, occupancy::kFree);
  g(7, 5) = occupancy::kOccupied;  // [0.7, 0.8] x [0.5, 0.6]
  Footprint f;
  f.polygon = {{-0.3, -0.05}, {0.3, -0.05}, {0.3, 0.05}, {-0.3, 0.05}};  // 0.6 x 0.1 bar
  // Lying along x from (0.55, 0.55): reaches x = 0.85, overlaps the cell.
  EXPECT_TRUE(checkCollision(g, f, Pose2D{0.55, 0.55, 0.0}).collides());
  // Turned upright it spans x in [0.5, 0.6]: clear of the cell.
  EXPECT_FALSE(checkCollision(g, f, Pose2D{0.55, 0.55, kPi / 2}).collides());
  // At 45 degrees its axis is the line y = x; the cell's points have y - x in [-0.3, -0.1], so
  // they lie at least 0.1 / sqrt(2) = 0.0707 m from the axis, beyond the half-width 0.05.
  EXPECT_FALSE(checkCollision(g, f, Pose2D{0.55, 0.55, kPi / 4}).collides());
  // Widened to a half-width of 0.08 (> 0.0707) it reaches the cell's corner (0.7, 0.6).
  f.polygon = {{-0.3, -0.08}, {0.3, -0.08}, {0.3, 0.08}, {-0.3, 0.08}};
  EXPECT_TRUE(checkCollision(g, f, Pose2D{0.55, 0.55, kPi / 4}).collides());
}

TEST(FootprintCollision, LeavingTheMapIsReportedWhenAsked) {
  OccupancyGrid g(10, 10, 0.1, occupancy::kFree);
  Footprint f;
  f.radius = 0.2;
  CollisionOptions o;
  EXPECT_EQ(checkCollision(g, f, Pose2D{0.5, 0.5, 0}, o).status, CollisionStatus::kFree);
  EXPECT_EQ(checkCollision(g, f, Pose2D{0.1, 0.5, 0}, o).status, CollisionStatus::kOutsideMap);
  o.outside_is_obstacle = false;
  EXPECT_EQ(checkCollision(g, f, Pose2D{0.1, 0.5, 0}, o).status, CollisionStatus::kFree);
}

TEST(FootprintCollision, MatchesPointSamplingOnRandomMaps) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int k = 24;  // samples per cell side
  for (int trial = 0; trial < 60; ++trial) {
    GridInfo info;
    info.width = 16;
    info.height = 14;
    info.resolution = 0.1;
    info.origin = {0.2, -0.4, trial % 3 == 0 ? 0.5 : 0.0};
    OccupancyGrid g(info, occupancy::kFree);
    for (auto& v : g) v = u(rng) < 0.15 ? occupancy::kOccupied : occupancy::kFree;
    Footprint f;
    if (trial % 2 == 0) {
      f.radius = 0.1 + 0.3 * u(rng);
    } else if (trial % 4 == 1) {
      const double a = 0.1 + 0.2 * u(rng), b = 0.05 + 0.2 * u(rng);
      f.polygon = {{-a, -b}, {a, -b}, {a, b}, {-a, b}};
    } else {
      f.polygon = {{0.3, 0.0}, {-0.15, 0.12}, {-0.15, -0.12}};  // clockwise triangle
    }
    f.validate();
    double wx, wy;
    info.gridToWorld(4 + 8 * u(rng), 4 + 6 * u(rng), wx, wy);
    const Pose2D pose{wx, wy, (2 * u(rng) - 1) * kPi};
    const CollisionResult r = checkCollision(g, f, pose, CollisionOptions(), true);
    std::set<std::pair<int, int>> exact;
    for (const Cell& c : r.cells) exact.insert({c.x, c.y});
    // Every cell with a sample strictly inside the footprint must be reported...
    for (const auto& c : sampled(g, f, pose, 0.0, k))
      EXPECT_TRUE(exact.count(c)) << "trial " << trial << " missed cell " << c.first << ","
                                  << c.second;
    // ...and every reported cell must come within one sample spacing of the footprint.
    const auto grown = sampled(g, f, pose, 1.5 * info.resolution / k, k);
    for (const auto& c : exact)
      EXPECT_TRUE(grown.count(c)) << "trial " << trial << " spurious cell " << c.first << ","
                                  << c.second;
    EXPECT_EQ(r.collides(), !exact.empty() || r.status == CollisionStatus::kOutsideMap);
  }
}

TEST(FootprintCollision, ValidateRejectsBadFootprints) {
  Footprint f;
  f.radius = 0.0;
  EXPECT_THROW(f.validate(), std::invalid_argument);
  f.polygon = {{0, 0}, {1, 0}};
  EXPECT_THROW(f.validate(), std::invalid_argument);
  f.polygon = {{0, 0}, {2, 0}, {1, 0.2}, {2, 2}, {0, 2}};  // dented: not convex
  try {
    f.validate();
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("convex"), std::string::npos) << e.what();
  }
  f.polygon = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  EXPECT_NO_THROW(f.validate());
  EXPECT_NEAR(f.circumscribedRadius(), std::sqrt(2.0), 1e-12);
}

// Cross-check against the project's 2D GJK distance and EPA depth (core/collision), with the
// footprint and each cell's square as convex shapes. Touching (no interior overlap) is not a
// collision here but is "intersecting" there, so near-touching pairs are left out.
TEST(FootprintCollision, AgreesWithGjkDistanceAndEpaDepth) {
  namespace col = harmonic_nav::collision;
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int compared = 0, overlapping = 0;
  for (int trial = 0; trial < 40; ++trial) {
    GridInfo info;
    info.width = 14;
    info.height = 12;
    info.resolution = 0.1;
    info.origin = {0.3, -0.2, trial % 2 ? 0.35 : 0.0};
    OccupancyGrid g(info, occupancy::kOccupied);
    Footprint f;
    col::Shape shape = col::Shape::disc(0.1);
    if (trial % 3 == 0) {
      f.radius = 0.08 + 0.25 * u(rng);
      shape = col::Shape::disc(f.radius);
    } else {
      const double a = 0.1 + 0.2 * u(rng), b = 0.05 + 0.15 * u(rng);
      f.polygon = {{a, 0.0}, {-a, b}, {-0.7 * a, -b}};
      shape = col::Shape::polygon({col::Vec2(a, 0.0), col::Vec2(-a, b), col::Vec2(-0.7 * a, -b)});
    }
    double wx, wy;
    info.gridToWorld(3 + 8 * u(rng), 3 + 6 * u(rng), wx, wy);
    const Pose2D pose{wx, wy, (2 * u(rng) - 1) * kPi};
    CollisionOptions o;
    o.outside_is_obstacle = false;
    const CollisionResult r = checkCollision(g, f, pose, o, true);
    std::set<std::pair<int, int>> mine;
    for (const Cell& c : r.cells) mine.insert({c.x, c.y});
    const col::Shape cell = col::Shape::box(info.resolution, info.resolution);
    const col::PlacedShape robot(shape, pose);
    for (int y = 0; y < info.height; ++y)
      for (int x = 0; x < info.width; ++x) {
        const Pose2D centre{info.cellCentre(Cell{x, y}).x, info.cellCentre(Cell{x, y}).y,
                            info.origin.yaw};
        const col::PlacedShape square(cell, centre);
        const col::Separation sep = col::distance(robot, square);
        if (sep.status == col::CollisionStatus::kSeparated) {
          if (sep.distance < 1e-7) continue;
          EXPECT_FALSE(mine.count({x, y})) << "trial " << trial << " cell " << x << "," << y;
          ++compared;
        } else {
          const col::Penetration pen = col::penetrationEpa2D(robot, square);
          if (pen.depth < 1e-6) continue;
          EXPECT_TRUE(mine.count({x, y}))
              << "trial " << trial << " cell " << x << "," << y << " depth " << pen.depth;
          ++compared;
          ++overlapping;
        }
      }
  }
  EXPECT_GT(compared, 40 * 100);
  EXPECT_GT(overlapping, 200);
}
