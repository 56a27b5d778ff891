// render::drawContours and quantileLevels: every contour pixel lies where the (interpolated)
// field crosses one of the levels, and every crossing of a level along the grid rows has a
// contour pixel; checked on a linear field (exact interpolant) and on a radial one.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "harmonic_nav/core/render.hpp"

using namespace harmonic_nav;

namespace {

const render::Colour kRed{255, 0, 0};

bool isRed(const RgbImage& img, int X, int Y) {
  const std::uint8_t* p = img.rgb.data() + (static_cast<std::size_t>(Y) * img.width + X) * 3;
  return p[0] == 255 && p[1] == 0 && p[2] == 0;
}

// Centre of pixel (X, Y) in continuous grid coordinates [cells].
void pixelToGrid(const GridInfo& info, int scale, int X, int Y, double& gx, double& gy) {
  gx = (X + 0.5) / scale;
  gy = info.height - (Y + 0.5) / scale;
}

}  // namespace

TEST(RenderContours, LinearFieldPixelsLieOnTheLevelsAndEveryCrossingIsDrawn) {
  const int W = 40, H = 30, s = 4;
  Grid<double> f(W, H, 1.0, 0.0);
  const double a = 0.7, b = 0.3;  // f at the centre of cell (x, y) = a x + b y
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) f(x, y) = a * x + b * y;
  const std::vector<double> levels = {5.2, 10.5, 17.3};
  RgbImage img(W * s, H * s);
  render::drawContours(img, f, s, levels, [](int, int) { return true; }, kRed);
  int red = 0;
  for (int Y = 0; Y < img.height; ++Y)
    for (int X = 0; X < img.width; ++X) {
      if (!isRed(img, X, Y)) continue;
      ++red;
      double gx, gy;
      pixelToGrid(f.info(), s, X, Y, gx, gy);
      const double v = a * (gx - 0.5) + b * (gy - 0.5);  // the exact interpolant
      double best = std::numeric_limits<double>::infinity();
      for (double l : levels) best = std::min(best, std::abs(v - l));
      // within the pixel's half-diagonal (plus the segment's rasterisation) of the line
      EXPECT_LE(best, std::hypot(a, b) * 1.0 / s) << "pixel " << X << "," << Y << " value " << v;
    }
  EXPECT_GT(red, 0);
  // completeness: along every row of cell centres, each level's crossing has a red pixel
  // within one pixel of it
  int crossings = 0;
  for (int y = 0; y < H; ++y)
    for (double l : levels) {
      const double xc = (l - b * y) / a;  // f(xc, y) = l, in cell-centre units
      if (xc < 0 || xc > W - 1) continue;
      const double gx = xc + 0.5, gy = y + 0.5;
      if (gy > H - 1 + 0.5 || gy < 0.5) continue;
      ++crossings;
      const int X = static_cast<int>(gx * s), Y = static_cast<int>((H - gy) * s);
      bool found = false;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int XX = X + dx, YY = Y + dy;
          if (XX >= 0 && YY >= 0 && XX < img.width && YY < img.height)
            found = found || isRed(img, XX, YY);
        }
      EXPECT_TRUE(found) << "level " << l << " at row " << y;
    }
  EXPECT_GT(crossings, 40);
}

TEST(RenderContours, RadialFieldDrawsCirclesAndSkipsRejectedCells) {
  const int N = 64, s = 3;
  Grid<double> f(N, N, 1.0, 0.0);
  const double c = 31.5;
  for (int y = 0; y < N; ++y)
    for (int x = 0; x < N; ++x) f(x, y) = std::hypot(x - c, y - c);
  f(5, 5) = std::numeric_limits<double>::infinity();  // a non-finite cell
  const std::vector<double> levels = {10.0, 20.0};
  RgbImage img(N * s, N * s);
  // reject the left half
  render::drawContours(img, f, s, levels, [&](int x, int) { return x >= N / 2; }, kRed);
  int red = 0;
  for (int Y = 0; Y < img.height; ++Y)
    for (int X = 0; X < img.width; ++X) {
      if (!isRed(img, X, Y)) continue;
      ++red;
      double gx, gy;
      pixelToGrid(f.info(), s, X, Y, gx, gy);
      const double r = std::hypot(gx - 0.5 - c, gy - 0.5 - c);
      EXPECT_LT(std::min(std::abs(r - 10.0), std::abs(r - 20.0)), 0.6) << X << "," << Y;
      EXPECT_GE(gx, N / 2 + 0.5 - 1.0 / s) << "drawn in a rejected cell";
    }
  // Half circles of radius 10 and 20 at 3 px per cell: about pi * 30 * 3 = 283 pixels of path,
  // 1 px wide (diagonal steps make it a little more).
  EXPECT_GT(red, 250);
  EXPECT_LT(red, 500);
}

TEST(RenderContours, QuantileLevelsSpreadOverTheValues) {
  Grid<double> f(10, 10, 1.0, 0.0);
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 10; ++x) f(x, y) = std::exp(x + 10 * y);  // 100 values over 43 decades
  const std::vector<double> l = render::quantileLevels(f, 4, [](int, int) { return true; });
  ASSERT_EQ(l.size(), 4u);
  for (std::size_t i = 0; i < l.size(); ++i) {
    int below = 0;
    for (double v : f) below += v < l[i];
    EXPECT_NEAR(below, 100.0 * (i + 1) / 5.0, 1.5);
  }
  EXPECT_TRUE(render::quantileLevels(f, 0, [](int, int) { return true; }).empty());
  EXPECT_TRUE(render::quantileLevels(f, 3, [](int, int) { return false; }).empty());
}
