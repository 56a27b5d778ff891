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
// then a left-to-right read-out. Intersections are compared exactly by integer
// cross-multiplication (no division, no rounding). Buffers are reused between calls.
//
// The lower-level squaredDistanceTransform() hands each row of exact squared distances in
// cells^2 (int64) to a sink instead of storing them, so that callers (the C-space builder) can
// turn them into whatever they need in the same pass.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "harmonic_nav/core/occupancy.hpp"
#include "harmonic_nav/core/grid.hpp"

namespace harmonic_nav {

namespace edt {
/// `nearest` value of a cell when the grid has no obstacle.
constexpr std::int32_t kNoObstacle = -1;
/// Squared distance handed to a row sink when the grid has no obstacle.
constexpr std::int64_t kNoObstacleSquared = std::numeric_limits<std::int64_t>::max();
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

/// Line and column buffers of squaredDistanceTransform, reused between calls of one thread.
struct Workspace {
  std::vector<std::int32_t> g;
  std::vector<std::int64_t> out;
  std::vector<int> v;
  std::vector<std::int64_t> F, zn, zd;
  std::vector<std::uint8_t> mask;
  bool busy = false;  ///< in use by a call on this thread (a nested call then uses its own)
};
inline Workspace& workspace() {
  thread_local Workspace ws;
  return ws;
}
/// Marks the thread's workspace busy for the life of a call.
class WorkspaceLease {
 public:
  WorkspaceLease() : shared_(workspace()) {
    if (!shared_.busy) {
      shared_.busy = true;
      ws_ = &shared_;
    } else {
      ws_ = &own_;  // a nested call (from is_obstacle or a row sink): private buffers
    }
  }
  ~WorkspaceLease() {
    if (ws_ == &shared_) shared_.busy = false;
  }
  WorkspaceLease(const WorkspaceLease&) = delete;
  WorkspaceLease& operator=(const WorkspaceLease&) = delete;
  Workspace& get() { return *ws_; }

 private:
  Workspace& shared_;
  Workspace own_;
  Workspace* ws_ = nullptr;
};

inline void checkInfo(const GridInfo& info) {
  info.validate();
  if (info.width > kMaxSide || info.height > kMaxSide)
    throw std::invalid_argument("euclideanDistanceTransform: grid " + std::to_string(info.width) +
                                " x " + std::to_string(info.height) +
                                " exceeds the largest side " + std::to_string(kMaxSide));
  if (info.size() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
    throw std::invalid_argument(
        "euclideanDistanceTransform: grid has more cells than int32 indexes");
}

}  // namespace detail
}  // namespace edt

/// The exact squared Euclidean distance transform in cells^2.
///
/// Calls `row_sink(int y, const std::int64_t* squared)` once for every row y = 0 .. height-1,
/// in that order; squared[x] (x = 0 .. width-1) is the exact dx^2 + dy^2 from cell (x, y) to its
/// nearest obstacle cell (0 on obstacles), or edt::kNoObstacleSquared when the grid has none.
/// The buffer is only valid during the call. When `nearest` is not null it is resized to the
/// grid's frame and receives the row-major index of a nearest obstacle cell (edt::kNoObstacle
/// when there is none); row y of it is complete when row_sink is called for row y.
///
/// Working buffers (about 4 bytes per cell plus a few per column) are kept per thread and
/// reused by later calls (a nested call from `is_obstacle` or `row_sink` gets its own).
template <class IsObstacle, class RowSink>
void squaredDistanceTransform(const GridInfo& info, IsObstacle&& is_obstacle, RowSink&& row_sink,
                              Grid<std::int32_t>* nearest = nullptr) {
  edt::detail::checkInfo(info);
  const int w = info.width, h = info.height;
  if (nearest != nullptr) *nearest = Grid<std::int32_t>(info, edt::kNoObstacle);
  if (w == 0 || h == 0) return;
  const std::size_t W = static_cast<std::size_t>(w);
  // Buffers are kept per thread between calls: a fresh multi-megabyte allocation per call costs
  // as much in page faults as a third of the transform.
  edt::detail::WorkspaceLease lease;
  edt::detail::Workspace& ws = lease.get();
  if (ws.g.size() < info.size()) ws.g.resize(info.size());
  if (ws.out.size() < W) ws.out.resize(W);
  if (ws.v.size() < W) {
    ws.v.resize(W);
    ws.F.resize(W);
    ws.zn.resize(W);
    ws.zd.resize(W);
  }
  std::int64_t* out = ws.out.data();

  // Pass 1, columns: g(x, y) = |y - y'| to the nearest obstacle (x, y') of column x, or a value
  // >= kBig when column x has none. Forward scan (rows upwards) then backward scan, each row
  // by row over contiguous memory.
  constexpr std::int32_t kBig = std::int32_t{1} << 30;
  std::int32_t* const g = ws.g.data();  // every value of the grid's extent is written below
  // Obstacle mask, kept only to recover the rows of nearest obstacles.
  if (nearest != nullptr && ws.mask.size() < info.size()) ws.mask.resize(info.size());
  std::uint8_t* const mask = ws.mask.data();
  bool any_obstacle = false;
  for (int y = 0; y < h; ++y) {
    const std::size_t base = static_cast<std::size_t>(y) * W;
    std::int32_t* row = g + base;
    const std::int32_t* prev = y > 0 ? row - w : nullptr;
    for (int x = 0; x < w; ++x) {
      const bool obs =
          edt::detail::callObstacle(is_obstacle, base + static_cast<std::size_t>(x), x, y);
      if (nearest != nullptr) mask[base + static_cast<std::size_t>(x)] = obs ? 1 : 0;
      any_obstacle = any_obstacle || obs;
      const std::int32_t up = prev != nullptr ? prev[x] + 1 : kBig;
      row[x] = obs ? 0 : (up < kBig ? up : kBig);
    }
  }
  if (!any_obstacle) {
    std::fill(out, out + W, edt::kNoObstacleSquared);
    for (int y = 0; y < h; ++y) row_sink(y, static_cast<const std::int64_t*>(out));
    return;
  }
  for (int y = h - 2; y >= 0; --y) {
    std::int32_t* row = g + static_cast<std::size_t>(y) * W;
    const std::int32_t* above = row + w;
    for (int x = 0; x < w; ++x) {
      const std::int32_t cand = above[x] + 1;
      row[x] = cand < row[x] ? cand : row[x];
    }
  }

  // Pass 2, rows: FH's lower envelope of the parabolas p_q(x) = (x - q)^2 + g(q)^2 over the
  // columns q with a finite g. Kept as v (apex column), F = g(q)^2 + q^2 and the abscissa
  // z = zn / zd from which the parabola is the lowest, zn = F_q - F_prev, zd = 2 (q - prev) > 0.
  // Comparisons of these rationals are made by cross-multiplication in int64, exactly (|zn| <
  // 2^32, zd <= 2^16), with no division.
  int* const v = ws.v.data();
  std::int64_t* const F = ws.F.data();
  std::int64_t* const zn = ws.zn.data();
  std::int64_t* const zd = ws.zd.data();
  for (int y = 0; y < h; ++y) {
    const std::size_t base = static_cast<std::size_t>(y) * W;
    const std::int32_t* row = g + base;
    int k = -1;
    for (int q = 0; q < w; ++q) {
      const std::int64_t gq = row[q];
      if (gq >= kBig) continue;
      const std::int64_t Fq = gq * gq + static_cast<std::int64_t>(q) * q;
      if (k < 0) {
        k = 0;
        v[0] = q;
        F[0] = Fq;
        continue;
      }
      std::int64_t n, d;
      for (;;) {
        const std::size_t K = static_cast<std::size_t>(k);
        n = Fq - F[K];
        d = 2 * static_cast<std::int64_t>(q - v[K]);
        // s = n / d <= z[k] = zn[k] / zd[k]: parabola k is nowhere the lowest any more.
        if (k > 0 && n * zd[K] <= zn[K] * d)
          --k;
        else
          break;
      }
      ++k;
      const std::size_t K = static_cast<std::size_t>(k);
      v[K] = q;
      F[K] = Fq;
      zn[K] = n;
      zd[K] = d;
    }
    // k >= 0 here: every row meets every column, and some column has an obstacle.
    int j = 0;
    for (int x = 0; x < w; ++x) {
      // Advance while parabola j + 1 starts at or before x (z[j+1] < x; ties give equal values).
      while (j < k && zn[static_cast<std::size_t>(j) + 1] <
                          static_cast<std::int64_t>(x) * zd[static_cast<std::size_t>(j) + 1])
        ++j;
      const int q = v[static_cast<std::size_t>(j)];
      const std::int64_t ddx = x - q;
      const std::int64_t gq = row[q];
      out[static_cast<std::size_t>(x)] = ddx * ddx + gq * gq;
      if (nearest != nullptr) {
        // The nearest obstacle of column q seen from row y lies at row y - g or y + g.
        const int gy = row[q];
        const int below = y - gy;
        const int ny =
            (below >= 0 &&
             mask[static_cast<std::size_t>(below) * W + static_cast<std::size_t>(q)] != 0)
                ? below
                : y + gy;
        (*nearest)[base + static_cast<std::size_t>(x)] = static_cast<std::int32_t>(
            static_cast<std::size_t>(ny) * W + static_cast<std::size_t>(q));
      }
    }
    row_sink(y, static_cast<const std::int64_t*>(out));
  }
}

/// Distances in metres from every cell centre to the nearest obstacle cell centre (see above).
template <class IsObstacle>
Grid<float> euclideanDistanceTransform(const GridInfo& info, IsObstacle&& is_obstacle,
                                       Grid<std::int32_t>* nearest = nullptr) {
  edt::detail::checkInfo(info);
  Grid<float> result(info, 0.0f);
  float* d = result.data().data();
  const double res = info.resolution;
  const std::size_t W = static_cast<std::size_t>(info.width);
  // float(sqrt(sq) * res) looked up for the small squared distances that most cells have (a
  // table lookup is cheaper than a double square root), computed for the others.
  const double max_sq = info.empty() ? 0.0
                                     : static_cast<double>(info.width - 1) * (info.width - 1) +
                                           static_cast<double>(info.height - 1) * (info.height - 1);
  const std::size_t table_n = static_cast<std::size_t>(
      std::min({max_sq + 1.0, 65536.0, static_cast<double>(info.size() / 8)}));
  std::vector<float> table(table_n);
  for (std::size_t i = 0; i < table_n; ++i)
    table[i] = static_cast<float>(std::sqrt(static_cast<double>(i)) * res);
  const float* tab = table.data();
  const std::int64_t tab_n = static_cast<std::int64_t>(table_n);
  squaredDistanceTransform(
      info, std::forward<IsObstacle>(is_obstacle),
      [d, res, W, tab, tab_n](int y, const std::int64_t* sq) {
        float* row = d + static_cast<std::size_t>(y) * W;
        for (std::size_t x = 0; x < W; ++x) {
          const std::int64_t s = sq[x];
          row[x] = s < tab_n ? tab[static_cast<std::size_t>(s)]
                   : s == edt::kNoObstacleSquared
                       ? std::numeric_limits<float>::infinity()
                       : static_cast<float>(std::sqrt(static_cast<double>(s)) * res);
        }
      },
      nearest);
  return result;
}

/// Convenience: the transform of an occupancy grid, obstacles where value >= occupied_threshold.
inline Grid<float> euclideanDistanceTransform(
    const OccupancyGrid& map, int occupied_threshold = occupancy::kOccupiedThreshold,
    Grid<std::int32_t>* nearest = nullptr) {
  const std::int8_t* m = map.data().data();
  return euclideanDistanceTransform(
      map.info(), [m, occupied_threshold](std::size_t i) { return m[i] >= occupied_threshold; },
      nearest);
}

}  // namespace harmonic_nav
