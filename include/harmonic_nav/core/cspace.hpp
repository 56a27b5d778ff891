// Configuration space: obstacles grown by the robot radius plus an uncertainty tolerance, and a
// costmap_2d-compatible graded cost grid, both from the exact Euclidean distance transform.
//
// Rules (d = distance in metres from a cell centre to the nearest obstacle cell centre, computed
// as sqrt(dx^2 + dy^2) * resolution with integer dx, dy in cells, exactly as costmap_2d's
// inflation layer does with its cached hypot(dx, dy) and `distance * resolution_`):
//   - obstacle cells: OccupancyGrid value >= occupied_threshold, plus unknown (-1, any negative
//     value) cells when unknown == UnknownPolicy::kObstacle.
//   - grow radius r = robot_radius + tolerance. A cell is blocked (cspace::kObstacle) when
//     d <= r, the bound included: its centre lies within r of an obstacle cell's centre. This is
//     costmap_2d's inscribed rule (`distance * resolution_ <= inscribed_radius_` gives 253) with
//     inscribed_radius = r.
//   - cost: 254 on obstacle cells (d == 0); 253 when 0 < d <= r; (unsigned char)(252 *
//     exp(-cost_scaling_factor * (d - r))) when r < d <= inflation_radius; 0 beyond. Unknown
//     cells kept unknown (UnknownPolicy::kUnknown) cost 255 unless d <= r, where they are 253 and
//     blocked, as costmap_2d writes the inflated cost over NO_INFORMATION only from
//     INSCRIBED_INFLATED_OBSTACLE up (inflate_unknown false).
//   - Differences from costmap_2d: costmap_2d stops inflating at ceil(inflation_radius /
//     resolution) cells, so cells a fraction of a cell beyond inflation_radius get a small cost
//     there; here the cost is 0 for every d > inflation_radius unless
//     CSpaceOptions::costmap_cell_cutoff asks for costmap_2d's cut-off. costmap_2d propagates from
//     obstacles by a breadth-first wave, which can pick a source that is not the nearest; here the
//     distance is the exact nearest one. costmap_2d's inscribed radius is the robot's own; here it
//     is r, which includes the tolerance (with tolerance 0, the default, they agree).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "harmonic_nav/core/occupancy.hpp"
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
  int occupied_threshold =
      occupancy::kOccupiedThreshold;  ///< OccupancyGrid value >= this is an obstacle (1..100)
  UnknownPolicy unknown = UnknownPolicy::kUnknown;
  static constexpr double kDefaultInflationRadius = 0.55;  ///< [m] costmap_2d's default
  /// [m] graded cost reaches out to here (costmap_2d); >= robot_radius. Where a user gives
  /// none, the CLI and the nodes take defaultInflationRadius() (the rule lives here only).
  double inflation_radius = kDefaultInflationRadius;
  double cost_scaling_factor = 10.0;  ///< [1/m] costmap_2d's exponential decay, >= 0
  /// false: graded cost for d <= inflation_radius, 0 beyond. true: costmap_2d's own cut-off,
  /// graded cost for d <= ceil(inflation_radius / resolution) cells (its cell_inflation_radius_),
  /// which reaches up to a cell further (0.55 m for 0.53 m at 5 cm).
  bool costmap_cell_cutoff = false;
  /// The inflation radius when none is given: 0.55 m, or robot_radius when that is larger (a
  /// larger robot with the default would be refused by validate()).
  double defaultInflationRadius() const {
    return robot_radius > kDefaultInflationRadius ? robot_radius : kDefaultInflationRadius;
  }
  /// Throws std::invalid_argument naming the field and its value.
  void validate() const;
};

/// Outcome of buildCSpace (invalid options or maps throw std::invalid_argument instead).
enum class CSpaceStatus {
  kOk,           ///< at least one free cell
  kEmptyMap,     ///< the map has no cells
  kNoFreeSpace,  ///< every cell is blocked or unknown
};
const char* toString(CSpaceStatus s);

/// Cell counts and timing of a C-space build.
struct CSpaceSummary {
  std::size_t cells = 0;
  std::size_t obstacle_cells = 0;  ///< map cells that are obstacles (cost 254)
  std::size_t blocked = 0;         ///< cspace::kObstacle cells (obstacles and grown margin)
  std::size_t unknown = 0;         ///< cspace::kUnknown cells
  std::size_t free = 0;            ///< cspace::kFree cells
  double build_ms = 0.0;           ///< wall time of buildCSpace
};

struct CSpace {
  Grid<std::uint8_t> cls;       ///< cspace::kFree / kObstacle / kUnknown per cell
  Grid<float> clearance;        ///< [m] distance from the cell centre to the nearest obstacle cell
                                ///< (+infinity when the map has none)
  Grid<std::uint8_t> cost;      ///< costmap_2d costs: 0 .. 252 graded, 253 inscribed, 254, 255
  double grow_radius = 0.0;     ///< robot_radius + tolerance [m]
  CSpaceStatus status = CSpaceStatus::kEmptyMap;
  CSpaceSummary counts;

  /// One line: status, counts, grow radius and time.
  std::string summary() const;

  bool isFree(const Cell& c) const { return cls.inBounds(c) && cls[c] == cspace::kFree; }
  bool isFree(int x, int y) const { return cls.inBounds(x, y) && cls(x, y) == cspace::kFree; }
};

/// Builds the C-space of an occupancy grid.
CSpace buildCSpace(const OccupancyGrid& map, const CSpaceOptions& options = CSpaceOptions());

/// costmap_2d's inflation cost for a cell at distance `d` [m] from the nearest obstacle:
/// 254 when d == 0, 253 when d <= inscribed_radius, 0 when d > inflation_radius (or d is NaN),
/// else (unsigned char)(252 * exp(-cost_scaling_factor * (d - inscribed_radius))).
std::uint8_t inflationCost(double d, double inscribed_radius, double inflation_radius,
                           double cost_scaling_factor);

}  // namespace harmonic_nav
