// The map_server / map_saver thresholds of occupancy values, written once. An OccupancyGrid
// (nav_msgs convention) holds -1 for unknown and 0..100 for the probability of occupancy in
// percent; map_server reads an image into it with the YAML's occupied_thresh and free_thresh,
// and map_saver writes it back with the integer thresholds below.
#pragma once

#include "harmonic_nav/core/grid.hpp"  // occupancy::kUnknown, kFree, kOccupied

namespace harmonic_nav {
namespace occupancy {

/// map_server's default `occupied_thresh` (a pixel with p > 0.65 is occupied) and
/// `free_thresh` (p < 0.196 is free).
constexpr double kOccupiedThresh = 0.65;
constexpr double kFreeThresh = 0.196;

/// The integer forms map_saver uses, and every module of the core that asks "is this cell an
/// obstacle": value >= kOccupiedThreshold (65) is occupied, 0 <= value <= kFreeThreshold (25) is
/// free.
constexpr int kOccupiedThreshold = 65;
constexpr int kFreeThreshold = 25;

/// Whether an OccupancyGrid value is an obstacle by the default threshold (unknown is not).
constexpr bool isOccupied(int value, int occupied_threshold = kOccupiedThreshold) {
  return value >= occupied_threshold;
}

}  // namespace occupancy
}  // namespace harmonic_nav
