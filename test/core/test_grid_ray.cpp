// grid_ray (core/grid_ray.hpp), the traversal under sim::castRay and the hit layer's clearing,
// against dense sampling of the ray: the cells walked are exactly the cells the ray's points
// fall in, in order, 4-adjacent, each with the parameter where the ray enters it.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "harmonic_nav/core/grid_ray.hpp"

using harmonic_nav::Cell;
namespace gr = harmonic_nav::grid_ray;

namespace {
struct Visit {
  Cell c;
  double t;
};
}  // namespace

TEST(GridRay, WalkedCellsAreTheSampledCellsInOrderWithTheirEntryParameter) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pos(-5.0, 25.0), ang(-3.14159, 3.14159), len(0.0, 30.0);
  const int W = 20, H = 15;
  int walked_rays = 0;
  for (int k = 0; k < 2000; ++k) {
    const double px = pos(rng), py = pos(rng), a = ang(rng);
    const double dx = std::cos(a), dy = std::sin(a);
    double t0 = 0.0, t1 = len(rng);
    const double tmax = t1;
    if (!gr::clip(px, py, dx, dy, W, H, t0, t1)) {
      // Oracle: no sample of the ray is inside the rectangle.
      for (double t = 0.0; t <= tmax; t += 1e-3) {
        const double x = px + t * dx, y = py + t * dy;
        EXPECT_FALSE(x > 1e-6 && y > 1e-6 && x < W - 1e-6 && y < H - 1e-6) << k << " t " << t;
      }
      continue;
    }
    ++walked_rays;
    std::vector<Visit> v;
    gr::walk(px, py, dx, dy, gr::entryCell(px, py, dx, dy, t0, W, H), t0, t1, W, H,
             [&](const Cell& c, double t) {
               v.push_back({c, t});
               return true;
             });
    ASSERT_FALSE(v.empty()) << k;
    for (std::size_t i = 1; i < v.size(); ++i) {
      EXPECT_EQ(std::abs(v[i].c.x - v[i - 1].c.x) + std::abs(v[i].c.y - v[i - 1].c.y), 1) << k;
      EXPECT_GE(v[i].t, v[i - 1].t) << k;
      EXPECT_LE(v[i].t, t1 + 1e-12) << k;
    }
    // Every sample strictly inside a cell (away from the lines) lies in the cell visited last
    // before its t, and that cell's entry parameter is where the ray entered it.
    std::size_t j = 0;
    for (double t = t0 + 1e-4; t < t1 - 1e-4; t += 7e-3) {
      const double x = px + t * dx, y = py + t * dy;
      if (std::abs(x - std::round(x)) < 1e-6 || std::abs(y - std::round(y)) < 1e-6) continue;
      while (j + 1 < v.size() && v[j + 1].t <= t) ++j;
      const Cell c{static_cast<int>(std::floor(x)), static_cast<int>(std::floor(y))};
      ASSERT_TRUE(c == v[j].c) << "ray " << k << " t " << t << ": sample in (" << c.x << ", " << c.y
                               << "), walk at (" << v[j].c.x << ", " << v[j].c.y << ")";
    }
  }
  EXPECT_GT(walked_rays, 500);  // the sample hits the grid often enough to mean something
}

TEST(GridRay, AxisParallelRaysOnTheFarBorderMissAndTheWalkStopsWhenAsked) {
  double t0 = 0.0, t1 = 10.0;
  EXPECT_FALSE(gr::clip(-1.0, 15.0, 1.0, 0.0, 20, 15, t0, t1));  // along y = H: outside every cell
  t0 = 0.0;
  t1 = 10.0;
  EXPECT_TRUE(gr::clip(-1.0, 0.0, 1.0, 0.0, 20, 15, t0, t1));  // along y = 0: row 0
  EXPECT_DOUBLE_EQ(t0, 1.0);
  EXPECT_DOUBLE_EQ(t1, 10.0);
  int visits = 0;
  gr::walk(-1.0, 0.0, 1.0, 0.0, gr::entryCell(-1.0, 0.0, 1.0, 0.0, t0, 20, 15), t0, t1, 20, 15,
           [&](const Cell& c, double t) {
             EXPECT_EQ(c.y, 0);
             EXPECT_DOUBLE_EQ(t, 1.0 + c.x);
             return ++visits < 3;
           });
  EXPECT_EQ(visits, 3);
}
