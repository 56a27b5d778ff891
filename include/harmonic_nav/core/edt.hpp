// Exact Euclidean distance transform (Felzenszwalb & Huttenlocher, "Distance Transforms of
// Sampled Functions", Theory of Computing 8, 2012), linear time in the number of cells.
//
//   Grid<float> distances = euclideanDistanceTransform(info, is_obstacle, &nearest);
//
// gives, for every cell, the distance in metres from its centre to the centre of the nearest
// obstacle cell (0 on obstacles; +infinity everywhere when the grid has no obstacle), and, when
// `nearest` is given, the row-major index of one such nearest obstacle cell (-1 when there is
// none; among equally near obstacle cells any one may be returned).
//
// Cells are square (GridInfo::resolution metres on each side). The distance is exact: the
// squared distance in cells is an integer dx^2 + dy^2 computed without rounding, the value in
// metres is float(sqrt(dx^2 + dy^2) * resolution) with the square root and product in double.
//
// `is_obstacle` is any callable taking either the row-major index (std::size_t) or the cell
// coordinates (int x, int y) and returning something convertible to bool. It is called exactly
// once per cell.
//
// Method. Two passes of the exact 1D squared transform. (1) Along every column: for a 0/inf
// indicator the 1D lower envelope reduces to the nearest obstacle above and below, found by a
// forward and a backward scan; these scans run row by row over contiguous memory. (2) Along
// every row: the lower envelope of the parabolas (x - q)^2 + g(q)^2 over the columns q with an
// obstacle in their column (FH's algorithm DT(f) with the intersection s of two parabolas),
// then a left-to-right read-out. All line buffers are allocated once per call.
//
// The lower-level squaredDistanceTransform() hands each cell's exact squared distance in
// cells^2 to a sink instead of storing it, so that callers (the C-space builder) can turn it
// into whatever they need in the same pass.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "harmonic_nav/core/grid.hpp"

namespace harmonic_nav {

namespace edt {
/// `nearest` value of a cell when the grid has no obstacle.
constexpr std::int32_t kNoObstacle = -1;
/// Largest width or height accepted: squared cell distances then fit exactly in an int32 and
/// a double, and every row-major index in an int32.
constexpr int kMaxSide = 32768;

namespace detail {

template <class IsObstacle>
inline bool callObstacle(IsObstacle& f, std::size_t idx, int x, int y) {
  if constexpr (std::is_invocable_v<IsObstacle&, std::size_t>) {
    (void)x;
    (void)y;
    return static_cast<bool>(f(idx));
  } else {
    static_assert(std::is_invocable_v<IsObstacle&, int, int>,
                  "is_obstacle must be callable as f(std::size_t index) or f(int x, int y)");
    (void)idx;
    return static_cast<bool>(f(x, y));
  }
}

inline void checkInfo(const GridInfo& info) {
  info.validate();
  if (info.width > kMaxSide || info.height > kMaxSide)
    throw std::invalid_argument("euclideanDistanceTransform: grid " + std::to_string(info.width) +
                                " x " + std::to_string(info.height) +
                                " exceeds the largest side " + std::to_string(kMaxSide));
  if (info.size() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
    throw std::invalid_argument("euclideanDistanceTransform: grid has more cells than int32 indexes");
}

}  // namespace detail
}  // namespace edt

/// The exact squared Euclidean distance transform in cells^2.
///
/// Calls `sink(std::size_t index, double squared_cells)` once for every cell, row by row from
/// row 0, each row left to right. `squared_cells` is the exact integer dx^2 + dy^2 to the
/// nearest obstacle cell (0 on obstacles), or +infinity when the grid has no obstacle. When
/// `nearest` is not null it is resized to the grid's frame and receives the row-major index of a
/// nearest obstacle cell (edt::kNoObstacle when there is none); it is complete when this
/// function returns (not while the sink runs).
template <class IsObstacle, class Sink>
void squaredDistanceTransform(const GridInfo& info, IsObstacle&& is_obstacle, Sink&& sink,
                              Grid<std::int32_t>* nearest = nullptr) {
  edt::detail::checkInfo(info);
  const int w = info.width, h = info.height;
  if (nearest != nullptr) *nearest = Grid<std::int32_t>(info, edt::kNoObstacle);
  if (w == 0 || h == 0) return;
  const std::size_t W = static_cast<std::size_t>(w);

  // Pass 1, columns: g(x, y) = |y - y'| to the nearest obstacle (x, y') of column x, or a value
  // >= kBig when column x has none. Forward scan (rows upwards) then backward scan.
  constexpr std::int32_t kBig = std::int32_t{1} << 30;
  std::vector<std::int32_t> g(info.size());
  std::vector<std::uint8_t> mask;  // obstacle mask, kept only to recover nearest rows
  if (nearest != nullptr) mask.resize(info.size());
  bool any_obstacle = false;
  {
    std::int32_t* row = g.data();
    const std::int32_t* prev = nullptr;
    for (int y = 0; y < h; ++y, row += w) {
      const std::size_t base = static_cast<std::size_t>(y) * W;
      for (int x = 0; x < w; ++x) {
        const bool obs = edt::detail::callObstacle(is_obstacle, base + static_cast<std::size_t>(x), x, y);
        if (nearest != nullptr) mask[base + static_cast<std::size_t>(x)] = obs ? 1 : 0;
        any_obstacle = any_obstacle || obs;
        const std::int32_t up = prev != nullptr ? prev[x] + 1 : kBig;
        row[x] = obs ? 0 : (up < kBig ? up : kBig);
      }
      prev = row;
    }
  }
  if (!any_obstacle) {
    const double inf = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < info.size(); ++i) sink(i, inf);
    return;
  }
  for (int y = h - 2; y >= 0; --y) {
    std::int32_t* row = g.data() + static_cast<std::size_t>(y) * W;
    const std::int32_t* above = row + w;
    for (int x = 0; x < w; ++x) {
      const std::int32_t cand = above[x] + 1;
      row[x] = cand < row[x] ? cand : row[x];
    }
  }

  // Pass 2, rows: lower envelope of the parabolas p_q(x) = (x - q)^2 + g(q)^2, q over the
  // columns with a finite g. Stored as v (apex column), F = g(q)^2 + q^2, and z (where the
  // parabola starts to be the lowest). With integer inputs the intersections are rationals with
  // denominators <= 2w, so double arithmetic decides every comparison against an integer x
  // correctly (a tie at an integer x means both parabolas give the same value there).
  std::vector<int> v(W);
  std::vector<double> F(W);
  std::vector<double> z(W + 1);
  const double inf = std::numeric_limits<double>::infinity();
  for (int y = 0; y < h; ++y) {
    const std::size_t base = static_cast<std::size_t>(y) * W;
    const std::int32_t* row = g.data() + base;
    int k = -1;
    for (int q = 0; q < w; ++q) {
      const std::int32_t gq = row[q];
      if (gq >= kBig) continue;
      const double dq = static_cast<double>(q);
      const double Fq = static_cast<double>(gq) * static_cast<double>(gq) + dq * dq;
      double s = -inf;
      while (k >= 0) {
        s = (Fq - F[static_cast<std::size_t>(k)]) / (2.0 * (dq - static_cast<double>(v[static_cast<std::size_t>(k)])));
        if (s <= z[static_cast<std::size_t>(k)])
          --k;
        else
          break;
      }
      ++k;
      const std::size_t K = static_cast<std::size_t>(k);
      v[K] = q;
      F[K] = Fq;
      z[K] = k == 0 ? -inf : s;
    }
    // k >= 0 here: every row meets every column, and some column has an obstacle.
    z[static_cast<std::size_t>(k) + 1] = inf;
    std::size_t j = 0;
    for (int x = 0; x < w; ++x) {
      const double dx = static_cast<double>(x);
      while (z[j + 1] < dx) ++j;
      const int q = v[j];
      const double ddx = static_cast<double>(x - q);
      const double gq = static_cast<double>(row[q]);
      sink(base + static_cast<std::size_t>(x), ddx * ddx + gq * gq);
      if (nearest != nullptr) {
        // The nearest obstacle of column q seen from row y lies at row y - g or y + g.
        const int gy = row[q];
        const int below = y - gy;
        const int ny = (below >= 0 && mask[static_cast<std::size_t>(below) * W + static_cast<std::size_t>(q)] != 0)
                           ? below
                           : y + gy;
        (*nearest)[base + static_cast<std::size_t>(x)] =
            static_cast<std::int32_t>(static_cast<std::size_t>(ny) * W + static_cast<std::size_t>(q));
      }
    }
  }
}

/// Distances in metres from every cell centre to the nearest obstacle cell centre (see above).
template <class IsObstacle>
Grid<float> euclideanDistanceTransform(const GridInfo& info, IsObstacle&& is_obstacle,
                                       Grid<std::int32_t>* nearest = nullptr) {
  edt::detail::checkInfo(info);
  Grid<float> out(info, 0.0f);
  float* d = out.data().data();
  const double res = info.resolution;
  squaredDistanceTransform(
      info, std::forward<IsObstacle>(is_obstacle),
      [d, res](std::size_t i, double sq) { d[i] = static_cast<float>(std::sqrt(sq) * res); }, nearest);
  return out;
}

/// Convenience: the transform of an occupancy grid, obstacles where value >= occupied_threshold.
inline Grid<float> euclideanDistanceTransform(const OccupancyGrid& map, int occupied_threshold = 65,
                                              Grid<std::int32_t>* nearest = nullptr) {
  const std::int8_t* m = map.data().data();
  return euclideanDistanceTransform(
      map.info(), [m, occupied_threshold](std::size_t i) { return m[i] >= occupied_threshold; }, nearest);
}

}  // namespace harmonic_nav
