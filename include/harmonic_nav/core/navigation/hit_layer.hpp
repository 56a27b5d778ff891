// The local window's obstacle layer (core/navigation/local_window.hpp): laser hits entered into
// the global C-space grid, each grown by the hit radius (the robot centre may not come nearer),
// stamped with the time it was last seen (for hit_lifetime expiry), and freed by the beams of a
// scan that pass through them (raytrace clearing, as costmap_2d's). The static map's obstacles
// and margins are never freed. blocked(c) / mask() is the global map with the hits.
//
// The layer only keeps the cells: what the hits mean for the window's field and the global path
// is the caller's (LocalWindow; the global_planner node's obstacle layer, which plans on mask()),
// which gets the cells each call blocked or freed.
//
//   navigation::HitLayer hits(cspace, {hit_lifetime, hit_radius, scan_clearing});
//   HitLayer::Added a = hits.add(points, t);            // a.cells: newly blocked free cells
//   std::vector<Cell> freed = hits.clearAlongBeams(origin, returns, ends);
//   std::vector<Cell> expired = hits.expireDue(t);
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "harmonic_nav/core/cspace.hpp"
#include "harmonic_nav/core/grid.hpp"
#include "harmonic_nav/core/grid_ray.hpp"

namespace harmonic_nav {
namespace navigation {

/// Calls f(cell) for the cells of a width x height grid that the segment from (x0, y0) to
/// (x1, y1) [grid coordinates] passes through (Amanatides-Woo traversal), clipped to the grid,
/// the start cell included and the end cell not (a beam's return is there); stops when f
/// returns false.
template <class F>
void forEachCellOnRay(double x0, double y0, double x1, double y1, int width, int height, F&& f) {
  if (!std::isfinite(x0) || !std::isfinite(y0) || !std::isfinite(x1) || !std::isfinite(y1)) return;
  const double dx = x1 - x0, dy = y1 - y0;
  double t0 = 0.0, t1 = 1.0;
  if (!grid_ray::clip(x0, y0, dx, dy, width, height, t0, t1)) return;
  const Cell end{static_cast<int>(std::floor(x1)), static_cast<int>(std::floor(y1))};
  grid_ray::walk(
      x0, y0, dx, dy, grid_ray::entryCell(x0, y0, dx, dy, t0, width, height), t0, t1, width, height,
      [&](const Cell& c, double) { return !(c == end) && f(c); });  // the end cell: not passed
}

struct HitLayerOptions {
  /// [s] a hit cell not seen again for this long is freed by expireDue; 0 = never. >= 0.
  double hit_lifetime = 0.0;
  /// [m] hits are grown by this; 0 = the C-space's grow radius. >= 0.
  double hit_radius = 0.0;
  /// clearAlongBeams frees the hit cells the beams pass through; false = it frees nothing.
  bool scan_clearing = true;

  /// Throws std::invalid_argument naming the bad field.
  void validate() const {
    auto check = [](const char* f, double v) {
      if (!(v >= 0.0) || !std::isfinite(v))
        throw std::invalid_argument(std::string("HitLayerOptions.") + f +
                                    " must be a finite number >= 0 (got " + std::to_string(v) +
                                    ")");
    };
    check("hit_lifetime", hit_lifetime);
    check("hit_radius", hit_radius);
  }
};

class HitLayer {
 public:
  HitLayer() = default;  ///< no map (setMap before use)
  /// The static C-space the hits are entered into (non-empty), no hits.
  explicit HitLayer(const CSpace& cspace, const HitLayerOptions& options = {}) : options_(options) {
    setMap(cspace);
  }

  const HitLayerOptions& options() const { return options_; }
  void setOptions(const HitLayerOptions& o) { options_ = o; }

  /// A new static C-space: the hits are dropped.
  void setMap(const CSpace& cspace) {
    cls_ = cspace.cls;
    clearance_ = cspace.clearance;
    grow_ = cspace.grow_radius;
    hit_blocked_ = Grid<std::uint8_t>(cls_.info(), 0);
    hit_time_ = Grid<double>(cls_.info(), 0.0);
    ++version_;
  }
  /// Incremented whenever hit cells are blocked or freed (to republish only what changed).
  std::uint64_t version() const { return version_; }

  const GridInfo& info() const { return cls_.info(); }
  const Grid<std::uint8_t>& staticClasses() const { return cls_; }  ///< the C-space classes
  const Grid<float>& clearance() const { return clearance_; }       ///< [m] of the static map
  double growRadius() const { return grow_; }                       ///< [m] the C-space's
  /// [m] what hits are grown by: hit_radius, or the C-space's grow radius.
  double hitRadius() const { return options_.hit_radius > 0.0 ? options_.hit_radius : grow_; }

  /// Whether laser hits block c (whatever the static map says there).
  bool isHit(const Cell& c) const { return hit_blocked_[c] != 0; }
  /// The global map with the hits: not free in the C-space, or a hit.
  bool blocked(const Cell& c) const { return cls_[c] != cspace::kFree || hit_blocked_[c]; }
  /// Whether the map point (x, y) [m] is blocked; outside the map counts as blocked.
  bool blockedAt(double x, double y) const {
    Cell c;
    return !cls_.info().worldToCell(x, y, c) || blocked(c);
  }
  /// 1 where free with the hits, else 0 (a planning::GridSearch mask).
  Grid<std::uint8_t> mask() const {
    Grid<std::uint8_t> m(cls_.info(), 0);
    for (std::size_t i = 0; i < m.size(); ++i) m[i] = cls_[i] == cspace::kFree && !hit_blocked_[i];
    return m;
  }
  /// 1 where free in the static C-space (the hits ignored).
  Grid<std::uint8_t> staticMask() const {
    Grid<std::uint8_t> m(cls_.info(), 0);
    for (std::size_t i = 0; i < m.size(); ++i) m[i] = cls_[i] == cspace::kFree;
    return m;
  }
  /// The number of hit cells.
  std::size_t count() const {
    return static_cast<std::size_t>(std::count(hit_blocked_.begin(), hit_blocked_.end(), 1));
  }
  /// Forgets all hits.
  void clear() {
    hit_blocked_.fill(0);
    ++version_;
  }
  /// Frees the hit cells whose centre lies outside the square of side `side` [m] centred on
  /// (x, y) (costmap_2d's ClearCostmapRecovery keeps that square, reset_distance wide) and
  /// returns them.
  std::vector<Cell> clearOutside(double x, double y, double side) {
    std::vector<Cell> freed;
    const GridInfo& gi = cls_.info();
    for (std::size_t i = 0; i < hit_blocked_.size(); ++i) {
      if (!hit_blocked_[i]) continue;
      const Pose2D c = gi.cellCentre(gi.cellOf(i));
      if (std::fabs(c.x - x) <= 0.5 * side && std::fabs(c.y - y) <= 0.5 * side) continue;
      hit_blocked_[i] = 0;
      freed.push_back(gi.cellOf(i));
    }
    if (!freed.empty()) ++version_;
    return freed;
  }

  /// What add did.
  struct Added {
    std::size_t count = 0;    ///< cells newly blocked (margins of the static map included)
    std::vector<Cell> cells;  ///< of those, the ones free in the static C-space, in order
  };
  /// Enters hits (map frame points [m]) grown by hitRadius(), seen at t [s]. Hits on or next
  /// to a known obstacle (clearance <= one cell) are ignored; cells already blocked by hits get
  /// the new time.
  Added add(const std::vector<Pose2D>& points, double t) {
    const GridInfo& gi = cls_.info();
    const double res = gi.resolution;
    const double hr = hitRadius();
    const int rc = static_cast<int>(std::ceil(hr / res));
    Added a;
    for (const Pose2D& p : points) {
      Cell h;
      if (!gi.worldToCell(p.x, p.y, h)) continue;
      if (!(clearance_[h] > res * 1.01)) continue;  // a known obstacle
      for (int dy = -rc; dy <= rc; ++dy)
        for (int dx = -rc; dx <= rc; ++dx) {
          if (std::hypot(dx, dy) * res > hr) continue;
          const Cell c{h.x + dx, h.y + dy};
          if (!gi.inBounds(c)) continue;
          hit_time_[c] = t;
          if (hit_blocked_[c]) continue;
          hit_blocked_[c] = 1;
          ++a.count;
          if (cls_[c] == cspace::kFree) a.cells.push_back(c);
        }
    }
    if (a.count) ++version_;
    return a;
  }

  /// Whether expireDue(t) would look at the cells: a lifetime is set and 0.25 s have passed
  /// since the last look.
  bool expiryDue(double t) const { return options_.hit_lifetime > 0.0 && t - last_expiry_ >= 0.25; }
  /// When expiryDue(t): frees the hit cells not seen for hit_lifetime and returns them (else
  /// nothing).
  std::vector<Cell> expireDue(double t) {
    std::vector<Cell> freed;
    if (!expiryDue(t)) return freed;
    last_expiry_ = t;
    for (std::size_t i = 0; i < hit_blocked_.size(); ++i)
      if (hit_blocked_[i] && t - hit_time_[i] > options_.hit_lifetime) {
        hit_blocked_[i] = 0;
        freed.push_back(cls_.info().cellOf(i));
      }
    if (!freed.empty()) ++version_;
    return freed;
  }

  /// Raytrace clearing (when scan_clearing, else nothing): every beam's ray from `origin` (the
  /// laser, map frame) to its return (`returns`) or its end without one (`ends`) frees the hit
  /// cells it passes through, except the cell where the beam ends and cells within the hit
  /// radius of any of `returns` (the margin of what is still seen). A wall of the static map
  /// (clearance <= 0) stops the beam. Returns the freed cells.
  std::vector<Cell> clearAlongBeams(const Pose2D& origin, const std::vector<Pose2D>& returns,
                                    const std::vector<Pose2D>& ends) {
    std::vector<Cell> freed;
    if (!options_.scan_clearing) return freed;
    const GridInfo& gi = cls_.info();
    const double res = gi.resolution;
    const double hr = hitRadius();
    const int rc = static_cast<int>(std::ceil(hr / res));
    // Stamp the cells within hr of this scan's returns: they are kept.
    if (scan_stamp_.size() != cls_.size()) scan_stamp_ = Grid<std::uint32_t>(gi, 0);
    if (++scan_id_ == 0) scan_stamp_.fill(0), scan_id_ = 1;
    for (const Pose2D& p : returns) {
      Cell h;
      if (!gi.worldToCell(p.x, p.y, h)) continue;
      for (int dy = -rc; dy <= rc; ++dy)
        for (int dx = -rc; dx <= rc; ++dx) {
          const Cell c{h.x + dx, h.y + dy};
          if (gi.inBounds(c) && std::hypot(dx, dy) * res <= hr) scan_stamp_[c] = scan_id_;
        }
    }
    auto trace = [&](const Pose2D& end) {
      double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
      gi.worldToGrid(origin.x, origin.y, x0, y0);
      gi.worldToGrid(end.x, end.y, x1, y1);
      forEachCellOnRay(x0, y0, x1, y1, gi.width, gi.height, [&](const Cell& c) {
        if (cls_[c] == cspace::kObstacle && clearance_[c] <= 0.0f)
          return false;  // a wall: the beam stops
        if (hit_blocked_[c] && scan_stamp_[c] != scan_id_) {
          hit_blocked_[c] = 0;
          freed.push_back(c);
        }
        return true;
      });
    };
    for (const Pose2D& p : returns) trace(p);
    for (const Pose2D& p : ends) trace(p);
    if (!freed.empty()) ++version_;
    return freed;
  }

 private:
  HitLayerOptions options_;
  Grid<std::uint8_t> cls_;
  Grid<float> clearance_;
  double grow_ = 0.0;
  Grid<std::uint8_t> hit_blocked_;
  Grid<double> hit_time_;
  Grid<std::uint32_t> scan_stamp_;  // cells within the hit radius of scan scan_id_'s returns
  std::uint32_t scan_id_ = 0;
  std::uint64_t version_ = 0;
  double last_expiry_ = -std::numeric_limits<double>::infinity();
};

}  // namespace navigation
}  // namespace harmonic_nav
