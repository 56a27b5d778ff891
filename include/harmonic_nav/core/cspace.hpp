// Configuration space: obstacles grown by the robot radius plus an uncertainty tolerance, and a
// costmap_2d-compatible graded cost grid, both from the exact Euclidean distance transform.
//
// API contract (implemented by the C-space module; see docs/ and test/core/test_cspace.cpp):
#pragma once

#include <cstdint>
#include <string>

#include "harmonic_nav/core/edt.hpp"
#include "harmonic_nav/core/grid.hpp"

namespace harmonic_nav {

/// costmap_2d's cost values.
namespace cost {
constexpr std::uint8_t kFree = 0;
constexpr std::uint8_t kInscribed = 253;
constexpr std::uint8_t kLethal = 254;
constexpr std::uint8_t kUnknown = 255;
}  // namespace cost

/// How unknown (-1) map cells are treated.
enum class UnknownPolicy {
  kFree,      ///< as free space (costmap_2d track_unknown_space: false)
  kObstacle,  ///< as obstacles: they are inflated like walls
  kUnknown,   ///< kept unknown: not an obstacle, but not traversable (cost 255)
};
const char* toString(UnknownPolicy p);
UnknownPolicy unknownPolicyFromString(const std::string& s);  ///< "free", "obstacle", "unknown"

/// C-space cell classes.
namespace cspace {
constexpr std::uint8_t kFree = 0;
constexpr std::uint8_t kObstacle = 1;   ///< grown obstacle: the robot centre may not go there
constexpr std::uint8_t kUnknown = 2;    ///< unknown and kept unknown
}  // namespace cspace

struct CSpaceOptions {
  double robot_radius = 0.2;          ///< [m] inscribed radius of the robot, >= 0
  double tolerance = 0.0;             ///< [m] extra growth for position uncertainty, >= 0
  int occupied_threshold = 65;        ///< OccupancyGrid value >= this is an obstacle (1..100)
  UnknownPolicy unknown = UnknownPolicy::kUnknown;
  double inflation_radius = 0.55;     ///< [m] graded cost reaches out to here (costmap_2d)
  double cost_scaling_factor = 10.0;  ///< [1/m] costmap_2d's exponential decay, >= 0
  /// Throws std::invalid_argument naming the field and its value.
  void validate() const;
};

struct CSpace {
  Grid<std::uint8_t> cls;       ///< cspace::kFree / kObstacle / kUnknown per cell
  Grid<float> clearance;        ///< [m] distance from the cell centre to the nearest obstacle cell
  Grid<std::uint8_t> cost;      ///< costmap_2d costs: 0 .. 252 graded, 253 inscribed, 254, 255
  double grow_radius = 0.0;     ///< robot_radius + tolerance [m]

  bool isFree(const Cell& c) const { return cls.inBounds(c) && cls[c] == cspace::kFree; }
  bool isFree(int x, int y) const { return cls.inBounds(x, y) && cls(x, y) == cspace::kFree; }
};

/// Builds the C-space of an occupancy grid.
CSpace buildCSpace(const OccupancyGrid& map, const CSpaceOptions& options = CSpaceOptions());

/// costmap_2d's inflation cost for a cell at distance `d` [m] from the nearest obstacle.
std::uint8_t inflationCost(double d, double inscribed_radius, double inflation_radius,
                           double cost_scaling_factor);

}  // namespace harmonic_nav
