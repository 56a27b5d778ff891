// harmonic_nav_team's picture: the sectors (searched ones tinted), hidden obstacles, every
// robot's trajectory, the targets (small: green, big: orange, hollow marks where they were) and
// the goal with its region, drawn with core/render.hpp.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "harmonic_nav/core/geometry.hpp"
#include "harmonic_nav/core/render.hpp"
#include "harmonic_nav/core/team/simulator.hpp"

namespace harmonic_nav {
namespace team_tool {

inline void drawCircle(RgbImage& img, const GridInfo& info, int scale, const team::Vec2& c,
                       double r, render::Colour col) {
  std::vector<Pose2D> ring;
  for (int k = 0; k <= 48; ++k) {
    const double a = 2.0 * kPi * k / 48.0;
    ring.push_back(Pose2D{c.x() + r * std::cos(a), c.y() + r * std::sin(a), 0});
  }
  render::drawPath(img, info, scale, ring, col, 1);
}

/// The map cut to its known cells (a map_server map is mostly unknown around the building).
inline OccupancyGrid cropToKnown(const OccupancyGrid& m, int margin = 4) {
  const GridInfo& in = m.info();
  int x0 = in.width, y0 = in.height, x1 = -1, y1 = -1;
  for (int y = 0; y < in.height; ++y)
    for (int x = 0; x < in.width; ++x)
      if (m(x, y) >= 0)
        x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
  if (x1 < 0 || std::cos(in.origin.yaw) < 1.0 - 1e-12) return m;
  x0 = std::max(0, x0 - margin), y0 = std::max(0, y0 - margin);
  x1 = std::min(in.width - 1, x1 + margin), y1 = std::min(in.height - 1, y1 + margin);
  GridInfo out = in;
  out.width = x1 - x0 + 1;
  out.height = y1 - y0 + 1;
  out.origin.x = in.origin.x + x0 * in.resolution;
  out.origin.y = in.origin.y + y0 * in.resolution;
  OccupancyGrid c(out, occupancy::kUnknown);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) c(x, y) = m(x0 + x, y0 + y);
  return c;
}

inline RgbImage drawTeam(const team::TeamScenario& sc_in, const team::TeamResult& res,
                         const std::vector<int>& searched, double goal_radius) {
  team::TeamScenario sc = sc_in;
  sc.map = cropToKnown(sc_in.map);
  const GridInfo& info = sc.map.info();
  const int scale = render::autoScale(info, 900);
  RgbImage img = render::drawOccupancy(sc.map, scale);
  // Searched sectors: light blue over their free cells; every sector's outline in grey.
  for (int s : searched) {
    const team::Sector& q = sc.sectors[static_cast<std::size_t>(s)];
    Cell c0, c1;
    info.worldToCell(q.x0 + 1e-6, q.y0 + 1e-6, c0);
    info.worldToCell(q.x1 - 1e-6, q.y1 - 1e-6, c1);
    for (int y = std::max(0, c0.y); y <= std::min(info.height - 1, c1.y); ++y)
      for (int x = std::max(0, c0.x); x <= std::min(info.width - 1, c1.x); ++x)
        if (sc.map(x, y) == 0)
          render::fillCell(img, info, scale, x, y, render::Colour{225, 238, 250});
  }
  for (const team::Sector& q : sc.sectors) {
    const std::vector<Pose2D> box{
        {q.x0, q.y0, 0}, {q.x1, q.y0, 0}, {q.x1, q.y1, 0}, {q.x0, q.y1, 0}, {q.x0, q.y0, 0}};
    render::drawPath(img, info, scale, box, render::Colour{200, 200, 200}, 1);
  }
  for (const team::ObstacleInfo& o : sc.obstacles)
    drawCircle(img, info, scale, o.centre, o.radius, render::Colour{60, 60, 60});
  drawCircle(img, info, scale, sc.goal, goal_radius, render::Colour{230, 120, 120});
  const std::size_t n = res.trajectories.size();
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<Pose2D> path;
    for (const auto& p : res.trajectories[i]) path.push_back(Pose2D{p.x(), p.y(), 0.0});
    render::drawPath(img, info, scale, path,
                     render::ramp(n > 1 ? 0.1 + 0.8 * static_cast<double>(i) / (n - 1) : 0.5), 1);
  }
  for (const team::WorldTarget& t : sc.targets) {
    const render::Colour c = t.big ? render::Colour{240, 140, 20} : render::Colour{30, 170, 60};
    drawCircle(img, info, scale, t.position, t.big ? 0.15 : 0.1, c);
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (res.trajectories[i].empty()) continue;
    const auto& e = res.trajectories[i].back();
    render::drawMarker(img, info, scale, Pose2D{e.x(), e.y(), 0}, render::Colour{20, 60, 230}, 3);
  }
  render::drawMarker(img, info, scale, Pose2D{sc.goal.x(), sc.goal.y(), 0},
                     render::Colour{220, 30, 30}, 6);
  return img;
}

}  // namespace team_tool
}  // namespace harmonic_nav
