// Exact collision check of a robot footprint (a disc or a convex polygon) against the blocking
// cells of an occupancy grid. Each cell is the closed square it covers; the footprint collides
// with a cell when their interiors overlap (touching is not a collision). ROS-free.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "harmonic_nav/core/geometry.hpp"
#include "harmonic_nav/core/grid.hpp"
#include "harmonic_nav/core/sim/raycast.hpp"

namespace harmonic_nav {
namespace sim {

using harmonic_nav::Point2D;  // core/geometry.hpp

/// The robot's outline in its own frame (base_link): a convex polygon when `polygon` has 3 or
/// more points (either winding), else a disc of `radius` around the origin.
struct Footprint {
  double radius = 0.2;            ///< [m] disc radius (used when polygon is empty), > 0
  std::vector<Point2D> polygon;   ///< [m] convex outline in base_link, or empty

  bool isPolygon() const { return !polygon.empty(); }

  /// Radius of the smallest origin-centred disc that holds the footprint.
  double circumscribedRadius() const {
    if (!isPolygon()) return radius;
    double r = 0.0;
    for (const Point2D& p : polygon) r = std::max(r, std::hypot(p.x, p.y));
    return r;
  }

  /// Throws std::invalid_argument naming the bad field.
  void validate() const {
    if (!isPolygon()) {
      if (!(radius > 0.0) || !std::isfinite(radius))
        throw std::invalid_argument("Footprint.radius must be finite and > 0 (got " +
                                    std::to_string(radius) + ")");
      return;
    }
    if (polygon.size() < 3)
      throw std::invalid_argument("Footprint.polygon needs at least 3 points (got " +
                                  std::to_string(polygon.size()) + ")");
    int sign = 0;
    const std::size_t n = polygon.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Point2D& a = polygon[i];
      const Point2D& b = polygon[(i + 1) % n];
      const Point2D& c = polygon[(i + 2) % n];
      if (!std::isfinite(a.x) || !std::isfinite(a.y))
        throw std::invalid_argument("Footprint.polygon point " + std::to_string(i) +
                                    " is not finite");
      const double cross = (b.x - a.x) * (c.y - b.y) - (b.y - a.y) * (c.x - b.x);
      if (std::abs(cross) < 1e-12) continue;
      const int s = cross > 0 ? 1 : -1;
      if (sign != 0 && s != sign)
        throw std::invalid_argument(
            "Footprint.polygon must be convex (turns the other way at point " +
            std::to_string((i + 1) % n) + ")");
      sign = s;
    }
    if (sign == 0) throw std::invalid_argument("Footprint.polygon has zero area");
  }

  /// The footprint's polygon placed at `pose` (map frame); empty for a disc.
  std::vector<Point2D> placed(const Pose2D& pose) const {
    std::vector<Point2D> out;
    out.reserve(polygon.size());
    const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
    for (const Point2D& p : polygon)
      out.push_back({pose.x + c * p.x - s * p.y, pose.y + s * p.x + c * p.y});
    return out;
  }
};

/// What the collision check found.
enum class CollisionStatus {
  kFree,         ///< no blocking cell overlaps the footprint, all of it inside the map
  kCollision,    ///< at least one blocking cell overlaps the footprint
  kOutsideMap,   ///< part of the footprint lies outside the map (and outside_is_obstacle)
};
inline const char* toString(CollisionStatus s) {
  switch (s) {
    case CollisionStatus::kFree: return "free";
    case CollisionStatus::kCollision: return "collision";
    case CollisionStatus::kOutsideMap: return "outside_map";
  }
  return "?";
}

struct CollisionOptions {
  BlockingOptions blocking;
  bool outside_is_obstacle = true;  ///< leaving the map counts as a collision
  void validate() const { blocking.validate(); }
};

struct CollisionResult {
  CollisionStatus status = CollisionStatus::kFree;
  std::vector<Cell> cells;  ///< the blocking cells that overlap the footprint
  bool collides() const { return status != CollisionStatus::kFree; }
  std::string summary() const {
    std::string s = toString(status);
    if (!cells.empty())
      s += " with " + std::to_string(cells.size()) + " cell(s), first (" +
           std::to_string(cells[0].x) + ", " + std::to_string(cells[0].y) + ")";
    return s;
  }
};

namespace detail {

// Interior overlap of the disc (cx, cy, r) and the square [x0, x1] x [y0, y1].
inline bool discOverlapsBox(double cx, double cy, double r, double x0, double y0, double x1,
                            double y1) {
  const double nx = std::clamp(cx, x0, x1), ny = std::clamp(cy, y0, y1);
  const double ddx = cx - nx, ddy = cy - ny;
  return ddx * ddx + ddy * ddy < r * r;
}

// Interior overlap of a convex polygon and an axis-aligned box (separating axis theorem).
inline bool polygonOverlapsBox(const std::vector<Point2D>& poly, double x0, double y0, double x1,
                               double y1) {
  constexpr double kEps = 1e-12;
  double pminx = std::numeric_limits<double>::infinity(), pmaxx = -pminx, pminy = pminx,
         pmaxy = -pminx;
  for (const Point2D& p : poly) {
    pminx = std::min(pminx, p.x);
    pmaxx = std::max(pmaxx, p.x);
    pminy = std::min(pminy, p.y);
    pmaxy = std::max(pmaxy, p.y);
  }
  if (pmaxx <= x0 + kEps || pminx >= x1 - kEps || pmaxy <= y0 + kEps || pminy >= y1 - kEps)
    return false;
  const std::size_t n = poly.size();
  const double bx[4] = {x0, x1, x1, x0}, by[4] = {y0, y0, y1, y1};
  for (std::size_t i = 0; i < n; ++i) {
    const Point2D& a = poly[i];
    const Point2D& b = poly[(i + 1) % n];
    const double ax = -(b.y - a.y), ay = b.x - a.x;  // edge normal
    const double len = std::hypot(ax, ay);
    if (len < kEps) continue;
    double qmin = std::numeric_limits<double>::infinity(), qmax = -qmin;
    for (const Point2D& p : poly) {
      const double d = (p.x * ax + p.y * ay) / len;
      qmin = std::min(qmin, d);
      qmax = std::max(qmax, d);
    }
    double bmin = std::numeric_limits<double>::infinity(), bmax = -bmin;
    for (int k = 0; k < 4; ++k) {
      const double d = (bx[k] * ax + by[k] * ay) / len;
      bmin = std::min(bmin, d);
      bmax = std::max(bmax, d);
    }
    if (qmax <= bmin + kEps || bmax <= qmin + kEps) return false;
  }
  return true;
}

}  // namespace detail

/// All cells of a grid frame whose squares overlap the footprint placed at `pose` (whatever
/// their values), row by row from the bottom; cells outside the grid are left out.
inline std::vector<Cell> overlappingCells(const GridInfo& info, const Footprint& footprint,
                                          const Pose2D& pose) {
  std::vector<Cell> out;
  if (info.empty()) return out;
  double gx = 0.0, gy = 0.0;
  info.worldToGrid(pose.x, pose.y, gx, gy);
  const double r = footprint.radius / info.resolution;
  std::vector<Point2D> poly;
  double minx = gx - r, maxx = gx + r, miny = gy - r, maxy = gy + r;
  if (footprint.isPolygon()) {
    minx = miny = std::numeric_limits<double>::infinity();
    maxx = maxy = -minx;
    for (const Point2D& p : footprint.placed(pose)) {
      Point2D q;
      info.worldToGrid(p.x, p.y, q.x, q.y);
      poly.push_back(q);
      minx = std::min(minx, q.x);
      maxx = std::max(maxx, q.x);
      miny = std::min(miny, q.y);
      maxy = std::max(maxy, q.y);
    }
  }
  if (!std::isfinite(minx) || !std::isfinite(maxx) || !std::isfinite(miny) || !std::isfinite(maxy))
    return out;
  const int x0 = std::max(0, static_cast<int>(std::floor(std::max(minx, -1.0))));
  const int y0 = std::max(0, static_cast<int>(std::floor(std::max(miny, -1.0))));
  const int x1 =
      std::min(info.width - 1, static_cast<int>(std::floor(std::min(maxx, info.width + 1.0))));
  const int y1 =
      std::min(info.height - 1, static_cast<int>(std::floor(std::min(maxy, info.height + 1.0))));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const bool hit = footprint.isPolygon()
                           ? detail::polygonOverlapsBox(poly, x, y, x + 1.0, y + 1.0)
                           : detail::discOverlapsBox(gx, gy, r, x, y, x + 1.0, y + 1.0);
      if (hit) out.push_back(Cell{x, y});
    }
  return out;
}

/// Checks the footprint placed at `pose` (map frame) against the grid. With `all_cells`, every
/// overlapping blocking cell is listed; otherwise the check stops at the first one.
inline CollisionResult checkCollision(const OccupancyGrid& grid, const Footprint& footprint,
                                      const Pose2D& pose,
                                      const CollisionOptions& options = CollisionOptions(),
                                      bool all_cells = false) {
  CollisionResult out;
  const GridInfo& info = grid.info();
  const double res = info.resolution;
  // Work in grid units (cells), so that cell (i, j) is the square [i, i+1] x [j, j+1].
  double gx = 0.0, gy = 0.0;
  info.worldToGrid(pose.x, pose.y, gx, gy);
  std::vector<Point2D> poly;
  double minx, maxx, miny, maxy;
  const double r = footprint.radius / res;
  if (footprint.isPolygon()) {
    for (const Point2D& p : footprint.placed(pose)) {
      Point2D q;
      info.worldToGrid(p.x, p.y, q.x, q.y);
      poly.push_back(q);
    }
    minx = miny = std::numeric_limits<double>::infinity();
    maxx = maxy = -minx;
    for (const Point2D& q : poly) {
      minx = std::min(minx, q.x);
      maxx = std::max(maxx, q.x);
      miny = std::min(miny, q.y);
      maxy = std::max(maxy, q.y);
    }
  } else {
    minx = gx - r;
    maxx = gx + r;
    miny = gy - r;
    maxy = gy + r;
  }
  if (!std::isfinite(minx) || !std::isfinite(maxx) || !std::isfinite(miny) ||
      !std::isfinite(maxy)) {
    out.status = CollisionStatus::kOutsideMap;
    return out;
  }
  const bool outside = minx < 0.0 || miny < 0.0 || maxx > info.width || maxy > info.height;
  const int x0 = std::max(0, static_cast<int>(std::floor(minx)));
  const int y0 = std::max(0, static_cast<int>(std::floor(miny)));
  const int x1 = std::min(info.width - 1, static_cast<int>(std::floor(maxx)));
  const int y1 = std::min(info.height - 1, static_cast<int>(std::floor(maxy)));
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      if (!options.blocking.blocks(grid(x, y))) continue;
      const bool hit = footprint.isPolygon()
                           ? detail::polygonOverlapsBox(poly, x, y, x + 1.0, y + 1.0)
                           : detail::discOverlapsBox(gx, gy, r, x, y, x + 1.0, y + 1.0);
      if (!hit) continue;
      out.status = CollisionStatus::kCollision;
      out.cells.push_back(Cell{x, y});
      if (!all_cells) return out;
    }
  }
  if (out.status == CollisionStatus::kFree && outside && options.outside_is_obstacle)
    out.status = CollisionStatus::kOutsideMap;
  return out;
}

}  // namespace sim
}  // namespace harmonic_nav
