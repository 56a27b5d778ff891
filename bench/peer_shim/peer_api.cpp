// Shim (harmonic_nav bench): a C interface to the peer planners (ros-planning/navigation's
// navfn and global_planner), compiled by bench_global at run time together with the peer's own
// sources from --peer-src; the peer's code is never copied into this repository.
//
// Each call does what one makePlan() of the ROS wrapper does after the costmap is read, on a
// binary costmap (0 free, 254 lethal) of nx * ny cells, start and goal given as cells:
//   navfn (navfn_ros.cpp):  setNavArr, setCostmap(costs, true, allow_unknown = true),
//                           setStart(goal), setGoal(start), calcNavFnDijkstra(true)
//                           (propagation from the goal until the start, then calcPath);
//   global_planner (planner_core.cpp, defaults: quadratic calculator, gradient path,
//                           old_navfn_behavior off, outline_map on, lethal 253, neutral 50,
//                           factor 3): setSize on the calculator, expander and path maker,
//                           a new potential array, outlineMap, calculatePotentials(...,
//                           nx * ny * 2 cycles), clearEndpoint, getPath.
// The planner objects live across calls, as in the ROS wrappers. Returns 1 when a path was
// found; *length receives the path length in cells (sum of segment lengths).
#include <cmath>
#include <cstring>
#include <memory>
#include <utility>
#include <vector>

#include <global_planner/astar.h>
#include <global_planner/dijkstra.h>
#include <global_planner/gradient_path.h>
#include <global_planner/quadratic_calculator.h>
#include <navfn/navfn.h>

namespace {

double polylineLength(const std::vector<std::pair<float, float>>& p) {
  double s = 0.0;
  for (std::size_t i = 1; i < p.size(); ++i)
    s += std::hypot(double(p[i].first) - p[i - 1].first, double(p[i].second) - p[i - 1].second);
  return s;
}

std::unique_ptr<navfn::NavFn> g_navfn;
std::vector<unsigned char> g_costs;

struct GlobalPlannerState {
  std::unique_ptr<global_planner::QuadraticCalculator> calc;
  std::unique_ptr<global_planner::Expander> expander;
  std::unique_ptr<global_planner::GradientPath> path;
};
GlobalPlannerState g_gp[2];  // 0: Dijkstra, 1: A*

void outlineMap(unsigned char* costarr, int nx, int ny, unsigned char value) {
  // planner_core.cpp's GlobalPlanner::outlineMap (a private member there).
  for (int i = 0; i < nx; i++) costarr[i] = value;
  for (int i = 0; i < nx; i++) costarr[(ny - 1) * nx + i] = value;
  for (int i = 0; i < ny; i++) costarr[i * nx] = value;
  for (int i = 0; i < ny; i++) costarr[i * nx + nx - 1] = value;
}

}  // namespace

extern "C" int peer_navfn_plan(const unsigned char* costs, int nx, int ny, int sx, int sy, int gx,
                               int gy, double* length) {
  if (!g_navfn) g_navfn.reset(new navfn::NavFn(nx, ny));
  navfn::NavFn& nf = *g_navfn;
  nf.setNavArr(nx, ny);
  nf.setCostmap(costs, true, true);
  int map_start[2] = {sx, sy}, map_goal[2] = {gx, gy};
  nf.setStart(map_goal);  // navfn_ros: propagation from the goal, path from the start
  nf.setGoal(map_start);
  nf.calcNavFnDijkstra(true);
  const int len = nf.getPathLen();
  const float* x = nf.getPathX();
  const float* y = nf.getPathY();
  std::vector<std::pair<float, float>> p;
  for (int i = 0; i < len; ++i) p.emplace_back(x[i], y[i]);
  *length = polylineLength(p);
  return len > 0 ? 1 : 0;
}

extern "C" int peer_global_planner_plan(const unsigned char* costs, int nx, int ny, int sx, int sy,
                                        int gx, int gy, int astar, double* length) {
  GlobalPlannerState& s = g_gp[astar ? 1 : 0];
  if (!s.calc) {
    s.calc.reset(new global_planner::QuadraticCalculator(nx, ny));
    if (astar) {
      s.expander.reset(new global_planner::AStarExpansion(s.calc.get(), nx, ny));
    } else {
      auto* de = new global_planner::DijkstraExpansion(s.calc.get(), nx, ny);
      de->setPreciseStart(true);  // planner_core.cpp: !old_navfn_behavior_
      s.expander.reset(de);
    }
    s.path.reset(new global_planner::GradientPath(s.calc.get()));
    s.expander->setHasUnknown(true);
    s.expander->setLethalCost(253);
    s.path->setLethalCost(253);
    s.expander->setNeutralCost(50);
    s.expander->setFactor(3.0);
  }
  // makePlan(): the costmap's char map is modified in place by outlineMap; use a copy.
  g_costs.assign(costs, costs + static_cast<std::size_t>(nx) * ny);
  unsigned char* cm = g_costs.data();
  s.calc->setSize(nx, ny);
  s.expander->setSize(nx, ny);
  s.path->setSize(nx, ny);
  std::unique_ptr<float[]> potential(new float[static_cast<std::size_t>(nx) * ny]);
  outlineMap(cm, nx, ny, costmap_2d::LETHAL_OBSTACLE);
  bool found = s.expander->calculatePotentials(cm, sx, sy, gx, gy, nx * ny * 2, potential.get());
  s.expander->clearEndpoint(cm, potential.get(), gx, gy, 2);
  std::vector<std::pair<float, float>> p;
  if (found) found = s.path->getPath(potential.get(), sx, sy, gx, gy, p);
  *length = found ? polylineLength(p) : 0.0;
  return found ? 1 : 0;
}
