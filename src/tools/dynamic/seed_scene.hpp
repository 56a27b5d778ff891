// harmonic_nav_dynamic --scene seed10x10: the setting of seed 003's Figs. 3-4 (Tamilselvi et
// al., section 6): a 10x10 grid, one convex dynamic obstacle, the goal top right, a triangular
// (Fig. 3) or square (Fig. 4) robot; robot and obstacle move one grid point per iteration.
// Unit cells whose centres are the integer grid points (0..9, 0..9). Shapes as in the seed's
// worked example (section 5.1): the triangle (1,2), (0,3), (2,3) and the obstacle
// quadrilateral (3,2), (4,1), (3,4), (5,3), each placed by its vertex (2,3) resp. (3,2) (the
// robot's "source pt", the vertex nearest the goal). The square's size is not printed; chosen:
// the unit square (1,2), (2,2), (2,3), (1,3), placed by (2,3) too. The figures' start is not
// legible in the OCR; chosen: the worked example's, (2,3); the goal: (9,9), "top rightmost".
#pragma once

#include <string>
#include <vector>

#include "harmonic_nav/core/dynamic_planner.hpp"

namespace hn_dynamic_tool {

namespace hn = harmonic_nav;

inline hn::OccupancyGrid seedSceneMap() {
  hn::GridInfo info;
  info.width = 10;
  info.height = 10;
  info.resolution = 1.0;
  info.origin.x = -0.5;
  info.origin.y = -0.5;
  return hn::OccupancyGrid(info, hn::occupancy::kFree);
}

inline std::vector<hn::collision::Vec2> shiftedPoints(const std::vector<hn::collision::Vec2>& p,
                                                      double dx, double dy) {
  std::vector<hn::collision::Vec2> o;
  for (const auto& q : p) o.emplace_back(q.x() + dx, q.y() + dy);
  return o;
}

/// "triangle" or "square" (throws std::invalid_argument otherwise), reference vertex (2,3) at the
/// origin.
inline hn::collision::Shape seedSceneRobot(const std::string& kind) {
  using hn::collision::ConvexPolygon;
  if (kind == "triangle")
    return hn::collision::Shape::polygon(
        ConvexPolygon::hullOf(shiftedPoints({{1, 2}, {0, 3}, {2, 3}}, -2, -3)));
  if (kind == "square")
    return hn::collision::Shape::polygon(
        ConvexPolygon::hullOf(shiftedPoints({{1, 2}, {2, 2}, {2, 3}, {1, 3}}, -2, -3)));
  throw std::invalid_argument(
      "--robot: the seed10x10 scene has a triangle or a square robot (got '" + kind + "')");
}

inline hn::dynamic::DynamicObstacle seedSceneObstacle() {
  using hn::collision::ConvexPolygon;
  return {hn::collision::Shape::polygon(
              ConvexPolygon::hullOf(shiftedPoints({{3, 2}, {4, 1}, {3, 4}, {5, 3}}, -3, -2))),
          hn::Cell{3, 2}};
}

constexpr hn::Cell kSeedSceneStart{2, 3};
constexpr hn::Cell kSeedSceneGoal{9, 9};

/// The chapter's "time taken for the mobile robot to reach the target" [s]: Fig. 3 (triangle) 0.32,
/// Fig. 4 (square) 0.29.
inline double seedScenePaperTime(const std::string& kind) {
  return kind == "square" ? 0.29 : 0.32;
}

}  // namespace hn_dynamic_tool
