// Exact ray casting through an occupancy grid (Amanatides & Woo's voxel traversal) and a
// simulated planar laser scanner built on it.
//
// A ray starts at a world point and stops at the first blocking cell it enters; the range is
// the exact distance to that cell's boundary (cells are squares, as in GridInfo). ROS-free.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "harmonic_nav/core/occupancy.hpp"
#include "harmonic_nav/core/grid.hpp"
#include "harmonic_nav/core/grid_ray.hpp"

namespace harmonic_nav {
namespace sim {

/// Which cells stop a ray or collide with a footprint.
struct BlockingOptions {
  int occupied_threshold =
      occupancy::kOccupiedThreshold;  ///< value >= this [0..100] blocks (map_saver's 0.65)
  bool unknown_is_obstacle = false;  ///< -1 cells block too

  void validate() const {
    if (occupied_threshold < 0 || occupied_threshold > 100)
      throw std::invalid_argument("BlockingOptions.occupied_threshold must be in [0, 100] (got " +
                                  std::to_string(occupied_threshold) + ")");
  }
  bool blocks(std::int8_t v) const {
    if (v < 0) return unknown_is_obstacle;
    return v >= occupied_threshold;
  }
};

/// Outcome of one ray.
enum class RayStatus {
  kHit,         ///< a blocking cell within max_range
  kNoHit,       ///< nothing within max_range (or the ray left the map)
};

struct RayResult {
  RayStatus status = RayStatus::kNoHit;
  double range = std::numeric_limits<double>::infinity();  ///< [m] to the hit; +inf for kNoHit
  Cell cell;  ///< the blocking cell (kHit only)
};

/// Casts a ray from world point (x, y) in direction `angle` [rad, map frame] up to
/// `max_range` [m]. A start inside a blocking cell hits at range 0. Cells outside the grid do
/// not block: the ray ends there with kNoHit.
inline RayResult castRay(const OccupancyGrid& grid, double x, double y, double angle,
                         double max_range, const BlockingOptions& blocking = BlockingOptions()) {
  RayResult out;
  const GridInfo& info = grid.info();
  if (info.empty() || !(max_range >= 0.0) || !std::isfinite(x) || !std::isfinite(y) ||
      !std::isfinite(angle))
    return out;
  double px = 0.0, py = 0.0;
  info.worldToGrid(x, y, px, py);
  const double a = angle - info.origin.yaw;
  const double dx = std::cos(a), dy = std::sin(a);  // unit direction in grid units
  const double tmax = max_range / info.resolution;  // [cells]
  double t0 = 0.0, t1 = tmax;
  if (!grid_ray::clip(px, py, dx, dy, info.width, info.height, t0, t1)) return out;
  const Cell start = grid_ray::entryCell(px, py, dx, dy, t0, info.width, info.height);
  grid_ray::walk(px, py, dx, dy, start, t0, tmax, info.width, info.height,
                 [&](const Cell& c, double t) {
                   if (!blocking.blocks(grid(c.x, c.y))) return true;
                   out.status = RayStatus::kHit;
                   out.range = t * info.resolution;
                   out.cell = c;
                   return false;
                 });
  return out;
}

/// A simulated planar laser scanner (sensor_msgs/LaserScan conventions, REP 117).
struct LaserOptions {
  double angle_min = -2.35619449;  ///< [rad] first beam, relative to the sensor's heading
  double angle_max = 2.35619449;   ///< [rad] last beam, > angle_min
  int num_beams = 271;             ///< >= 2
  double range_min = 0.05;         ///< [m] closer returns are reported as -inf
  double range_max = 8.0;          ///< [m] no return within it is reported as +inf
  double noise_stddev = 0.0;       ///< [m] Gaussian range noise (0: exact)
  BlockingOptions blocking;

  double angleIncrement() const { return (angle_max - angle_min) / (num_beams - 1); }

  void validate() const {
    if (!std::isfinite(angle_min) || !std::isfinite(angle_max) || !(angle_max > angle_min))
      throw std::invalid_argument("LaserOptions.angle_max must be finite and > angle_min");
    if (angle_max - angle_min > 2.0 * 3.14159265358979323846 + 1e-9)
      throw std::invalid_argument("LaserOptions: angle_max - angle_min must be <= 2 pi");
    if (num_beams < 2)
      throw std::invalid_argument("LaserOptions.num_beams must be >= 2 (got " +
                                  std::to_string(num_beams) + ")");
    if (!(range_min >= 0.0) || !std::isfinite(range_min))
      throw std::invalid_argument("LaserOptions.range_min must be >= 0");
    if (!(range_max > range_min) || !std::isfinite(range_max))
      throw std::invalid_argument("LaserOptions.range_max must be finite and > range_min");
    if (!(noise_stddev >= 0.0) || !std::isfinite(noise_stddev))
      throw std::invalid_argument("LaserOptions.noise_stddev must be >= 0");
    blocking.validate();
  }
};

/// One simulated scan: ranges[i] belongs to angle angle_min + i * angleIncrement().
struct ScanResult {
  std::vector<float> ranges;
  int hits = 0;  ///< beams with a finite return
};

/// Casts every beam of `options` from sensor pose `sensor` (map frame). With noise_stddev > 0,
/// each finite return gets N(0, noise_stddev) drawn from `rng`.
template <class Rng>
ScanResult simulateScan(const OccupancyGrid& grid, const Pose2D& sensor,
                        const LaserOptions& options, Rng& rng) {
  ScanResult out;
  out.ranges.resize(static_cast<std::size_t>(options.num_beams));
  std::normal_distribution<double> noise(0.0,
                                         options.noise_stddev > 0.0 ? options.noise_stddev : 1.0);
  const double inc = options.angleIncrement();
  for (int i = 0; i < options.num_beams; ++i) {
    const RayResult r = castRay(grid, sensor.x, sensor.y, sensor.yaw + options.angle_min + i * inc,
                                options.range_max, options.blocking);
    double range = std::numeric_limits<double>::infinity();
    if (r.status == RayStatus::kHit) {
      range = r.range;
      if (options.noise_stddev > 0.0) range = std::max(0.0, range + noise(rng));
      if (range > options.range_max) range = std::numeric_limits<double>::infinity();
      else if (range < options.range_min) range = -std::numeric_limits<double>::infinity();
    }
    if (std::isfinite(range)) ++out.hits;
    out.ranges[static_cast<std::size_t>(i)] = static_cast<float>(range);
  }
  return out;
}

/// Noise-free scan.
inline ScanResult simulateScan(const OccupancyGrid& grid, const Pose2D& sensor,
                               const LaserOptions& options) {
  std::mt19937 unused(0);
  LaserOptions exact = options;
  exact.noise_stddev = 0.0;
  return simulateScan(grid, sensor, exact, unused);
}

}  // namespace sim
}  // namespace harmonic_nav
