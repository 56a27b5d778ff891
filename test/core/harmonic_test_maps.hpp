// Grids shared by the harmonic tests: the shared ROS maps as C-space class grids (0.2 m robot),
// the MovingAI maps as blocked masks, the analytic corridor and seeded random maps.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <string>

#include "harmonic_nav/core/cspace.hpp"
#include "harmonic_nav/core/grid.hpp"
#include "harmonic_nav/core/map_io.hpp"
#include "harmonic_nav/core/movingai.hpp"

namespace harmonic_nav_test {

/// maps/<yaml> (relative to the source tree) grown by a 0.2 m robot: CSpace::cls (0 free).
inline harmonic_nav::Grid<std::uint8_t> rosCSpace(const std::string& yaml) {
  const harmonic_nav::LoadedMap lm =
      harmonic_nav::loadMap(std::string(HARMONIC_NAV_SOURCE_DIR) + "/maps/" + yaml);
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

/// A 1-cell-wide corridor of n free cells in row 1 of an (n + 2) x 3 grid (1 blocked).
inline harmonic_nav::Grid<std::uint8_t> corridor(int n) {
  harmonic_nav::Grid<std::uint8_t> g(n + 2, 3, 1.0, 1);
  for (int x = 1; x <= n; ++x) g(x, 1) = 0;
  return g;
}

/// log sinh(z) for z > 0, stable for large z (the corridor's exact solution).
inline double logSinh(double z) { return z + std::log1p(-std::exp(-2.0 * z)) - std::log(2.0); }

/// w x h cells, each blocked with probability `density`, seeded.
inline harmonic_nav::Grid<std::uint8_t> randomMap(int w, int h, double density,
                                                  std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::bernoulli_distribution blocked(density);
  harmonic_nav::Grid<std::uint8_t> g(w, h, 1.0, 0);
  for (auto& c : g) c = blocked(rng) ? 1 : 0;
  return g;
}

}  // namespace harmonic_nav_test
