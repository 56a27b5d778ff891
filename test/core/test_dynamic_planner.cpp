// The hybrid DT + GJK planner of seed 003: its worked example against the seed's own
// Minkowski-point test, and seeded random-walk scenarios on a synthetic and a real map.
#include <gtest/gtest.h>

#include "cli_run.hpp"

#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <queue>
#include <sstream>
#include <random>
#include <string>

#include "harmonic_nav/core/dynamic_planner.hpp"
#include "harmonic_nav/core/map_io.hpp"

using namespace harmonic_nav;
using namespace harmonic_nav::dynamic;
using collision::ConvexPolygon;
using collision::Vec2;

namespace {

/// Test oracle for the goal distances: Dijkstra with octile moves (no corner cutting).
Grid<double> octileDijkstra(const Grid<std::uint8_t>& mask, const Cell& goal) {
  Grid<double> d(mask.info(), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> q;
  d[goal] = 0.0;
  q.push({0.0, mask.index(goal)});
  while (!q.empty()) {
    const auto [v, i] = q.top();
    q.pop();
    if (v > d[i]) continue;
    const Cell c = mask.info().cellOf(i);
    for (int k = 0; k < 8; ++k) {
      const Cell n{c.x + kNeighbourDx[k], c.y + kNeighbourDy[k]};
      if (!mask.inBounds(n) || !mask[n]) continue;
      if (k >= 4 && (!mask(c.x + kNeighbourDx[k], c.y) || !mask(c.x, c.y + kNeighbourDy[k])))
        continue;
      const double nv = v + (k < 4 ? 1.0 : std::sqrt(2.0));
      if (nv < d[n]) {
        d[n] = nv;
        q.push({nv, mask.index(n)});
      }
    }
  }
  return d;
}

OccupancyGrid openGrid(int w, int h, double res, double ox, double oy) {
  GridInfo info;
  info.width = w;
  info.height = h;
  info.resolution = res;
  info.origin.x = ox;
  info.origin.y = oy;
  return OccupancyGrid(info, occupancy::kFree);
}

/// The seed's collision test: the hull of the points robot_i - obstacle_j holds the origin.
bool seedCollides(const std::vector<Vec2>& robot, const std::vector<Vec2>& obstacle) {
  return ConvexPolygon::hullOf(collision::minkowskiDifferencePoints(robot, obstacle))
      .contains(Vec2::Zero(), 1e-12);
}

std::vector<Vec2> shifted(const std::vector<Vec2>& p, double dx, double dy) {
  std::vector<Vec2> o;
  for (const Vec2& q : p) o.emplace_back(q.x() + dx, q.y() + dy);
  return o;
}

}  // namespace

// Seed 003, section 5.1, on a grid of unit cells whose centres are the integer grid points
// (cell (i, j) is the point (i - 5, j), so the robot has room on its left too). The robot's
// reference point is its vertex nearest the goal, (2, 3), as the seed's "source pt"; the
// obstacle's is its vertex (3, 2). Touching counts as a collision.
TEST(DynamicPlanner, SeedWorkedExampleAvoidsThePredictedCollision) {
  constexpr int X0 = 5;
  const OccupancyGrid map = openGrid(16, 10, 1.0, -X0 - 0.5, -0.5);
  const std::vector<Vec2> robot_pts = {{1, 2}, {0, 3}, {2, 3}};
  const std::vector<Vec2> obst_pts = {{3, 2}, {4, 1}, {3, 4}, {5, 3}};
  const Shape robot = Shape::polygon(ConvexPolygon(shifted(robot_pts, -2, -3)));
  const Shape obstacle = Shape::polygon(ConvexPolygon::hullOf(shifted(obst_pts, -3, -2)));
  const Cell start{2 + X0, 3}, goal{8 + X0, 3};
  const DynamicPlanner planner(map, robot, goal, octileDijkstra);
  const std::vector<DynamicObstacle> obstacles = {{obstacle, Cell{3 + X0, 2}}};

  // Without the obstacle the DT step is east, to (2,2),(3,3),(1,3) as the seed says.
  const StepDecision free = planner.step(start, {});
  ASSERT_EQ(free.action, StepAction::kMove);
  EXPECT_EQ(free.next, (Cell{3 + X0, 3}));
  // The obstacle's move west, to (2,2),(3,1),(4,3),(2,4), collides with that step (seed's verdict).
  EXPECT_TRUE(seedCollides(shifted(robot_pts, 1, 0), shifted(obst_pts, -1, 0)));
  EXPECT_TRUE(planner.threatened(Cell{3 + X0, 3}, obstacles));

  // With the obstacle, the planner's choice equals the seed's procedure done by hand: the
  // neighbours by increasing goal distance (stay at its own rank), the first one that none of
  // the obstacle's 9 moves collides with by the Minkowski-point test; none: wait, unsafe.
  const StepDecision d = planner.step(start, obstacles);
  const Grid<double>& dist = planner.goalDistance();
  std::vector<std::pair<double, Cell>> order;
  for (int k = 0; k < 8; ++k) {
    const Cell n{start.x + kNeighbourDx[k], start.y + kNeighbourDy[k]};
    if (planner.traversable()[n]) order.push_back({dist[n], n});
  }
  order.push_back({dist[start], start});
  std::stable_sort(order.begin(), order.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  ASSERT_GE(order.size(), 9u);  // all 8 neighbours fit
  Cell expect{-1, -1};
  for (const auto& [v, c] : order) {
    bool hit = false;
    for (int m = -1; m < 8 && !hit; ++m) {
      const double ox = m < 0 ? 0 : kNeighbourDx[m], oy = m < 0 ? 0 : kNeighbourDy[m];
      hit =
          seedCollides(shifted(robot_pts, c.x - start.x, c.y - start.y), shifted(obst_pts, ox, oy));
    }
    if (!hit) {
      expect = c;
      break;
    }
  }
  ASSERT_NE(expect.x, -1) << "the seed's procedure finds a safe cell";
  EXPECT_EQ(d.next, expect);
  EXPECT_NE(d.next, (Cell{3 + X0, 3}));
  EXPECT_TRUE(d.safe);
  EXPECT_GT(d.collision_checks, 9);  // east was rejected after checking obstacle moves
  std::printf("seed example: DT step east rejected, robot goes to (%d, %d) after %d candidates\n",
              d.next.x - X0, d.next.y, d.candidates_tried);

  // Run it to the goal with the obstacle random-walking. On this small grid an obstacle that
  // ignores the robot can corner it (every cell, staying included, within its reach), so here
  // the obstacle does not step onto the robot; the robot's own moves are then the only way
  // to collide, and they never do.
  for (unsigned seed = 1; seed <= 20; ++seed) {
    std::vector<DynamicObstacle> obs = obstacles;
    ScenarioOptions so;
    so.obstacles_avoid_robot = true;
    so.seed = seed;
    so.max_steps = 300;
    const ScenarioResult r = runScenario(planner, start, obs, so);
    EXPECT_EQ(r.status, ScenarioStatus::kReached) << r.summary;
    EXPECT_EQ(r.collisions, 0) << r.summary;
    EXPECT_EQ(r.robot_path.back(), goal);
    EXPECT_GT(r.min_obstacle_clearance_m, 0.0);
  }
}

TEST(DynamicPlanner, ShapeMaskIsExactAgainstWallSquares) {
  OccupancyGrid map = openGrid(30, 20, 0.1, 0.0, 0.0);
  for (int y = 0; y < 20; ++y) map(15, y) = occupancy::kOccupied;  // a wall at x in [1.5, 1.6]
  map(15, 10) = occupancy::kFree;                                    // one-cell door
  const WallIndex walls(map, ShapeMaskOptions());
  const Shape disc = Shape::disc(0.12);
  const Grid<std::uint8_t> mask = shapeFreeMask(walls, disc);
  // Oracle: the disc at the cell centre is clear of every wall square and inside the grid.
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 30; ++x) {
      const double cx = (x + 0.5) * 0.1, cy = (y + 0.5) * 0.1;
      bool ok = cx - 0.12 > 0.0 && cx + 0.12 < 3.0 && cy - 0.12 > 0.0 && cy + 0.12 < 2.0;
      for (int wy = 0; wy < 20 && ok; ++wy) {
        if (!walls.blocked(15, wy)) continue;
        const double qx = std::clamp(cx, 1.5, 1.6), qy = std::clamp(cy, wy * 0.1, wy * 0.1 + 0.1);
        if (std::hypot(cx - qx, cy - qy) <= 0.12) ok = false;
      }
      EXPECT_EQ(mask(x, y) != 0, ok) << "cell " << x << ", " << y;
    }
  EXPECT_EQ(mask(15, 10), 0);  // the door is 0.1 m wide, the disc 0.24 m
}

TEST(DynamicPlanner, RandomWalkScenariosOnAnOfficeLikeMapNeverCollide) {
  // 6 x 4 m with a central wall and two doors, 5 cm cells.
  OccupancyGrid map = openGrid(120, 80, 0.05, 0.0, 0.0);
  for (int y = 0; y < 80; ++y)
    for (int x = 0; x < 120; ++x)
      if (x == 0 || y == 0 || x == 119 || y == 79 ||
          (x >= 58 && x <= 61 && !(y >= 12 && y < 26) && !(y >= 54 && y < 68)))
        map(x, y) = occupancy::kOccupied;
  int reached = 0, total_waits = 0;
  for (const char* kind : {"triangle", "square", "disc"}) {
    const Shape robot = std::string(kind) == "disc" ? Shape::disc(0.15)
                        : std::string(kind) == "square"
                            ? Shape::box(0.26, 0.26)
                            : Shape::polygon({{0.18, 0.0}, {-0.12, 0.13}, {-0.12, -0.13}});
    const DynamicPlanner planner(map, robot, Cell{110, 40}, octileDijkstra);
    for (unsigned seed = 1; seed <= 4; ++seed) {
      std::mt19937 rng(seed);
      std::vector<DynamicObstacle> obs;
      const Cell spots[] = {{30, 40}, {70, 20}, {70, 60}, {90, 40}, {45, 15}};
      for (const Cell& c : spots) obs.push_back({randomConvexShape(rng, 0.15), c});
      ScenarioOptions so;
      so.seed = seed;
      so.max_steps = 3000;
      const ScenarioResult r = runScenario(planner, Cell{10, 40}, obs, so);
      EXPECT_EQ(r.collisions, 0) << kind << " seed " << seed << ": " << r.summary;
      EXPECT_EQ(r.unsafe_waits, 0) << kind << " seed " << seed << ": " << r.summary;
      reached += r.status == ScenarioStatus::kReached;
      total_waits += r.waits;
      EXPECT_GE(r.min_wall_clearance_m, 0.0);
      EXPECT_GT(r.min_clearance_m, 0.0);
      // The path is a chain of 8-neighbour moves over traversable cells.
      for (std::size_t i = 1; i < r.robot_path.size(); ++i) {
        EXPECT_LE(std::abs(r.robot_path[i].x - r.robot_path[i - 1].x), 1);
        EXPECT_LE(std::abs(r.robot_path[i].y - r.robot_path[i - 1].y), 1);
        EXPECT_TRUE(planner.traversable()[r.robot_path[i]]);
      }
    }
  }
  EXPECT_EQ(reached, 12);
  std::printf("12 scenarios reached, %d waits in all\n", total_waits);
}

TEST(DynamicPlanner, RealMapScenario) {
  const std::string yaml = std::string(HARMONIC_NAV_SOURCE_DIR) + "/maps/turtlebot3_world/map.yaml";
  LoadedMap m;
  try {
    m = loadMap(yaml);
  } catch (const std::exception& e) {
    FAIL() << "cannot load " << yaml << " (a map of the repository): " << e.what();
  }
  const Shape robot = Shape::disc(0.1);
  // Goal and start: the traversable cells farthest apart along x in the middle rows.
  const WallIndex walls(m.grid, ShapeMaskOptions());
  Cell start{-1, -1}, goal{-1, -1};
  const int y = m.grid.height() / 2;
  for (int x = 0; x < m.grid.width(); ++x)
    if (walls.fits(robot, Cell{x, y})) {
      if (start.x < 0) start = Cell{x, y};
      goal = Cell{x, y};
    }
  ASSERT_GE(start.x, 0);
  const DynamicPlanner planner(m.grid, robot, goal, octileDijkstra);
  ASSERT_TRUE(std::isfinite(planner.goalDistance()[start]));
  std::mt19937 rng(3);
  std::vector<DynamicObstacle> obs;
  std::uniform_int_distribution<int> ux(0, m.grid.width() - 1), uy(0, m.grid.height() - 1);
  while (obs.size() < 6) {
    const Shape s = randomConvexShape(rng, 0.12);
    const Cell c{ux(rng), uy(rng)};
    if (walls.fits(s, c) && std::isfinite(planner.goalDistance()[c]) &&
        std::hypot(c.x - start.x, c.y - start.y) > 10)
      obs.push_back({s, c});
  }
  ScenarioOptions so;
  so.seed = 3;
  const ScenarioResult r = runScenario(planner, start, obs, so);
  EXPECT_EQ(r.status, ScenarioStatus::kReached) << r.summary;
  EXPECT_EQ(r.collisions, 0) << r.summary;
}

TEST(DynamicPlanner, BadInput) {
  const OccupancyGrid map = openGrid(10, 10, 1.0, 0.0, 0.0);
  EXPECT_THROW(DynamicPlanner(map, Shape::disc(0.3), Cell{20, 3}, octileDijkstra),
               std::invalid_argument);
  EXPECT_THROW(DynamicPlanner(map, Shape::disc(0.6), Cell{0, 0}, octileDijkstra),
               std::invalid_argument);  // border
  DynamicPlannerOptions o;
  o.safety_margin = -1.0;
  EXPECT_THROW(DynamicPlanner(map, Shape::disc(0.3), Cell{5, 5}, octileDijkstra, o),
               std::invalid_argument);
  const GoalDistanceFn wrong = [](const Grid<std::uint8_t>&, const Cell&) {
    return Grid<double>(3, 3, 1.0, 0.0);
  };
  EXPECT_THROW(DynamicPlanner(map, Shape::disc(0.3), Cell{5, 5}, wrong), std::invalid_argument);
  ScenarioOptions so;
  so.max_steps = 0;
  EXPECT_THROW(so.validate(), std::invalid_argument);
  // An unreachable start: walled-in cell.
  OccupancyGrid boxed = map;
  for (int k = 2; k <= 6; ++k)
    boxed(k, 2) = boxed(k, 6) = boxed(2, k) = boxed(6, k) = occupancy::kOccupied;
  const DynamicPlanner p(boxed, Shape::disc(0.3), Cell{8, 8}, octileDijkstra);
  EXPECT_EQ(p.step(Cell{4, 4}, {}).action, StepAction::kUnreachable);
  EXPECT_EQ(p.step(Cell{8, 8}, {}).action, StepAction::kAtGoal);
}

// ---- The tool harmonic_nav_dynamic, as a user runs it ------------------------------------------
// Found beside harmonic_nav_plan ($HARMONIC_NAV_CLI, or the path CMake gives;
// test/core/cli_run.hpp).
namespace {

// The tool's exit code; its standard output and error in `out` and `err`.
int runTool(const std::string& args, std::string& out, std::string& err) {
  const harmonic_nav_test::CliRun r = harmonic_nav_test::runTool("harmonic_nav_dynamic", args);
  out = r.out;
  err = r.err;
  return r.code;
}

}  // namespace

TEST(DynamicTool, UsageErrorsExitTwoWithAMessage) {
  std::string out, err;
  EXPECT_EQ(runTool("", out, err), 2);
  EXPECT_NE(err.find("--map is required"), std::string::npos) << err;
  const std::string map = std::string(HARMONIC_NAV_SOURCE_DIR) + "/maps/turtlebot3_world/map.yaml";
  EXPECT_EQ(runTool("--map " + map + " --json - --robot hexagon", out, err), 2);
  EXPECT_NE(err.find("--robot: expected triangle, square, disc or firebird"), std::string::npos)
      << err;
  EXPECT_EQ(runTool("--map " + map + " --json - --obstacles many", out, err), 2);
  EXPECT_EQ(runTool("--map " + map + " --frobnicate 1 --json -", out, err), 2);
  EXPECT_NE(err.find("unknown option --frobnicate"), std::string::npos) << err;
  EXPECT_EQ(runTool("--map " + map + " --frames 3 --json -", out, err), 2);
  EXPECT_NE(err.find("--frames needs --out"), std::string::npos) << err;
  EXPECT_EQ(runTool("--map /nonexistent/map.yaml --json -", out, err), 1);
}

TEST(DynamicTool, TurtlebotWorldRunReachesWithoutCollisions) {
  const std::string map = std::string(HARMONIC_NAV_SOURCE_DIR) + "/maps/turtlebot3_world/map.yaml";
  const std::string png = ::testing::TempDir() + "hn_dyn_" + std::to_string(::getpid());
  for (const char* robot : {"triangle", "square", "disc"}) {
    std::string out, err;
    const int code = runTool(
        "--map " + map + " --robot " + robot + " --obstacles 4 --seed 2 --out " + png + " --json -",
        out, err);
    ASSERT_EQ(code, 0) << robot << ": " << err << out;
    const nlohmann::json j = nlohmann::json::parse(out);
    EXPECT_TRUE(j["reached"].get<bool>()) << j.dump();
    EXPECT_EQ(j["collisions"].get<int>(), 0) << j.dump();
    EXPECT_EQ(j["obstacles"].get<int>(), 4);
    EXPECT_GT(j["min_clearance_m"].get<double>(), 0.0);
    EXPECT_EQ(j["steps"].get<int>(), j["moves"].get<int>() + j["waits"].get<int>());
    EXPECT_GE(j["path_length_m"].get<double>() + 1e-9, j["static_path_length_m"].get<double>());
    std::ifstream f(png + ".png", std::ios::binary);
    char sig[8] = {};
    f.read(sig, 8);
    EXPECT_EQ(std::string(sig + 1, 3), "PNG");
  }
  std::remove((png + ".png").c_str());
}

// Seed 003's Figs. 3-4 world and the Fire Bird V, through the tool.
TEST(DynamicTool, SeedSceneAndFireBirdRuns) {
  std::string out, err;
  EXPECT_EQ(runTool("--scene seed9x9 --json -", out, err), 2);
  EXPECT_NE(err.find("--scene: expected seed10x10"), std::string::npos) << err;
  const std::string map = std::string(HARMONIC_NAV_SOURCE_DIR) + "/maps/turtlebot3_world/map.yaml";
  EXPECT_EQ(runTool("--scene seed10x10 --map " + map + " --json -", out, err), 2);
  EXPECT_EQ(runTool("--scene seed10x10 --robot disc --json -", out, err), 2);
  EXPECT_EQ(runTool("--scene seed10x10 --robot firebird --json -", out, err), 2);
  EXPECT_EQ(runTool("--scene seed10x10 --obstacles 2 --json -", out, err), 2);
  EXPECT_EQ(runTool("--scene seed10x10 --repeat 0 --json -", out, err), 2);
  EXPECT_EQ(runTool("--map " + map + " --robot firebird --obstacle-speed -1 --json -", out, err),
            2);
  for (const char* robot : {"triangle", "square"}) {
    ASSERT_EQ(
        runTool(std::string("--scene seed10x10 --robot ") + robot + " --seed 3 --repeat 5 --json -",
                out, err),
        0)
        << robot << ": " << err << out;
    const nlohmann::json j = nlohmann::json::parse(out);
    EXPECT_TRUE(j["reached"].get<bool>());
    EXPECT_EQ(j["collisions"].get<int>(), 0);
    EXPECT_EQ(j["obstacles"].get<int>(), 1);
    EXPECT_EQ(j["goal"]["cell"], nlohmann::json({9, 9}));
    EXPECT_EQ(j["start"]["cell"], nlohmann::json({2, 3}));
    EXPECT_DOUBLE_EQ(j["paper_time_s"].get<double>(), std::string(robot) == "square" ? 0.29 : 0.32);
    EXPECT_TRUE(j["decision_time_ms"]["matches_run"].get<bool>());
    EXPECT_EQ(j["decision_time_ms"]["repeats"].get<int>(), 5);
    EXPECT_GT(j["decision_time_ms"]["median"].get<double>(), 0.0);
    EXPECT_GT(j["gjk_warm_start"]["queries"].get<long>(), 0);
  }
  ASSERT_EQ(runTool("--map " + map + " --robot firebird --obstacles 3 --seed 1 --json -", out, err),
            0)
      << err << out;
  const nlohmann::json j = nlohmann::json::parse(out);
  EXPECT_EQ(j["robot"], "firebird");
  EXPECT_TRUE(j["reached"].get<bool>());
  EXPECT_EQ(j["bumps"].get<int>(), 0);
  EXPECT_LE(j["ir_model"]["table1_max_counts"].get<double>(), 3.0);
  EXPECT_EQ(j["thresholds"]["ir3"].get<int>(), 229);
  EXPECT_LE(j["goal_error_m"].get<double>(), 0.15);
  EXPECT_TRUE(j["ir_rules"].get<bool>());
  // Without the rules: no rule-made turn or speed-up, only the white line stop.
  runTool("--map " + map + " --robot firebird --obstacles 3 --seed 1 --no-ir-rules --json -", out,
          err);
  const nlohmann::json k = nlohmann::json::parse(out);
  EXPECT_FALSE(k["ir_rules"].get<bool>());
  EXPECT_TRUE(k["reached"].get<bool>());
  for (const char* rule : {"front", "front_left", "front_right", "front_left_right", "back"})
    EXPECT_EQ(k["rule_events"][rule].get<int>(), 0) << rule;
  EXPECT_EQ(k["speed_up_steps"].get<int>(), 0);
}
