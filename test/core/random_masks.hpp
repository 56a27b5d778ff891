// Random traversability masks for the planners' property tests (1 = traversable, 0 = blocked),
// seeded so that a failure is reproducible.
#pragma once

#include <algorithm>
#include <cstdint>
#include <random>

#include "harmonic_nav/core/grid.hpp"

namespace harmonic_nav_test {

using Mask = harmonic_nav::Grid<std::uint8_t>;

/// Each cell blocked with probability p_blocked.
inline Mask randomMask(int w, int h, double p_blocked, std::mt19937& rng, double resolution = 1.0) {
  std::bernoulli_distribution blocked(p_blocked);
  Mask m(w, h, resolution, 1);
  for (auto& v : m) v = blocked(rng) ? 0 : 1;
  return m;
}
inline Mask randomMask(int w, int h, double p_blocked, unsigned seed) {
  std::mt19937 rng(seed);
  return randomMask(w, h, p_blocked, rng);
}

/// `rects` blocked axis-aligned rectangles of 1 .. max_side cells a side (clipped at the border).
inline Mask randomRectangles(std::mt19937& rng, int w, int h, int rects, int max_side) {
  Mask m(w, h, 1.0, 1);
  std::uniform_int_distribution<int> X(0, w - 1), Y(0, h - 1), S(1, max_side);
  for (int r = 0; r < rects; ++r) {
    const int x0 = X(rng), y0 = Y(rng), sx = S(rng), sy = S(rng);
    for (int y = y0; y < std::min(h, y0 + sy); ++y)
      for (int x = x0; x < std::min(w, x0 + sx); ++x) m(x, y) = 0;
  }
  return m;
}

/// A uniformly drawn traversable cell (the mask must have one).
inline harmonic_nav::Cell randomFree(const Mask& m, std::mt19937& rng) {
  std::uniform_int_distribution<int> X(0, m.width() - 1), Y(0, m.height() - 1);
  for (;;) {
    const harmonic_nav::Cell c{X(rng), Y(rng)};
    if (m[c]) return c;
  }
}

inline bool freeAt(const Mask& m, int x, int y) { return m.inBounds(x, y) && m(x, y); }

}  // namespace harmonic_nav_test
