// The move_base costmaps as costmap_2d publishes them, built by pure functions (no node, no
// master): the C-space's costmap_2d costs (core/cspace.hpp) with the local window's laser hits,
// over any grid of cells (the whole map for ~global_costmap, the window for ~local_costmap),
// translated to costmap_2d's published value scale, and the OccupancyGridUpdate of what
// changed between two of them. Tested in test/ros/test_costmap.cpp.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include <map_msgs/OccupancyGridUpdate.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/time.h>

#include "harmonic_nav/core/grid.hpp"

namespace harmonic_nav_ros {

/// costmap_2d's published value of a cost (Costmap2DPublisher's cost_translation_table_):
/// 0 -> 0, 1..252 -> 1 + 97 (cost - 1) / 251 (integer division: 1..98), 253 (inscribed) -> 99,
/// 254 (lethal) -> 100, 255 (no information) -> -1.
std::int8_t costmapValue(std::uint8_t cost);

/// The cost of every cell of `area` (any geometry: the whole map, or the local window at its own
/// resolution), sampled at the cell centre from `static_cost` (the C-space's costmap_2d costs,
/// CSpace::cost); a cell where `hit(cell of static_cost)` is true (a laser hit, grown by the hit
/// radius: the robot centre may not go there) costs at least 253 (inscribed; the hit layer
/// keeps no other grade, so hits are not inflated further); a cell outside the map costs 255.
harmonic_nav::Grid<std::uint8_t> layeredCosts(
    const harmonic_nav::Grid<std::uint8_t>& static_cost, const harmonic_nav::GridInfo& area,
    const std::function<bool(const harmonic_nav::Cell&)>& hit);

/// The costs as costmap_2d's nav_msgs/OccupancyGrid (costmapValue of each cell, row 0 at the
/// bottom, as the grid's own layout).
nav_msgs::OccupancyGrid costmapGrid(const harmonic_nav::Grid<std::uint8_t>& costs,
                                    const std::string& frame_id, const ros::Time& stamp);

/// What changed from `before` to `after` as costmap_2d's map_msgs/OccupancyGridUpdate: the
/// smallest rectangle holding every cell that differs, with `after`'s values in it (0 x 0 when
/// none differ). False when the two grids' geometry (size, resolution, origin) differs: then
/// only a whole grid says what `after` is.
bool costmapUpdate(const nav_msgs::OccupancyGrid& before, const nav_msgs::OccupancyGrid& after,
                   map_msgs::OccupancyGridUpdate& update);

}  // namespace harmonic_nav_ros
