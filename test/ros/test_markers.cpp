// The rviz messages of src/ros/markers.cpp, built without a node or a master: shapes, frames,
// the potential grid's rank scale against a sort of the field, the arrows against the cells.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "harmonic_nav/ros/conversions.hpp"
#include "harmonic_nav/ros/markers.hpp"

using namespace harmonic_nav_ros;
using harmonic_nav::Grid;
using harmonic_nav::GridInfo;

namespace {
std_msgs::Header header(const std::string& frame) {
  std_msgs::Header h;
  h.frame_id = frame;
  h.stamp = ros::Time(12, 5);
  return h;
}

GridInfo windowInfo() {
  GridInfo wi;
  wi.width = 20;
  wi.height = 10;
  wi.resolution = 0.1;
  wi.origin.x = -1.0;
  wi.origin.y = 2.0;
  return wi;
}
}  // namespace

TEST(Markers, WindowOutlineIsTheClosedExtent) {
  const visualization_msgs::Marker m = windowOutline(windowInfo(), header("map"));
  EXPECT_EQ(m.header.frame_id, "map");
  EXPECT_EQ(m.type, visualization_msgs::Marker::LINE_STRIP);
  ASSERT_EQ(m.points.size(), 5u);
  EXPECT_DOUBLE_EQ(m.points[0].x, -1.0);
  EXPECT_DOUBLE_EQ(m.points[0].y, 2.0);
  EXPECT_NEAR(m.points[2].x, 1.0, 1e-12);  // 20 cells of 0.1 m
  EXPECT_NEAR(m.points[2].y, 3.0, 1e-12);
  EXPECT_EQ(m.points[4], m.points[0]);
  EXPECT_GT(m.scale.x, 0.0);
  EXPECT_GT(m.color.a, 0.0f);
  EXPECT_DOUBLE_EQ(m.pose.orientation.w, 1.0);
}

TEST(Markers, FootprintIsFrameLockedClosedWithAHeadingLine) {
  harmonic_nav::sim::Footprint f;
  f.polygon = {{0.3, 0.2}, {-0.2, 0.2}, {-0.2, -0.2}, {0.3, -0.2}};
  const geometry_msgs::PolygonStamped fp = toRos(f, "base_link", ros::Time(3));
  const visualization_msgs::Marker m = footprintMarker(fp, f.circumscribedRadius());
  EXPECT_TRUE(m.frame_locked);
  EXPECT_EQ(m.header.frame_id, "base_link");
  EXPECT_EQ(m.header.stamp, ros::Time());  // the latest transform
  ASSERT_EQ(m.points.size(), 4u + 1u + 2u);
  EXPECT_EQ(m.points[4], m.points[0]);
  EXPECT_NEAR(m.points[5].x, f.circumscribedRadius(), 1e-12);
  EXPECT_DOUBLE_EQ(m.points[6].x, 0.0);
  EXPECT_DOUBLE_EQ(m.points[6].y, 0.0);
}

TEST(Markers, ObstaclesAreCylindersAndClosedPolygonsPlacedAtTheirPoses) {
  harmonic_nav::sim::MovingObstacle disc, box;
  disc.shape.radius = 0.25;
  disc.pose = {1.0, 2.0, 0.0};
  box.shape.polygon = {{0.1, 0.1}, {-0.1, 0.1}, {-0.1, -0.1}};
  box.pose = {-3.0, 0.5, 1.0};
  const visualization_msgs::MarkerArray a = obstacleMarkers({disc, box}, header("map"), false);
  ASSERT_EQ(a.markers.size(), 2u);
  EXPECT_EQ(a.markers[0].type, visualization_msgs::Marker::CYLINDER);
  EXPECT_DOUBLE_EQ(a.markers[0].scale.x, 0.5);
  EXPECT_DOUBLE_EQ(a.markers[0].pose.position.x, 1.0);
  EXPECT_EQ(a.markers[1].type, visualization_msgs::Marker::LINE_STRIP);
  EXPECT_EQ(a.markers[1].points.size(), 4u);
  EXPECT_NEAR(quaternionToYaw(a.markers[1].pose.orientation), 1.0, 1e-12);
  EXPECT_NE(a.markers[0].id, a.markers[1].id);
  const visualization_msgs::MarkerArray cleared = obstacleMarkers({disc}, header("map"), true);
  ASSERT_EQ(cleared.markers.size(), 2u);
  EXPECT_EQ(cleared.markers[0].action, visualization_msgs::Marker::DELETEALL);
}

// Oracle: sort the distinct -log u values; the grid value is 100 * index / (count - 1), rounded.
TEST(Markers, PotentialGridIsTheRankOfMinusLogU) {
  const GridInfo wi = windowInfo();
  Grid<double> lu(wi, -std::numeric_limits<double>::infinity());
  for (int y = 0; y < wi.height; ++y)
    for (int x = 0; x < 15; ++x)
      lu(x, y) = -1e-3 * std::exp(0.5 * x) - (y % 3);  // ties, wide range
  lu(0, 0) = 0.0;  // the goal
  std::set<double> keys;
  for (std::size_t i = 0; i < lu.size(); ++i)
    if (std::isfinite(lu[i])) keys.insert(-lu[i]);
  const std::vector<double> sorted(keys.begin(), keys.end());
  const nav_msgs::OccupancyGrid g = potentialGrid(lu, "odom", ros::Time(7));
  EXPECT_EQ(g.header.frame_id, "odom");
  ASSERT_EQ(g.data.size(), lu.size());
  for (std::size_t i = 0; i < lu.size(); ++i) {
    if (!std::isfinite(lu[i])) {
      EXPECT_EQ(g.data[i], -1) << i;
      continue;
    }
    const double idx = static_cast<double>(std::lower_bound(sorted.begin(), sorted.end(), -lu[i]) -
                                           sorted.begin());
    EXPECT_EQ(g.data[i], static_cast<int>(std::lround(100.0 * idx / (sorted.size() - 1)))) << i;
  }
  EXPECT_EQ(g.data[0], 0);
  EXPECT_EQ(*std::max_element(g.data.begin(), g.data.end()), 100);
}

TEST(Markers, GradientArrowsStartAtEveryKthReachedCellAlongTheDirection) {
  const GridInfo wi = windowInfo();
  Grid<double> lu(wi, -std::numeric_limits<double>::infinity());
  for (int y = 0; y < wi.height; ++y)
    for (int x = 0; x < 10; ++x) lu(x, y) = -1.0;  // the left half is reached
  const int k = 3;
  const visualization_msgs::MarkerArray a =
      gradientArrows(lu, k, header("map"), [](double, double y) {
        geometry_msgs::Point d;
        if (y > 2.5) d.y = 1.0;  // up in the top rows, left below
        else d.x = -1.0;
        return d;
      });
  ASSERT_FALSE(a.markers.empty());
  EXPECT_EQ(a.markers[0].action, visualization_msgs::Marker::DELETEALL);
  EXPECT_EQ(a.markers[0].ns, "gradient");
  int expected = 0;
  for (int y = k / 2; y < wi.height; y += k)
    for (int x = k / 2; x < 10; x += k) expected += 1;  // every cell drawn has a direction
  EXPECT_EQ(static_cast<int>(a.markers.size()) - 1, expected);
  std::set<int> ids;
  for (std::size_t i = 1; i < a.markers.size(); ++i) {
    const visualization_msgs::Marker& m = a.markers[i];
    ids.insert(m.id);
    ASSERT_EQ(m.points.size(), 2u);
    const double len = std::hypot(m.points[1].x - m.points[0].x, m.points[1].y - m.points[0].y);
    EXPECT_NEAR(len, 0.7 * k * wi.resolution, 1e-12);
    EXPECT_LT(m.points[0].x, wi.origin.x + 10 * wi.resolution);  // only reached cells
  }
  EXPECT_EQ(ids.size(), a.markers.size() - 1);
  // A zero direction draws nothing.
  const visualization_msgs::MarkerArray none =
      gradientArrows(lu, k, header("map"), [](double, double) { return geometry_msgs::Point(); });
  EXPECT_EQ(none.markers.size(), 1u);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
