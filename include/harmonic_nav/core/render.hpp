// Pictures of maps, C-spaces, potentials and paths, for the CLI's --out, tools and docs.
// Images are RgbImage (map_io.hpp): rows top first, so grid row y is image row height-1-y.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "harmonic_nav/core/cspace.hpp"
#include "harmonic_nav/core/grid.hpp"
#include "harmonic_nav/core/map_io.hpp"
#include "harmonic_nav/core/value_scale.hpp"

namespace harmonic_nav {
namespace render {

struct Colour {
  std::uint8_t r, g, b;
};

/// A scale so that the picture's longer side is at least `min_side` pixels (at most 8x).
inline int autoScale(const GridInfo& info, int min_side = 512) {
  const int side = std::max(1, std::max(info.width, info.height));
  return std::clamp(min_side / side, 1, 8);
}

/// Fills the `scale` x `scale` block of grid cell (x, y).
inline void fillCell(RgbImage& img, const GridInfo& info, int scale, int x, int y, Colour c) {
  const int row0 = (info.height - 1 - y) * scale;
  for (int dy = 0; dy < scale; ++dy)
    for (int dx = 0; dx < scale; ++dx) img.set(x * scale + dx, row0 + dy, c.r, c.g, c.b);
}

/// Occupancy as map_server's image: free white, occupied black, unknown grey, between graded.
inline RgbImage drawOccupancy(const OccupancyGrid& map, int scale) {
  const GridInfo& info = map.info();
  RgbImage img(info.width * scale, info.height * scale);
  for (int y = 0; y < info.height; ++y)
    for (int x = 0; x < info.width; ++x) {
      const int v = map(x, y);
      std::uint8_t g = 205;
      if (v >= 0) g = static_cast<std::uint8_t>(std::lround(254.0 - 2.54 * std::min(v, 100)));
      fillCell(img, info, scale, x, y, Colour{g, g, g});
    }
  return img;
}

/// Tints the cells that C-space growth blocked (free in the map, blocked for the robot centre).
inline void drawGrownObstacles(RgbImage& img, const OccupancyGrid& map, const CSpace& cs,
                               int scale, Colour tint = Colour{250, 190, 190}) {
  const GridInfo& info = map.info();
  for (int y = 0; y < info.height; ++y)
    for (int x = 0; x < info.width; ++x)
      if (cs.cls(x, y) == cspace::kObstacle && map(x, y) >= 0 && map(x, y) < 50)
        fillCell(img, info, scale, x, y, tint);
}

/// A perceptual-ish blue -> green -> yellow ramp for t in [0, 1].
inline Colour ramp(double t) {
  t = std::clamp(t, 0.0, 1.0);
  const double r = std::clamp(1.6 * t - 0.4, 0.0, 1.0);
  const double g = std::clamp(0.15 + 0.85 * std::sqrt(t), 0.0, 1.0);
  const double b = std::clamp(0.55 - 0.55 * t + 0.25 * std::sin(3.14159 * t), 0.0, 1.0);
  return Colour{static_cast<std::uint8_t>(255 * r), static_cast<std::uint8_t>(255 * g),
                static_cast<std::uint8_t>(255 * b)};
}

/// Colours every cell of `value` that `draw(x, y)` accepts and whose value is finite and, on a
/// log scale, positive; the scale spans the values' range (rank scale when `rank` is set,
/// which shows fields spanning hundreds of orders of magnitude evenly).
template <class T, class Draw>
void drawField(RgbImage& img, const Grid<T>& value, int scale, Draw&& draw, bool log_scale,
               bool rank = false) {
  const GridInfo& info = value.info();
  // The key of each drawn cell (NaN: not drawn), then its place on the scale.
  Grid<double> key(info, std::numeric_limits<double>::quiet_NaN());
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int y = 0; y < info.height; ++y)
    for (int x = 0; x < info.width; ++x) {
      const double v = static_cast<double>(value(x, y));
      if (!draw(x, y) || !std::isfinite(v) || (log_scale && !(v > 0))) continue;
      key(x, y) = log_scale ? std::log10(v) : v;
      lo = std::min(lo, key(x, y));
      hi = std::max(hi, key(x, y));
    }
  if (!(lo <= hi)) return;
  const Grid<double> ranks = rank ? rankScale(key) : Grid<double>();
  for (int y = 0; y < info.height; ++y)
    for (int x = 0; x < info.width; ++x) {
      const double k = key(x, y);
      if (!std::isfinite(k)) continue;
      const double t = rank ? ranks(x, y) : (hi > lo ? (k - lo) / (hi - lo) : 0.0);
      fillCell(img, info, scale, x, y, ramp(t));
    }
}

/// Draws a line between two points given in continuous grid coordinates [cells].
inline void drawSegment(RgbImage& img, const GridInfo& info, int scale, double gx0, double gy0,
                        double gx1, double gy1, Colour c, int thickness = 1) {
  auto px = [&](double gx) { return gx * scale; };
  auto py = [&](double gy) { return (info.height - gy) * scale; };
  const double x0 = px(gx0), y0 = py(gy0), x1 = px(gx1), y1 = py(gy1);
  const int n = static_cast<int>(std::ceil(std::max(std::abs(x1 - x0), std::abs(y1 - y0)))) + 1;
  const int h = thickness / 2;
  for (int i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / n;
    const int cx = static_cast<int>(std::floor(x0 + t * (x1 - x0)));
    const int cy = static_cast<int>(std::floor(y0 + t * (y1 - y0)));
    for (int dy = -h; dy <= h; ++dy)
      for (int dx = -h; dx <= h; ++dx) {
        const int X = cx + dx, Y = cy + dy;
        if (X >= 0 && Y >= 0 && X < img.width && Y < img.height) img.set(X, Y, c.r, c.g, c.b);
      }
  }
}

/// `n` contour levels at the (i + 1) / (n + 1) quantiles of the finite values of the cells that
/// `draw(x, y)` accepts (so on fields spanning many orders of magnitude the lines spread over
/// the picture as the rank-scaled colours do); fewer when values repeat.
template <class T, class Draw>
std::vector<double> quantileLevels(const Grid<T>& value, int n, Draw&& draw) {
  std::vector<double> vals, out;
  const GridInfo& info = value.info();
  for (int y = 0; y < info.height; ++y)
    for (int x = 0; x < info.width; ++x) {
      const double v = static_cast<double>(value(x, y));
      if (draw(x, y) && std::isfinite(v)) vals.push_back(v);
    }
  if (vals.empty() || n <= 0) return out;
  std::sort(vals.begin(), vals.end());
  for (int i = 0; i < n; ++i) {
    const double l = vals[static_cast<std::size_t>((i + 1.0) / (n + 1.0) * (vals.size() - 1))];
    if (out.empty() || l > out.back()) out.push_back(l);
  }
  return out;
}

/// Iso-lines of a grid field at `levels` (marching squares over the cell centres: a level crosses
/// the edge between two neighbouring centres where the linear interpolation of their values
/// equals it, and each square's crossings are joined by straight segments; a square with four
/// crossings is split by its mean value). Squares with a non-finite corner value or a corner that
/// `draw(x, y)` rejects are skipped.
template <class T, class Draw>
void drawContours(RgbImage& img, const Grid<T>& value, int scale, const std::vector<double>& levels,
                  Draw&& draw, Colour c = Colour{255, 255, 255}, int thickness = 1) {
  const GridInfo& info = value.info();
  for (int y = 0; y + 1 < info.height; ++y)
    for (int x = 0; x + 1 < info.width; ++x) {
      // corners counter-clockwise: (x, y), (x+1, y), (x+1, y+1), (x, y+1)
      const int cx[4] = {x, x + 1, x + 1, x}, cy[4] = {y, y, y + 1, y + 1};
      double v[4];
      bool ok = true;
      for (int i = 0; i < 4 && ok; ++i) {
        v[i] = static_cast<double>(value(cx[i], cy[i]));
        ok = std::isfinite(v[i]) && draw(cx[i], cy[i]);
      }
      if (!ok) continue;
      for (double level : levels) {
        double px[4], py[4];
        int n = 0;
        for (int e = 0; e < 4; ++e) {
          const int i = e, j = (e + 1) % 4;
          if ((v[i] >= level) == (v[j] >= level)) continue;
          const double t = (level - v[i]) / (v[j] - v[i]);
          px[n] = cx[i] + 0.5 + t * (cx[j] - cx[i]);
          py[n] = cy[i] + 0.5 + t * (cy[j] - cy[i]);
          ++n;
        }
        if (n == 2) {
          drawSegment(img, info, scale, px[0], py[0], px[1], py[1], c, thickness);
        } else if (n == 4) {
          // Corner 0 joined to corner 2 through the centre when the mean is on its side: the
          // lines then cut off corners 1 and 3 (edges 0-1 and 2-3), else corners 0 and 2.
          const bool joined = ((v[0] + v[1] + v[2] + v[3]) / 4 >= level) == (v[0] >= level);
          const int a = joined ? 0 : 3, b = joined ? 1 : 0, cc = joined ? 2 : 1, d = joined ? 3 : 2;
          drawSegment(img, info, scale, px[a], py[a], px[b], py[b], c, thickness);
          drawSegment(img, info, scale, px[cc], py[cc], px[d], py[d], c, thickness);
        }
      }
    }
}

/// Draws a path given in map-frame poses.
inline void drawPath(RgbImage& img, const GridInfo& info, int scale,
                     const std::vector<Pose2D>& path, Colour c = Colour{20, 60, 230},
                     int thickness = 0) {
  if (thickness <= 0) thickness = std::max(3, scale / 2 + 1);
  for (std::size_t i = 1; i < path.size(); ++i) {
    double ax, ay, bx, by;
    info.worldToGrid(path[i - 1].x, path[i - 1].y, ax, ay);
    info.worldToGrid(path[i].x, path[i].y, bx, by);
    drawSegment(img, info, scale, ax, ay, bx, by, c, thickness);
  }
}

/// A filled disc of `radius_px` pixels at a map-frame point, with an optional heading tick.
inline void drawMarker(RgbImage& img, const GridInfo& info, int scale, const Pose2D& p, Colour c,
                       int radius_px, bool heading = false) {
  double gx, gy;
  info.worldToGrid(p.x, p.y, gx, gy);
  const double cx = gx * scale, cy = (info.height - gy) * scale;
  for (int dy = -radius_px; dy <= radius_px; ++dy)
    for (int dx = -radius_px; dx <= radius_px; ++dx) {
      if (dx * dx + dy * dy > radius_px * radius_px) continue;
      const int X = static_cast<int>(cx) + dx, Y = static_cast<int>(cy) + dy;
      if (X >= 0 && Y >= 0 && X < img.width && Y < img.height) img.set(X, Y, c.r, c.g, c.b);
    }
  if (heading) {
    const double len = 3.0 * radius_px / scale;
    const double yaw = p.yaw - info.origin.yaw;
    drawSegment(img, info, scale, gx, gy, gx + len * std::cos(yaw), gy + len * std::sin(yaw),
                Colour{0, 0, 0}, std::max(1, radius_px / 3));
  }
}

}  // namespace render
}  // namespace harmonic_nav
