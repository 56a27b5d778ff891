// Map loading shared by the harmonic tests: the shared ROS maps as C-space class grids (0.2 m
// robot) and the MovingAI maps as blocked masks.
#pragma once

#include <cstdint>
#include <string>

#include "harmonic_nav/core/cspace.hpp"
#include "harmonic_nav/core/grid.hpp"
#include "harmonic_nav/core/map_io.hpp"
#include "harmonic_nav/core/movingai.hpp"

namespace harmonic_nav_test {

/// maps/<yaml> (relative to the source tree) grown by a 0.2 m robot: CSpace::cls (0 free).
inline harmonic_nav::Grid<std::uint8_t> rosCSpace(const std::string& yaml) {
  const harmonic_nav::LoadedMap lm = harmonic_nav::loadMap(std::string(HARMONIC_NAV_SOURCE_DIR) + "/maps/" + yaml);
  harmonic_nav::CSpaceOptions o;
  o.robot_radius = 0.2;
  return harmonic_nav::buildCSpace(lm.grid, o).cls;
}

/// test/data/movingai/<name> as a mask: 1 blocked, 0 passable.
inline harmonic_nav::Grid<std::uint8_t> movingAi(const std::string& name) {
  const harmonic_nav::MovingAiMap m =
      harmonic_nav::loadMovingAiMap(std::string(HARMONIC_NAV_TEST_DATA) + "/movingai/" + name);
  harmonic_nav::Grid<std::uint8_t> cls(m.grid.info(), 0);
  for (std::size_t i = 0; i < cls.size(); ++i) cls[i] = m.grid[i] != 0 ? 1 : 0;
  return cls;
}

}  // namespace harmonic_nav_test
