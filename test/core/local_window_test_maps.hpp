// What the local window's tests share (test_local_window, test_hit_layer, test_window_field,
// test_steering_controller): the real lse_arena map and its C-space, fans of beams, the hit
// cells of a map with hits.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "harmonic_nav/core/cspace.hpp"
#include "harmonic_nav/core/grid.hpp"
#include "harmonic_nav/core/map_io.hpp"

namespace harmonic_nav_test {

/// maps/lse_arena (0.05 m cells, origin (0, 0)).
inline const harmonic_nav::OccupancyGrid& arena() {
  static const harmonic_nav::OccupancyGrid g =
      harmonic_nav::loadMap(std::string(HARMONIC_NAV_SOURCE_DIR) + "/maps/lse_arena/lse_arena.yaml")
          .grid;
  return g;
}

/// lse_arena's C-space for a robot of `radius` [m] with `tolerance` [m].
inline harmonic_nav::CSpace cspaceOf(double radius, double tolerance) {
  harmonic_nav::CSpaceOptions o;
  o.robot_radius = radius;
  o.tolerance = tolerance;
  return harmonic_nav::buildCSpace(arena(), o);
}

/// A fan of beams from `origin` over [a0, a1] (rad), `n` beams ending `range` [m] away: the
/// points where they end.
inline std::vector<harmonic_nav::Pose2D> fan(const harmonic_nav::Pose2D& origin, double a0,
                                             double a1, int n, double range) {
  std::vector<harmonic_nav::Pose2D> out;
  for (int i = 0; i < n; ++i) {
    const double a = a0 + (a1 - a0) * i / (n - 1);
    out.push_back(
        harmonic_nav::Pose2D{origin.x + range * std::cos(a), origin.y + range * std::sin(a), 0.0});
  }
  return out;
}

/// The hit cells: blocked(cell) with the hits, free in the static C-space `cs`.
template <class Blocked>
std::vector<harmonic_nav::Cell> hitCellsOf(Blocked&& blocked, const harmonic_nav::CSpace& cs) {
  std::vector<harmonic_nav::Cell> out;
  const harmonic_nav::GridInfo& gi = cs.cls.info();
  for (int y = 0; y < gi.height; ++y)
    for (int x = 0; x < gi.width; ++x)
      if (cs.cls(x, y) == harmonic_nav::cspace::kFree && blocked(harmonic_nav::Cell{x, y}))
        out.push_back(harmonic_nav::Cell{x, y});
  return out;
}

}  // namespace harmonic_nav_test
