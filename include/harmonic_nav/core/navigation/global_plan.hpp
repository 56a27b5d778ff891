// The global planner: one dispatcher over the whole-map grid planners, used by the
// global_planner node and by harmonic_nav_plan (dijkstra, astar, dt, pt, wavefront, voronoi).
// One start/goal rule for all of them:
//   - start and goal outside the map: invalid_start / invalid_goal;
//   - a blocked or unreachable goal is replaced by the nearest reachable free cell within the
//     goal tolerance (navfn's default_tolerance), found by Dijkstra from the start;
//   - a start in the C-space margin is cleared for the query when clear_start is on (the
//     robot may leave the margin, as navfn lets it), else it is invalid_start.
// The transforms, the wavefront and the Voronoi roadmap then plan from that start to that goal.
//
//   navigation::GlobalPlanner gp(cspace, options);
//   GlobalPlanResult r = gp.plan(start_pose, goal_pose, tolerance);   // r.poses in the map frame
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "harmonic_nav/core/cspace.hpp"
#include "harmonic_nav/core/geometry.hpp"
#include "harmonic_nav/core/grid.hpp"
#include "harmonic_nav/core/planning/common.hpp"
#include "harmonic_nav/core/planning/dijkstra.hpp"
#include "harmonic_nav/core/planning/path_transform.hpp"
#include "harmonic_nav/core/planning/voronoi.hpp"

namespace harmonic_nav {
namespace navigation {

enum class GlobalMethod {
  kDijkstra,
  kAStar,
  kDistanceTransform,
  kPathTransform,
  kWavefront,
  kVoronoi
};
const char* toString(GlobalMethod m);
/// "dijkstra", "astar", "distance_transform" (or "dt"), "path_transform" (or "pt"),
/// "wavefront", "voronoi"; throws std::invalid_argument naming the value otherwise.
GlobalMethod globalMethodFromString(const std::string& s);

struct GlobalPlannerOptions {
  /// Graded costs off: a move costs its length alone.
  static constexpr double kDefaultCostWeight = 0.0;

  GlobalMethod method = GlobalMethod::kDijkstra;
  double default_tolerance = 0.0;  ///< [m] goal tolerance when a request gives none, >= 0
  /// A start cell in the C-space margin is made traversable for the query (the node: the
  /// robot may leave it); off, such a start is invalid_start.
  bool clear_start = true;
  /// Dijkstra, A* and the wavefront (the transforms use path_transform.transform's).
  planning::Connectivity connectivity = planning::Connectivity::kEight;
  /// Dijkstra and A*: a move costs length * (1 + w * mean costmap cost / 252); 0 = length only.
  double cost_weight = kDefaultCostWeight;
  /// A*: weighted A* (f = g + W h), the path within W of optimal; 1 = optimal A*.
  double weight = planning::GridSearchOptions{}.weight;
  /// The path transform's options; its `transform` (metric, connectivity) is the distance
  /// transform's too.
  planning::PathTransformOptions path_transform;
  planning::VoronoiOptions voronoi;

  void validate() const;
};

/// What a plan's method reports besides GridPlan (zero where it does not apply).
struct GlobalPlanStats {
  std::size_t ridge_nodes = 0;  ///< voronoi: ridge cells of the roadmap
  std::size_t ridge_edges = 0;
  double roadmap_ms = 0.0;      ///< voronoi: time to build the roadmap (once per map)
};

struct GlobalPlanResult {
  planning::GridPlan plan;    ///< status, cells, goal_used, length, cost, expansions, time
  std::vector<Pose2D>
      poses;  ///< cell centres in the map frame, start to goal; the last has the goal's yaw
  GlobalPlanStats stats;
  /// With plan(..., with_field = true): the method's field. Dijkstra and A*: cost from the start
  /// over the cells the search settled; the transforms: value to the goal; wavefront: the
  /// numbers; voronoi: the ridge coloured by clearance [m]. Infinite elsewhere.
  Grid<double> field;
  bool found() const { return plan.found(); }
  const std::string& summary() const { return plan.summary; }
};

class GlobalPlanner {
 public:
  explicit GlobalPlanner(const CSpace& cs, const GlobalPlannerOptions& options = {});
  ~GlobalPlanner();
  GlobalPlanner(const GlobalPlanner&) = delete;
  GlobalPlanner& operator=(const GlobalPlanner&) = delete;

  /// A new map (the buffers are rebuilt; the Voronoi roadmap, if used, too).
  void setMap(const CSpace& cs);
  /// Plans on `mask` (1 = free, the C-space's geometry) instead of the C-space's own, e.g. the
  /// C-space with laser hits; the transforms still take their clearance from the C-space.
  void setMask(const Grid<std::uint8_t>& mask);
  const CSpace& cspace() const { return cs_; }
  /// navfn's potential: the Dijkstra cost [cells] from every cell to `goal` over the planning
  /// mask, +infinity where not connected (all infinite when the goal cell is not free).
  Grid<double> potential(const Cell& goal);
  const GlobalPlannerOptions& options() const { return options_; }
  /// The traversable cells the planner searches (the C-space's free cells, or setMask's).
  const Grid<std::uint8_t>& mask() const { return mask_; }

  /// Plans from `start` to `goal` (map frame). tolerance < 0: options.default_tolerance.
  GlobalPlanResult plan(const Pose2D& start, const Pose2D& goal, double tolerance = -1.0,
                        bool with_field = false);

 private:
  GlobalPlanResult planCells(const Cell& s, const Cell& g, double tolerance, bool with_field);

  GlobalPlannerOptions options_;
  CSpace cs_;
  Grid<std::uint8_t> mask_;
  Grid<float> penalty_;  ///< the graded costs (cost_weight > 0)
  std::unique_ptr<planning::GridSearch> search_;
  std::unique_ptr<planning::VoronoiRoadmap> roadmap_;  ///< built on the first voronoi plan
};

}  // namespace navigation
}  // namespace harmonic_nav
