// The hybrid planner of seed 003 (Tamilselvi et al.): a distance transform from the goal gives
// the global path; each step the robot shape moves one cell to the neighbour with the least
// goal distance, unless GJK predicts a collision with a moving obstacle: for every obstacle
// all 8 possible next moves (and staying) are checked against the robot at the candidate cell,
// the best candidate that none of them collides with is taken, and otherwise the robot waits.
//
// Extension (option `evade`, on by default): candidates are ranked by goal distance with
// "stay" at the current cell's own value, so the robot prefers waiting to stepping back; an
// uphill (evasive) step is taken only when staying itself could be hit. The seed's flow chart
// tries all 8 neighbours in order before waiting (evade = false, allow_uphill = true).
//
// The goal distances come through a function argument (GoalDistanceFn), e.g. Jarvis's raster
// distance transform of planning/distance_transform.hpp, on the cells where the robot shape
// fits (shapeFreeMask). Model, as in the seed: robot and obstacles move at most one cell per
// step; collisions are checked at the step's end positions (no swept volumes).
//
// Header-only; standard library and Eigen only (the collision queries are compiled in the core).
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "harmonic_nav/core/occupancy.hpp"
#include "harmonic_nav/core/collision/collision.hpp"
#include "harmonic_nav/core/grid.hpp"

namespace harmonic_nav {
namespace dynamic {

using collision::Shape;

/// A moving convex obstacle: a shape at a cell centre (yaw of the map frame).
struct DynamicObstacle {
  Shape shape;
  Cell cell;
};

/// Which map cells block a shape.
struct ShapeMaskOptions {
  int occupied_threshold =
      occupancy::kOccupiedThreshold;  ///< OccupancyGrid value >= this is a wall (1..100)
  bool unknown_blocks = true;   ///< unknown (-1) cells count as walls
  void validate() const {
    if (occupied_threshold < 1 || occupied_threshold > 100)
      throw std::invalid_argument("ShapeMaskOptions.occupied_threshold must be in 1..100 (got " +
                                  std::to_string(occupied_threshold) + ")");
  }
  bool blocks(std::int8_t v) const { return v < 0 ? unknown_blocks : v >= occupied_threshold; }
};

/// World pose of a shape placed on a cell centre, axes along the grid's.
inline Pose2D cellPose(const GridInfo& info, const Cell& c) {
  Pose2D p = info.cellCentre(c);
  p.yaw = info.origin.yaw;
  return p;
}

/// The map's blocking cells (a copy) with a summed-area table for O(1) "any wall in this
/// rectangle" queries, and exact shape-against-wall-cell tests.
class WallIndex {
 public:
  WallIndex() = default;
  WallIndex(const OccupancyGrid& map, const ShapeMaskOptions& o) : info_(map.info()), opt_(o) {
    o.validate();
    const int w = info_.width, h = info_.height;
    sum_.assign(static_cast<std::size_t>(w + 1) * (h + 1), 0);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        at(x + 1, y + 1) = at(x, y + 1) + at(x + 1, y) - at(x, y) + (o.blocks(map(x, y)) ? 1 : 0);
    blocked_ = Grid<std::uint8_t>(info_, 0);
    for (std::size_t i = 0; i < map.size(); ++i) blocked_[i] = o.blocks(map[i]) ? 1 : 0;
  }
  /// Blocking cells in [x0, x1] x [y0, y1] (clipped; outside the grid counts as wall).
  long count(int x0, int y0, int x1, int y1) const {
    long outside = 0;
    if (x0 < 0 || y0 < 0 || x1 >= info_.width || y1 >= info_.height) outside = 1;
    x0 = std::max(x0, 0), y0 = std::max(y0, 0), x1 = std::min(x1, info_.width - 1),
    y1 = std::min(y1, info_.height - 1);
    if (x0 > x1 || y0 > y1) return outside;
    return outside + at(x1 + 1, y1 + 1) - at(x0, y1 + 1) - at(x1 + 1, y0) + at(x0, y0);
  }
  bool blocked(int x, int y) const { return !info_.inBounds(x, y) || blocked_(x, y) != 0; }
  const GridInfo& info() const { return info_; }

  /// Does `shape` at cell `c` (cellPose) stay clear of every wall cell and of the squares
  /// outside the grid (touching counts as a hit)? Exact: shape against each square in range.
  bool fits(const Shape& shape, const Cell& c) const {
    const double res = info_.resolution;
    const int r = static_cast<int>(std::ceil(shape.boundingRadius() / res - 0.5 + 1e-9));
    if (count(c.x - r, c.y - r, c.x + r, c.y + r) == 0) return true;
    const Shape cell = Shape::box(res, res);
    const collision::PlacedShape placed(shape, cellPose(info_, c));
    const double R = shape.boundingRadius();
    // Wall cells within the bounding disc, nearest first (the likeliest hits).
    std::vector<std::pair<double, Cell>> near;
    for (int y = c.y - r; y <= c.y + r; ++y)
      for (int x = c.x - r; x <= c.x + r; ++x) {
        if (!blocked(x, y)) continue;  // cells outside the grid are walls too
        const double g = squareGap(c, x, y);
        if (g <= R) near.push_back({g, Cell{x, y}});
      }
    std::sort(near.begin(), near.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& w : near)
      if (collision::distance(placed, collision::PlacedShape(cell, cellPose(info_, w.second)))
              .status == collision::CollisionStatus::kIntersecting)
        return false;
    return true;
  }
  /// Distance [m] from `shape` at cell `c` to the nearest wall cell within `reach` cells of its
  /// bounding disc (infinity when none is that close).
  double wallClearance(const Shape& shape, const Cell& c, int reach = 4) const {
    const double res = info_.resolution;
    const int r = static_cast<int>(std::ceil(shape.boundingRadius() / res)) + reach;
    double best = std::numeric_limits<double>::infinity();
    if (count(c.x - r, c.y - r, c.x + r, c.y + r) == 0) return best;
    const Shape cell = Shape::box(res, res);
    const collision::PlacedShape placed(shape, cellPose(info_, c));
    for (int y = c.y - r; y <= c.y + r; ++y)
      for (int x = c.x - r; x <= c.x + r; ++x) {
        if (!info_.inBounds(x, y) || !blocked(x, y)) continue;
        if (squareGap(c, x, y) - shape.boundingRadius() >= best) continue;  // cannot be closer
        best = std::min(best, collision::distance(
                                  placed, collision::PlacedShape(cell, cellPose(info_, Cell{x, y})))
                                  .distance);
      }
    return best;
  }

  /// Distance [m] from the centre of cell c to the square of cell (x, y).
  double squareGap(const Cell& c, int x, int y) const {
    const double gx = std::max(std::abs(x - c.x) - 0.5, 0.0),
                 gy = std::max(std::abs(y - c.y) - 0.5, 0.0);
    return std::hypot(gx, gy) * info_.resolution;
  }

 private:
  long& at(int x, int y) { return sum_[static_cast<std::size_t>(y) * (info_.width + 1) + x]; }
  long at(int x, int y) const { return sum_[static_cast<std::size_t>(y) * (info_.width + 1) + x]; }
  GridInfo info_;
  ShapeMaskOptions opt_;
  std::vector<long> sum_;
  Grid<std::uint8_t> blocked_;
};

/// The cells where `shape` fits (1) or hits a wall (0).
inline Grid<std::uint8_t> shapeFreeMask(const WallIndex& walls, const Shape& shape) {
  Grid<std::uint8_t> mask(walls.info(), 0);
  for (int y = 0; y < mask.height(); ++y)
    for (int x = 0; x < mask.width(); ++x) mask(x, y) = walls.fits(shape, Cell{x, y}) ? 1 : 0;
  return mask;
}

struct DynamicPlannerOptions {
  bool evade =
      true;  ///< rank "stay" at its own goal distance; uphill steps only when staying is unsafe
  bool allow_uphill = true;   ///< consider neighbours farther from the goal at all
  double safety_margin = 0.0; ///< [m] a move is threatened when the clearance is <= this
  /// false: the project's GJK distance (touching counts as a collision, exact for polygons);
  /// true: libccd's intersection test by `algorithm` (its verdict on exactly touching shapes
  /// may go either way, which matters on integer grids like the seed's; margin then unused).
  bool use_libccd = false;
  collision::Algorithm algorithm = collision::Algorithm::kGJK;
  void validate() const {
    if (!(safety_margin >= 0.0) || !std::isfinite(safety_margin))
      throw std::invalid_argument(
          "DynamicPlannerOptions.safety_margin must be a finite number >= 0");
  }
};

enum class StepAction { kMove, kWait, kAtGoal, kUnreachable };
inline const char* toString(StepAction a) {
  switch (a) {
    case StepAction::kMove: return "move";
    case StepAction::kWait: return "wait";
    case StepAction::kAtGoal: return "at_goal";
    case StepAction::kUnreachable: return "unreachable";
  }
  return "?";
}

/// One decision of the planner.
struct StepDecision {
  StepAction action = StepAction::kWait;
  Cell next;                  ///< the cell to be in after this step
  bool safe = true;           ///< false: no candidate (not even staying) was safe; the robot waits
  int candidates_tried = 0;
  long collision_checks = 0;  ///< robot-obstacle GJK queries made (after the broad phase)
};

/// Goal distances [any unit, monotone in path length] over `traversable` (nonzero cells);
/// infinity where the goal cannot be reached.
using GoalDistanceFn =
    std::function<Grid<double>(const Grid<std::uint8_t>& traversable, const Cell& goal)>;

class DynamicPlanner {
 public:
  DynamicPlanner(const OccupancyGrid& map, Shape robot, const Cell& goal,
                 const GoalDistanceFn& goal_distance, const DynamicPlannerOptions& options = {},
                 const ShapeMaskOptions& mask_options = {})
      : DynamicPlanner(WallIndex(map, mask_options), std::move(robot), goal, goal_distance,
                       options) {}

  /// With a prebuilt wall index and, optionally, the robot's traversable mask
  /// (shapeFreeMask(walls, robot)) to save recomputing it for several goals.
  DynamicPlanner(WallIndex walls, Shape robot, const Cell& goal,
                 const GoalDistanceFn& goal_distance, const DynamicPlannerOptions& options,
                 const Grid<std::uint8_t>* traversable = nullptr)
      : walls_(std::move(walls)), robot_(std::move(robot)), goal_(goal), opt_(options) {
    opt_.validate();
    const GridInfo& info = walls_.info();
    if (!info.inBounds(goal))
      throw std::invalid_argument("DynamicPlanner: goal cell is outside the map");
    if (traversable && !traversable->info().sameFrame(info))
      throw std::invalid_argument(
          "DynamicPlanner: the traversable mask has another frame than the map");
    traversable_ = traversable ? *traversable : shapeFreeMask(walls_, robot_);
    if (!traversable_[goal])
      throw std::invalid_argument("DynamicPlanner: the robot shape does not fit at the goal cell");
    dist_ = goal_distance(traversable_, goal);
    if (!dist_.info().sameFrame(info))
      throw std::invalid_argument(
          "DynamicPlanner: the goal distance grid has another frame than the map");
  }

  const Grid<std::uint8_t>& traversable() const { return traversable_; }
  const Grid<double>& goalDistance() const { return dist_; }
  const WallIndex& walls() const { return walls_; }
  const Shape& robot() const { return robot_; }
  const Cell& goal() const { return goal_; }
  const DynamicPlannerOptions& options() const { return opt_; }

  /// Could any of the obstacles' 9 possible next positions collide with the robot at `c`?
  bool threatened(const Cell& c, const std::vector<DynamicObstacle>& obstacles,
                  long* checks = nullptr) const {
    const GridInfo& info = walls_.info();
    const collision::PlacedShape r(robot_, cellPose(info, c));
    for (const DynamicObstacle& o : obstacles) {
      const double dx = (c.x - o.cell.x) * info.resolution, dy = (c.y - o.cell.y) * info.resolution;
      const double reach = robot_.boundingRadius() + o.shape.boundingRadius() +
                           std::sqrt(2.0) * info.resolution + opt_.safety_margin + 1e-9;
      if (dx * dx + dy * dy > reach * reach) continue;  // broad phase: no move of o can reach
      for (int m = -1; m < 8; ++m) {
        const Cell oc =
            m < 0 ? o.cell : Cell{o.cell.x + kNeighbourDx[m], o.cell.y + kNeighbourDy[m]};
        const collision::PlacedShape p(o.shape, cellPose(info, oc));
        if (checks) ++*checks;
        if (opt_.use_libccd) {
          if (collision::intersect(r, p, opt_.algorithm) ==
              collision::CollisionStatus::kIntersecting)
            return true;
        } else if (collision::distance(r, p).distance <= opt_.safety_margin) {
          return true;
        }
      }
    }
    return false;
  }

  /// The seed's decision for the robot at `robot` with the obstacles where they are now.
  StepDecision step(const Cell& robot, const std::vector<DynamicObstacle>& obstacles) const {
    StepDecision d;
    d.next = robot;
    if (robot == goal_) {
      d.action = StepAction::kAtGoal;
      return d;
    }
    if (!dist_.inBounds(robot) || !std::isfinite(dist_[robot])) {
      d.action = StepAction::kUnreachable;
      d.safe = !threatened(robot, obstacles, &d.collision_checks);
      return d;
    }
    struct Cand {
      double value;
      int order;
      Cell cell;
    };
    std::vector<Cand> cands;
    const double here = dist_[robot];
    for (int k = 0; k < 8; ++k) {
      const Cell n{robot.x + kNeighbourDx[k], robot.y + kNeighbourDy[k]};
      if (!traversable_.inBounds(n) || !traversable_[n] || !std::isfinite(dist_[n])) continue;
      if (!opt_.allow_uphill && !(dist_[n] < here)) continue;
      cands.push_back({dist_[n], k, n});
    }
    if (opt_.evade) cands.push_back({here, 8, robot});  // staying ranks at its own value
    std::stable_sort(cands.begin(), cands.end(),
                     [](const Cand& a, const Cand& b) { return a.value < b.value; });
    for (const Cand& c : cands) {
      ++d.candidates_tried;
      if (!threatened(c.cell, obstacles, &d.collision_checks)) {
        d.next = c.cell;
        d.action = c.cell == robot ? StepAction::kWait : StepAction::kMove;
        return d;
      }
    }
    d.action = StepAction::kWait;
    d.next = robot;
    d.safe = opt_.evade ? false : !threatened(robot, obstacles, &d.collision_checks);
    return d;
  }

 private:
  WallIndex walls_;
  Shape robot_;
  Cell goal_;
  DynamicPlannerOptions opt_;
  Grid<std::uint8_t> traversable_;
  Grid<double> dist_;
};

// ---- A headless scenario: seeded random-walk obstacles that respect walls ---------------------

enum class ScenarioStatus { kReached, kStepLimit, kUnreachable };
inline const char* toString(ScenarioStatus s) {
  switch (s) {
    case ScenarioStatus::kReached: return "reached";
    case ScenarioStatus::kStepLimit: return "step_limit";
    case ScenarioStatus::kUnreachable: return "unreachable";
  }
  return "?";
}

struct ScenarioOptions {
  int max_steps = 20000;          ///< steps (moves + waits) before giving up, >= 1
  unsigned seed = 1;              ///< random walks
  double obstacle_stay_weight = 1.0;  ///< weight of "stay" against 1 per move in the walk, >= 0
  bool obstacles_avoid_robot =
      false;  ///< false: obstacles ignore the robot (only walls and each other)
  bool record_paths = true;
  void validate() const {
    if (max_steps < 1) throw std::invalid_argument("ScenarioOptions.max_steps must be >= 1");
    if (!(obstacle_stay_weight >= 0.0) || !std::isfinite(obstacle_stay_weight))
      throw std::invalid_argument(
          "ScenarioOptions.obstacle_stay_weight must be a finite number >= 0");
  }
};

struct ScenarioResult {
  ScenarioStatus status = ScenarioStatus::kStepLimit;
  int steps = 0;                  ///< iterations run (moves + waits)
  int moves = 0;
  int waits = 0;
  int unsafe_waits = 0;           ///< waits where even staying could be hit
  int collisions = 0;  ///< steps that ended with the robot intersecting an obstacle or a wall
  double min_clearance_m = std::numeric_limits<double>::infinity();  ///< to obstacles and walls
  double min_obstacle_clearance_m =
      std::numeric_limits<double>::infinity();  ///< to moving obstacles
  double min_wall_clearance_m = std::numeric_limits<double>::infinity();      ///< to wall cells
  double path_length_m = 0.0;
  long collision_checks = 0;
  double time_ms = 0.0;
  std::vector<Cell> robot_path;                  ///< robot cell after each step (start first)
  std::vector<std::vector<Cell>> obstacle_paths; ///< per obstacle, its cell after each step
  std::string summary;
};

/// Runs the robot from `start` among `obstacles` (moved in place) until it reaches the goal or
/// max_steps. Each step: the planner decides from the obstacles' current cells; the robot
/// moves; then each obstacle takes a random one of its 9 moves that keeps it clear of walls and
/// of the other obstacles (and of the robot when obstacles_avoid_robot). Collisions and
/// clearances are then measured with the own GJK distance, independently of the planner's test.
inline ScenarioResult runScenario(const DynamicPlanner& planner, const Cell& start,
                                  std::vector<DynamicObstacle>& obstacles,
                                  const ScenarioOptions& opt = {}) {
  opt.validate();
  const auto t0 = std::chrono::steady_clock::now();
  const GridInfo& info = planner.walls().info();
  ScenarioResult res;
  std::mt19937 rng(opt.seed);
  Cell robot = start;
  if (opt.record_paths) {
    res.robot_path.push_back(robot);
    res.obstacle_paths.resize(obstacles.size());
    for (std::size_t i = 0; i < obstacles.size(); ++i)
      res.obstacle_paths[i].push_back(obstacles[i].cell);
  }
  auto overlaps = [&](const Shape& a, const Cell& ca, const Shape& b, const Cell& cb) {
    return collision::distance(collision::PlacedShape(a, cellPose(info, ca)),
                               collision::PlacedShape(b, cellPose(info, cb)))
               .status == collision::CollisionStatus::kIntersecting;
  };
  auto measure = [&]() {
    const collision::PlacedShape r(planner.robot(), cellPose(info, robot));
    bool hit = !planner.walls().fits(planner.robot(), robot);
    for (const DynamicObstacle& o : obstacles) {
      const collision::Separation s =
          collision::distance(r, collision::PlacedShape(o.shape, cellPose(info, o.cell)));
      res.min_obstacle_clearance_m = std::min(res.min_obstacle_clearance_m, s.distance);
      hit = hit || s.status == collision::CollisionStatus::kIntersecting;
    }
    res.min_wall_clearance_m =
        std::min(res.min_wall_clearance_m, planner.walls().wallClearance(planner.robot(), robot));
    res.collisions += hit ? 1 : 0;
  };
  measure();
  while (res.steps < opt.max_steps) {
    const StepDecision d = planner.step(robot, obstacles);
    res.collision_checks += d.collision_checks;
    if (d.action == StepAction::kAtGoal) {
      res.status = ScenarioStatus::kReached;
      break;
    }
    if (d.action == StepAction::kUnreachable) {
      res.status = ScenarioStatus::kUnreachable;
      break;
    }
    ++res.steps;
    if (d.action == StepAction::kMove) {
      ++res.moves;
      res.path_length_m += std::hypot(d.next.x - robot.x, d.next.y - robot.y) * info.resolution;
      robot = d.next;
    } else {
      ++res.waits;
      if (!d.safe) ++res.unsafe_waits;
    }
    // The obstacles' random walk.
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
      DynamicObstacle& o = obstacles[i];
      std::vector<Cell> opts;
      std::vector<double> w;
      for (int m = -1; m < 8; ++m) {
        const Cell c =
            m < 0 ? o.cell : Cell{o.cell.x + kNeighbourDx[m], o.cell.y + kNeighbourDy[m]};
        if (m >= 0 && !planner.walls().fits(o.shape, c)) continue;
        bool ok = true;
        for (std::size_t j = 0; j < obstacles.size() && ok && m >= 0; ++j)
          if (j != i && overlaps(o.shape, c, obstacles[j].shape, obstacles[j].cell)) ok = false;
        if (ok && m >= 0 && opt.obstacles_avoid_robot &&
            overlaps(o.shape, c, planner.robot(), robot))
          ok = false;
        if (!ok) continue;
        opts.push_back(c);
        w.push_back(m < 0 ? opt.obstacle_stay_weight : 1.0);
      }
      double total = 0.0;
      for (double x : w) total += x;
      if (opts.empty() || !(total > 0.0)) continue;
      std::discrete_distribution<int> pick(w.begin(), w.end());
      o.cell = opts[static_cast<std::size_t>(pick(rng))];
    }
    if (opt.record_paths) {
      res.robot_path.push_back(robot);
      for (std::size_t i = 0; i < obstacles.size(); ++i)
        res.obstacle_paths[i].push_back(obstacles[i].cell);
    }
    measure();
    if (robot == planner.goal()) {
      res.status = ScenarioStatus::kReached;
      break;
    }
  }
  res.min_clearance_m = std::min(res.min_obstacle_clearance_m, res.min_wall_clearance_m);
  res.time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  res.summary = std::string(toString(res.status)) + " after " + std::to_string(res.steps) +
                " steps (" + std::to_string(res.moves) + " moves, " + std::to_string(res.waits) +
                " waits, " + std::to_string(res.unsafe_waits) + " unsafe), " +
                std::to_string(res.collisions) + " collisions, " +
                std::to_string(res.collision_checks) + " GJK checks, " +
                std::to_string(res.time_ms) + " ms";
  return res;
}

/// Random convex obstacle shapes: the hull of 3..8 random points in a disc of `radius` [m].
inline Shape randomConvexShape(std::mt19937& rng, double radius) {
  std::uniform_real_distribution<double> a(0.0, 2.0 * collision::kPi), r(0.5, 1.0);
  std::uniform_int_distribution<int> n(3, 8);
  for (;;) {
    std::vector<collision::Vec2> pts;
    const int k = n(rng);
    for (int i = 0; i < k; ++i) {
      const double t = a(rng), s = radius * r(rng);
      pts.emplace_back(s * std::cos(t), s * std::sin(t));
    }
    try {
      const collision::ConvexPolygon p = collision::ConvexPolygon::hullOf(pts);
      if (p.area() > 0.2 * radius * radius) return Shape::polygon(p);
    } catch (const std::invalid_argument&) {
    }
  }
}

}  // namespace dynamic
}  // namespace harmonic_nav
