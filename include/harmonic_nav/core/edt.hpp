// Exact Euclidean distance transform (Felzenszwalb & Huttenlocher 2012, linear time).
//
// API contract (implemented by the EDT module; tests in test/core/test_edt.cpp):
//   Grid<float> distances = euclideanDistanceTransform(info, is_obstacle, &nearest);
// distances in metres from each cell centre to the nearest obstacle cell centre (0 on
// obstacles; +infinity when the grid has no obstacle), `nearest` (optional) the row-major index
// of that obstacle cell (-1 when none).
#pragma once

#include <cstdint>
#include <vector>

#include "harmonic_nav/core/grid.hpp"

namespace harmonic_nav {

template <class IsObstacle>
Grid<float> euclideanDistanceTransform(const GridInfo& info, IsObstacle&& is_obstacle,
                                       Grid<std::int32_t>* nearest = nullptr);

}  // namespace harmonic_nav
