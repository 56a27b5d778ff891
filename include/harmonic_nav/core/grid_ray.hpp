// Rays through a grid in grid coordinates (cell (i, j) is [i, i+1) x [j, j+1)): the clip to the
// grid's rectangle and Amanatides & Woo's cell traversal, once for the simulated laser
// (sim::castRay) and the laser-hit layer's beam clearing (navigation::forEachCellOnRay).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "harmonic_nav/core/grid.hpp"

namespace harmonic_nav {
namespace grid_ray {

/// Clips the ray p + t d, t in [t0, t1], to the rectangle [0, width] x [0, height] (slab
/// method): narrows [t0, t1] and returns false when the ray misses it. A ray parallel to an
/// axis is inside only for 0 <= p < the rectangle's side.
inline bool clip(double px, double py, double dx, double dy, double width, double height,
                 double& t0, double& t1) {
  auto slab = [&](double p, double d, double hi) {
    if (d == 0.0) return p >= 0.0 && p < hi;
    double ta = (0.0 - p) / d, tb = (hi - p) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    return t0 <= t1;
  };
  return slab(px, dx, width) && slab(py, dy, height);
}

/// The cell where a ray clipped to [t0, ...] starts (nudged inside when it enters through the
/// rectangle's border at t0 > 0), clamped to the grid.
inline Cell entryCell(double px, double py, double dx, double dy, double t0, int width,
                      int height) {
  const double te = t0 > 0.0 ? t0 + 1e-9 : 0.0;
  return Cell{std::clamp(static_cast<int>(std::floor(px + te * dx)), 0, width - 1),
              std::clamp(static_cast<int>(std::floor(py + te * dy)), 0, height - 1)};
}

/// Walks the cells the ray p + t d crosses, from cell `c` (entered at t0) while the entry
/// parameter stays <= t1 and the cell is inside the width x height grid: f(cell, t_entry) for
/// each, in order, until f returns false. t is measured from p in units of |d|.
template <class F>
void walk(double px, double py, double dx, double dy, Cell c, double t0, double t1, int width,
          int height, F&& f) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const int sx = dx > 0.0 ? 1 : -1, sy = dy > 0.0 ? 1 : -1;
  // t of the next vertical / horizontal cell boundary crossing.
  double tx = dx != 0.0 ? ((c.x + (dx > 0.0 ? 1 : 0)) - px) / dx : kInf;
  double ty = dy != 0.0 ? ((c.y + (dy > 0.0 ? 1 : 0)) - py) / dy : kInf;
  const double ddx = dx != 0.0 ? 1.0 / std::abs(dx) : kInf;
  const double ddy = dy != 0.0 ? 1.0 / std::abs(dy) : kInf;
  double t = t0;
  while (t <= t1) {
    if (c.x < 0 || c.y < 0 || c.x >= width || c.y >= height) return;
    if (!f(c, t)) return;
    if (tx < ty) {
      t = tx;
      tx += ddx;
      c.x += sx;
    } else {
      t = ty;
      ty += ddy;
      c.y += sy;
    }
  }
}

}  // namespace grid_ray
}  // namespace harmonic_nav
