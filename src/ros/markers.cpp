#include "harmonic_nav/ros/markers.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "harmonic_nav/core/occupancy.hpp"
#include "harmonic_nav/core/value_scale.hpp"
#include "harmonic_nav/ros/conversions.hpp"

namespace harmonic_nav_ros {

namespace {
geometry_msgs::Point point(double x, double y, double z = 0.0) {
  geometry_msgs::Point p;
  p.x = x;
  p.y = y;
  p.z = z;
  return p;
}

visualization_msgs::Marker deleteAll(const std_msgs::Header& header, const std::string& ns) {
  visualization_msgs::Marker m;
  m.header = header;
  m.ns = ns;
  m.action = visualization_msgs::Marker::DELETEALL;
  return m;
}
}  // namespace

std_msgs::ColorRGBA rgba(float r, float g, float b, float a) {
  std_msgs::ColorRGBA c;
  c.r = r;
  c.g = g;
  c.b = b;
  c.a = a;
  return c;
}

visualization_msgs::Marker lineStrip(const std_msgs::Header& header, const std::string& ns, int id,
                                     const std::vector<geometry_msgs::Point>& points, double width,
                                     const std_msgs::ColorRGBA& colour, bool closed) {
  visualization_msgs::Marker m;
  m.header = header;
  m.ns = ns;
  m.id = id;
  m.type = visualization_msgs::Marker::LINE_STRIP;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.scale.x = width;
  m.color = colour;
  m.points = points;
  if (closed && !points.empty()) m.points.push_back(points.front());
  return m;
}

visualization_msgs::Marker windowOutline(const harmonic_nav::GridInfo& window,
                                         const std_msgs::Header& header) {
  std::vector<geometry_msgs::Point> corners;
  const double c[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (const auto& k : c) {
    double x = 0.0, y = 0.0;
    window.gridToWorld(k[0] * window.width, k[1] * window.height, x, y);
    corners.push_back(point(x, y));
  }
  return lineStrip(header, "local_window", 0, corners, 0.02, rgba(0.1f, 0.6f, 1.0f), true);
}

visualization_msgs::Marker footprintMarker(const geometry_msgs::PolygonStamped& footprint,
                                           double front) {
  std_msgs::Header header = footprint.header;
  header.stamp = ros::Time();  // stamp 0: the latest transform
  std::vector<geometry_msgs::Point> outline;
  for (const auto& q : footprint.polygon.points) outline.push_back(point(q.x, q.y));
  visualization_msgs::Marker m =
      lineStrip(header, "footprint", 0, outline, 0.02, rgba(0.0f, 0.67f, 1.0f), true);
  m.frame_locked = true;
  m.points.push_back(point(front, 0.0));  // and the heading: from the front to the centre
  m.points.push_back(point(0.0, 0.0));
  return m;
}

visualization_msgs::MarkerArray obstacleMarkers(
    const std::vector<harmonic_nav::sim::MovingObstacle>& obstacles, const std_msgs::Header& header,
    bool clear_first) {
  visualization_msgs::MarkerArray arr;
  if (clear_first) arr.markers.push_back(deleteAll(header, "obstacles"));
  const std_msgs::ColorRGBA colour = rgba(0.9f, 0.4f, 0.1f, 0.9f);
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const harmonic_nav::sim::MovingObstacle& o = obstacles[i];
    visualization_msgs::Marker m;
    if (o.shape.isPolygon()) {
      std::vector<geometry_msgs::Point> outline;
      for (const auto& q : o.shape.polygon) outline.push_back(point(q.x, q.y));
      m = lineStrip(header, "obstacles", static_cast<int>(i), outline, 0.03, colour, true);
      m.pose = toRos(o.pose);
    } else {
      m.header = header;
      m.ns = "obstacles";
      m.id = static_cast<int>(i);
      m.action = visualization_msgs::Marker::ADD;
      m.type = visualization_msgs::Marker::CYLINDER;
      m.pose = toRos(o.pose);
      m.pose.position.z = 0.15;
      m.scale.x = m.scale.y = 2.0 * o.shape.radius;
      m.scale.z = 0.3;
      m.color = colour;
    }
    arr.markers.push_back(m);
  }
  return arr;
}

nav_msgs::OccupancyGrid potentialGrid(const harmonic_nav::Grid<double>& log_u,
                                      const std::string& frame_id, const ros::Time& stamp) {
  harmonic_nav::Grid<double> key(log_u.info(), std::nan(""));
  for (std::size_t i = 0; i < log_u.size(); ++i)
    if (log_u[i] > -HUGE_VAL) key[i] = -log_u[i];
  const harmonic_nav::Grid<double> t = harmonic_nav::rankScale(key);
  harmonic_nav::OccupancyGrid g(log_u.info(), harmonic_nav::occupancy::kUnknown);
  for (std::size_t i = 0; i < t.size(); ++i)
    if (std::isfinite(t[i])) g[i] = static_cast<std::int8_t>(std::lround(100.0 * t[i]));
  return toRos(g, frame_id, stamp);
}

visualization_msgs::MarkerArray gradientArrows(
    const harmonic_nav::Grid<double>& log_u, int spacing, const std_msgs::Header& header,
    const std::function<geometry_msgs::Point(double x, double y)>& direction) {
  visualization_msgs::MarkerArray arr;
  arr.markers.push_back(deleteAll(header, "gradient"));
  const harmonic_nav::GridInfo& wi = log_u.info();
  const int k = spacing;
  const double len = 0.7 * k * wi.resolution;
  int id = 0;
  for (int y = k / 2; y < wi.height; y += k)
    for (int x = k / 2; x < wi.width; x += k) {
      if (!(log_u(x, y) > -HUGE_VAL)) continue;
      const harmonic_nav::Pose2D c = wi.cellCentre(harmonic_nav::Cell{x, y});
      const geometry_msgs::Point d = direction(c.x, c.y);
      if (!(std::hypot(d.x, d.y) > 0.0)) continue;
      visualization_msgs::Marker a;
      a.header = header;
      a.ns = "gradient";
      a.id = id++;
      a.type = visualization_msgs::Marker::ARROW;
      a.action = visualization_msgs::Marker::ADD;
      a.pose.orientation.w = 1.0;
      a.points = {point(c.x, c.y), point(c.x + len * d.x, c.y + len * d.y)};
      a.scale.x = 0.01;
      a.scale.y = 0.025;
      a.scale.z = 0.03;
      a.color = rgba(1.0f, 0.55f, 0.0f, 0.9f);
      arr.markers.push_back(a);
    }
  return arr;
}

}  // namespace harmonic_nav_ros
