// The move_base costmaps of src/ros/costmap.cpp, built without a node or a master: the value
// scale against costmap_2d's table (its fixed points and its shape), the layered costs against
// a hand-made map's occupied cells and the hits, and the update rectangle against the cells
// changed by hand.
#include <gtest/gtest.h>

#include <set>

#include "harmonic_nav/core/cspace.hpp"
#include "harmonic_nav/ros/costmap.hpp"

using namespace harmonic_nav_ros;
using harmonic_nav::Cell;
using harmonic_nav::Grid;
using harmonic_nav::GridInfo;

namespace {
// A 20 x 10 map at 0.1 m, origin (-1, 2): an occupied block at x 8..9, y 3..6 and an unknown
// column at x 15.
harmonic_nav::OccupancyGrid handMap() {
  GridInfo gi;
  gi.width = 20;
  gi.height = 10;
  gi.resolution = 0.1;
  gi.origin.x = -1.0;
  gi.origin.y = 2.0;
  harmonic_nav::OccupancyGrid m(gi, 0);
  for (int y = 3; y <= 6; ++y)
    for (int x = 8; x <= 9; ++x) m(x, y) = 100;
  for (int y = 0; y < 10; ++y) m(15, y) = -1;
  return m;
}
}  // namespace

TEST(Costmap, ValueScaleIsCostmap2dsTable) {
  // costmap_2d's fixed points (Costmap2DPublisher): free, inscribed, lethal, no information.
  EXPECT_EQ(costmapValue(0), 0);
  EXPECT_EQ(costmapValue(253), 99);
  EXPECT_EQ(costmapValue(254), 100);
  EXPECT_EQ(costmapValue(255), -1);
  // The graded range 1..252 maps onto 1..98: both ends, monotone, every value taken.
  EXPECT_EQ(costmapValue(1), 1);
  EXPECT_EQ(costmapValue(252), 98);
  EXPECT_EQ(costmapValue(128), 50);  // 1 + 97 * 127 / 251 = 1 + 49 (integer division)
  std::set<int> seen;
  for (int c = 1; c <= 252; ++c) {
    EXPECT_GE(costmapValue(static_cast<std::uint8_t>(c)),
              costmapValue(static_cast<std::uint8_t>(c - 1)))
        << c;
    seen.insert(costmapValue(static_cast<std::uint8_t>(c)));
  }
  EXPECT_EQ(seen.size(), 98u);
  EXPECT_EQ(*seen.begin(), 1);
  EXPECT_EQ(*seen.rbegin(), 98);
}

TEST(Costmap, GlobalCostmapLethalIsTheOccupiedCells) {
  const harmonic_nav::OccupancyGrid map = handMap();
  harmonic_nav::CSpaceOptions o;
  o.robot_radius = 0.15;
  o.inflation_radius = 0.4;
  const harmonic_nav::CSpace cs = harmonic_nav::buildCSpace(map, o);
  const nav_msgs::OccupancyGrid g =
      costmapGrid(layeredCosts(cs.cost, map.info(), nullptr), "map", ros::Time(3));
  EXPECT_EQ(g.header.frame_id, "map");
  ASSERT_EQ(g.data.size(), map.size());
  EXPECT_EQ(g.info.width, 20u);
  EXPECT_NEAR(g.info.origin.position.x, -1.0, 1e-9);
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 20; ++x) {
      const std::int8_t v = g.data[map.info().index(x, y)];
      EXPECT_EQ(v == 100, map(x, y) == 100) << x << "," << y;
      if (map(x, y) == -1) {
        EXPECT_TRUE(v == -1 || v == 99) << x << "," << y;  // unknown, or inscribed over it
      }
      // Within the robot radius of the block, not in it: inscribed (99).
      if (x == 10 && y == 5) {
        EXPECT_EQ(v, 99);
      }
      // 0.3 m (3 cells) from the block: graded, 1..98.
      if (x == 12 && y == 5) {
        EXPECT_TRUE(v >= 1 && v <= 98) << int(v);
      }
      // Beyond the inflation radius: free.
      if (x == 0 && y == 0) {
        EXPECT_EQ(v, 0);
      }
    }
}

TEST(Costmap, WindowCostsSampleTheMapAndTheHits) {
  const harmonic_nav::OccupancyGrid map = handMap();
  harmonic_nav::CSpaceOptions o;
  o.robot_radius = 0.15;
  o.inflation_radius = 0.4;
  const harmonic_nav::CSpace cs = harmonic_nav::buildCSpace(map, o);
  // A window at half the resolution (0.2 m), its cell centres in the middle of map cells,
  // reaching 0.35 m past the map's left edge.
  GridInfo wi;
  wi.width = 6;
  wi.height = 5;
  wi.resolution = 0.2;
  wi.origin.x = -1.35;
  wi.origin.y = 2.05;
  const Cell hit{3, 9};  // one laser-hit cell of the map (free, far from the block)
  const Grid<std::uint8_t> w = layeredCosts(cs.cost, wi, [&](const Cell& c) { return c == hit; });
  for (int y = 0; y < wi.height; ++y)
    for (int x = 0; x < wi.width; ++x) {
      const harmonic_nav::Pose2D p = wi.cellCentre(Cell{x, y});
      Cell c;
      if (!map.info().worldToCell(p.x, p.y, c)) {
        EXPECT_EQ(w(x, y), harmonic_nav::cost::kUnknown) << x << "," << y;  // outside the map
        continue;
      }
      if (c == hit) {
        EXPECT_EQ(w(x, y), harmonic_nav::cost::kInscribed);
      } else {
        EXPECT_EQ(w(x, y), cs.cost[c]) << x << "," << y;
      }
    }
  // Window cell (3, 4) has its centre (-0.65, 2.95) in the hit cell (x 3, y 9 of the map).
  EXPECT_EQ(w(3, 4), harmonic_nav::cost::kInscribed);
  EXPECT_EQ(costmapValue(w(0, 0)), -1);
}

TEST(Costmap, UpdateIsTheRectangleOfTheChangedCells) {
  const harmonic_nav::OccupancyGrid map = handMap();
  const harmonic_nav::CSpace cs = harmonic_nav::buildCSpace(map);
  const nav_msgs::OccupancyGrid a = costmapGrid(cs.cost, "map", ros::Time(1));
  nav_msgs::OccupancyGrid b = a;
  b.header.stamp = ros::Time(2);
  map_msgs::OccupancyGridUpdate u;
  ASSERT_TRUE(costmapUpdate(a, b, u));
  EXPECT_EQ(u.width * u.height, 0u);  // nothing changed
  b.data[map.info().index(3, 1)] = 99;
  b.data[map.info().index(6, 7)] = 42;
  ASSERT_TRUE(costmapUpdate(a, b, u));
  EXPECT_EQ(u.header.stamp, ros::Time(2));
  EXPECT_EQ(u.x, 3);
  EXPECT_EQ(u.y, 1);
  EXPECT_EQ(u.width, 4u);
  EXPECT_EQ(u.height, 7u);
  ASSERT_EQ(u.data.size(), 28u);
  // The rectangle, applied to the old grid, gives the new one.
  nav_msgs::OccupancyGrid c = a;
  for (std::uint32_t y = 0; y < u.height; ++y)
    for (std::uint32_t x = 0; x < u.width; ++x)
      c.data[(u.y + y) * a.info.width + u.x + x] = u.data[y * u.width + x];
  EXPECT_EQ(c.data, b.data);
  // Another geometry (the window moved): no update, a whole grid is needed.
  nav_msgs::OccupancyGrid moved = b;
  moved.info.origin.position.x += 0.1;
  EXPECT_FALSE(costmapUpdate(a, moved, u));
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
