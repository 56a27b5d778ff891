// harmonic_nav_swarm's picture: seed 003's Fig. 12 (every robot's trajectory, the obstacles,
// the goal and its region), drawn with core/render.hpp.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "harmonic_nav/core/geometry.hpp"
#include "harmonic_nav/core/render.hpp"
#include "harmonic_nav/core/swarm/simulator.hpp"

namespace harmonic_nav {
namespace swarm_tool {

inline RgbImage drawTrajectories(const swarm::Scenario& sc, const swarm::SimResult& res,
                                 double goal_radius) {
  const GridInfo& info = sc.map.info();
  const int scale = render::autoScale(info, 960);
  RgbImage img = render::drawOccupancy(sc.map, scale);
  for (const swarm::Box& b : sc.dead_ends) {  // dead-end passageways, lightly tinted
    Cell c0, c1;
    info.worldToCell(b.x0, b.y0, c0);
    info.worldToCell(b.x1, b.y1, c1);
    for (int y = std::max(0, c0.y); y <= std::min(info.height - 1, c1.y); ++y)
      for (int x = std::max(0, c0.x); x <= std::min(info.width - 1, c1.x); ++x)
        if (sc.map(x, y) == 0)
          render::fillCell(img, info, scale, x, y, render::Colour{245, 235, 215});
  }
  // The goal region's circle.
  std::vector<Pose2D> ring;
  for (int k = 0; k <= 96; ++k) {
    const double a = 2.0 * kPi * k / 96.0;
    ring.push_back(Pose2D{sc.goal.x() + goal_radius * std::cos(a),
                          sc.goal.y() + goal_radius * std::sin(a), 0});
  }
  render::drawPath(img, info, scale, ring, render::Colour{230, 120, 120}, 1);
  const std::size_t n = res.trajectories.size();
  for (std::size_t i = 0; i < n; ++i) {
    const auto& t = res.trajectories[i];
    std::vector<Pose2D> path;
    path.reserve(t.size());
    for (const auto& p : t) path.push_back(Pose2D{p.x(), p.y(), 0.0});
    const render::Colour c =
        render::ramp(n > 1 ? 0.1 + 0.8 * static_cast<double>(i) / (n - 1) : 0.5);
    render::drawPath(img, info, scale, path, c, 1);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const auto& t = res.trajectories[i];
    if (t.empty()) continue;
    render::drawMarker(img, info, scale, Pose2D{t.front().x(), t.front().y(), 0},
                       render::Colour{120, 120, 120}, 2);
    render::drawMarker(img, info, scale, Pose2D{t.back().x(), t.back().y(), 0},
                       render::Colour{20, 60, 230}, 3);
  }
  render::drawMarker(img, info, scale, Pose2D{sc.goal.x(), sc.goal.y(), 0},
                     render::Colour{220, 30, 30}, 6);
  return img;
}

}  // namespace swarm_tool
}  // namespace harmonic_nav
