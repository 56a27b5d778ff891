#include "harmonic_nav/ros/costmap.hpp"

#include <algorithm>

#include "harmonic_nav/core/cspace.hpp"
#include "harmonic_nav/ros/conversions.hpp"

namespace harmonic_nav_ros {

namespace cost = harmonic_nav::cost;

std::int8_t costmapValue(std::uint8_t c) {
  if (c == cost::kFree) return 0;
  if (c == cost::kInscribed) return 99;
  if (c == cost::kLethal) return 100;
  if (c == cost::kUnknown) return -1;
  return static_cast<std::int8_t>(1 + (97 * (c - 1)) / 251);
}

harmonic_nav::Grid<std::uint8_t> layeredCosts(
    const harmonic_nav::Grid<std::uint8_t>& static_cost, const harmonic_nav::GridInfo& area,
    const std::function<bool(const harmonic_nav::Cell&)>& hit) {
  harmonic_nav::Grid<std::uint8_t> out(area, cost::kUnknown);
  const harmonic_nav::GridInfo& gi = static_cost.info();
  for (int y = 0; y < area.height; ++y)
    for (int x = 0; x < area.width; ++x) {
      const harmonic_nav::Pose2D p = area.cellCentre(harmonic_nav::Cell{x, y});
      harmonic_nav::Cell c;
      if (!gi.worldToCell(p.x, p.y, c)) continue;
      std::uint8_t v = static_cost[c];
      if (hit && hit(c) && (v == cost::kUnknown || v < cost::kInscribed)) v = cost::kInscribed;
      out(x, y) = v;
    }
  return out;
}

nav_msgs::OccupancyGrid costmapGrid(const harmonic_nav::Grid<std::uint8_t>& costs,
                                    const std::string& frame_id, const ros::Time& stamp) {
  harmonic_nav::OccupancyGrid g(costs.info(), 0);
  for (std::size_t i = 0; i < costs.size(); ++i) g[i] = costmapValue(costs[i]);
  return toRos(g, frame_id, stamp);
}

bool costmapUpdate(const nav_msgs::OccupancyGrid& before, const nav_msgs::OccupancyGrid& after,
                   map_msgs::OccupancyGridUpdate& update) {
  const nav_msgs::MapMetaData &a = before.info, &b = after.info;
  if (a.width != b.width || a.height != b.height || a.resolution != b.resolution ||
      a.origin.position.x != b.origin.position.x || a.origin.position.y != b.origin.position.y ||
      a.origin.orientation.z != b.origin.orientation.z ||
      a.origin.orientation.w != b.origin.orientation.w || before.data.size() != after.data.size())
    return false;
  const int w = static_cast<int>(b.width), h = static_cast<int>(b.height);
  int x0 = w, y0 = h, x1 = -1, y1 = -1;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t i =
          static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
      if (before.data[i] == after.data[i]) continue;
      x0 = std::min(x0, x), x1 = std::max(x1, x);
      y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
  update = map_msgs::OccupancyGridUpdate();
  update.header = after.header;
  if (x1 < 0) return true;  // nothing changed: 0 x 0
  update.x = x0;
  update.y = y0;
  update.width = static_cast<std::uint32_t>(x1 - x0 + 1);
  update.height = static_cast<std::uint32_t>(y1 - y0 + 1);
  update.data.reserve(update.width * update.height);
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x)
      update.data.push_back(after.data[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) +
                                       static_cast<std::size_t>(x)]);
  return true;
}

}  // namespace harmonic_nav_ros
