#include "harmonic_nav/core/grid.hpp"

#include <gtest/gtest.h>

#include <cmath>

using harmonic_nav::Cell;
using harmonic_nav::Grid;
using harmonic_nav::GridInfo;

namespace {

GridInfo makeInfo(int w, int h, double res, double ox, double oy, double yaw) {
  GridInfo info;
  info.width = w;
  info.height = h;
  info.resolution = res;
  info.origin = {ox, oy, yaw};
  return info;
}

TEST(GridInfo, RowMajorIndexMatchesOccupancyGridLayout) {
  const GridInfo info = makeInfo(7, 3, 0.1, 0, 0, 0);
  EXPECT_EQ(info.index(0, 0), 0u);
  EXPECT_EQ(info.index(6, 0), 6u);
  EXPECT_EQ(info.index(0, 1), 7u);
  EXPECT_EQ(info.index(6, 2), 20u);
  for (std::size_t i = 0; i < info.size(); ++i) EXPECT_EQ(info.index(info.cellOf(i)), i);
}

TEST(GridInfo, WorldCellRoundTripWithOffsetOrigin) {
  const GridInfo info = makeInfo(40, 30, 0.05, -10.0, -10.0, 0.0);
  Cell c;
  ASSERT_TRUE(info.worldToCell(-10.0 + 0.05 * 3.5, -10.0 + 0.05 * 7.2, c));
  EXPECT_EQ(c, (Cell{3, 7}));
  double wx = 0, wy = 0;
  info.cellToWorld(Cell{3, 7}, wx, wy);
  EXPECT_NEAR(wx, -10.0 + 0.175, 1e-12);
  EXPECT_NEAR(wy, -10.0 + 0.375, 1e-12);
  // Outside, on either side.
  EXPECT_FALSE(info.worldToCell(-10.001, -9.9, c));
  EXPECT_FALSE(info.worldToCell(-10.0 + 0.05 * 40, -9.9, c));
  EXPECT_FALSE(info.worldToCell(NAN, 0.0, c));
  EXPECT_FALSE(info.worldToCell(1e300, 0.0, c));
}

TEST(GridInfo, RotatedOriginRoundTrips) {
  const GridInfo info = makeInfo(20, 10, 0.5, 1.0, 2.0, M_PI / 2);
  // With yaw 90 deg the grid's x axis points along world +y.
  double wx = 0, wy = 0;
  info.gridToWorld(2.0, 0.0, wx, wy);
  EXPECT_NEAR(wx, 1.0, 1e-12);
  EXPECT_NEAR(wy, 3.0, 1e-12);
  for (int y = 0; y < info.height; ++y)
    for (int x = 0; x < info.width; ++x) {
      info.cellToWorld(Cell{x, y}, wx, wy);
      Cell c;
      ASSERT_TRUE(info.worldToCell(wx, wy, c));
      EXPECT_EQ(c, (Cell{x, y}));
    }
}

TEST(GridInfo, ValidateNamesTheBadField) {
  GridInfo info = makeInfo(3, 3, 0.0, 0, 0, 0);
  try {
    info.validate();
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("resolution"), std::string::npos) << e.what();
  }
  info.resolution = -1;
  EXPECT_THROW(info.validate(), std::invalid_argument);
  info.resolution = 1;
  info.width = -2;
  EXPECT_THROW(info.validate(), std::invalid_argument);
}

TEST(Grid, AccessFillAndBounds) {
  Grid<int> g(4, 3, 0.5, 7);
  EXPECT_EQ(g.size(), 12u);
  EXPECT_EQ(g(3, 2), 7);
  g(1, 2) = 5;
  EXPECT_EQ(g[g.index(1, 2)], 5);
  EXPECT_EQ(g[(Cell{1, 2})], 5);
  EXPECT_EQ(g.get(-1, 0, -9), -9);
  EXPECT_THROW(g.at(4, 0), std::out_of_range);
  int sum = 0, count = 0;
  g.forEach([&](int, int, int v) {
    sum += v;
    ++count;
  });
  EXPECT_EQ(count, 12);
  EXPECT_EQ(sum, 7 * 11 + 5);
  auto f = g.like<float>(1.5f);
  EXPECT_TRUE(f.info().sameFrame(g.info()));
  EXPECT_FLOAT_EQ(f(0, 0), 1.5f);
}

TEST(Grid, AdoptingDataChecksItsSize) {
  GridInfo info = makeInfo(2, 2, 1.0, 0, 0, 0);
  EXPECT_THROW(Grid<int>(info, std::vector<int>(3)), std::invalid_argument);
  Grid<int> g(info, std::vector<int>{1, 2, 3, 4});
  EXPECT_EQ(g(1, 1), 4);
}

}  // namespace
