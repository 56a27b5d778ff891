// The separating-axis test on convex polygons, with the minimum translation distance: the
// brute-force oracle that the GJK/EPA queries of collision.hpp are checked (test_collision) and
// timed (bench_collision) against. O(n m) per pair; not used on any planning path. ROS-free.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

#include "harmonic_nav/core/geometry.hpp"

namespace harmonic_nav {
namespace collision {

/// True when the closed convex polygons `a` and `b` (vertices in order) overlap or touch; then
/// `*mtd`, when given, is the least translation along an edge normal that separates them.
inline bool satOverlap(const std::vector<Vec2>& a, const std::vector<Vec2>& b,
                       double* mtd = nullptr) {
  double best = 1e300;
  for (int pass = 0; pass < 2; ++pass) {
    const auto& p = pass == 0 ? a : b;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec2 e = p[(i + 1) % p.size()] - p[i];
      const Vec2 n = Vec2(e.y(), -e.x()).normalized();
      double amin = 1e300, amax = -1e300, bmin = 1e300, bmax = -1e300;
      for (const Vec2& q : a) amin = std::min(amin, q.dot(n)), amax = std::max(amax, q.dot(n));
      for (const Vec2& q : b) bmin = std::min(bmin, q.dot(n)), bmax = std::max(bmax, q.dot(n));
      if (amax < bmin || bmax < amin) return false;
      best = std::min(best, std::min(amax - bmin, bmax - amin));
    }
  }
  if (mtd) *mtd = best;
  return true;
}

}  // namespace collision
}  // namespace harmonic_nav
