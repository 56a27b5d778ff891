// The team's worlds: the open field and a loaded map with hidden obstacles, targets, sectors and
// starts (include/harmonic_nav/core/team/simulator.hpp), and the options' checks.
#include <algorithm>
#include <cmath>
#include <deque>
#include <random>
#include <string>

#include "harmonic_nav/core/edt.hpp"
#include "harmonic_nav/core/error.hpp"
#include "harmonic_nav/core/occupancy.hpp"
#include "harmonic_nav/core/team/simulator.hpp"

namespace harmonic_nav {
namespace team {

namespace {

[[noreturn]] void bad(const char* owner, const char* key, double v, const std::string& rule) {
  throw InputError(owner, std::string("key '") + key + "'",
                   rule + " (got " + std::to_string(v) + ")");
}

bool isWall(std::int8_t v) {
  return v < 0 || v >= occupancy::kOccupiedThreshold;
}

Vec2 centre(const GridInfo& info, const Cell& c) {
  double x, y;
  info.cellToWorld(c, x, y);
  return Vec2(x, y);
}

/// Cells reachable from `from` through cells whose clearance is at least `clear`.
Grid<std::uint8_t> reachable(const Grid<float>& edt, const Cell& from, double clear) {
  Grid<std::uint8_t> r(edt.info(), 0);
  if (!edt.inBounds(from) || edt(from.x, from.y) < clear) return r;
  std::deque<Cell> q{from};
  r(from.x, from.y) = 1;
  while (!q.empty()) {
    const Cell c = q.front();
    q.pop_front();
    const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
    for (int k = 0; k < 4; ++k) {
      const Cell n{c.x + dx[k], c.y + dy[k]};
      if (!edt.inBounds(n) || r(n.x, n.y) || edt(n.x, n.y) < clear) continue;
      r(n.x, n.y) = 1;
      q.push_back(n);
    }
  }
  return r;
}

TeamScenario populate(TeamScenario sc, const ScenarioOptions& so, const TeamOptions& to,
                      const Vec2* goal) {
  const GridInfo& info = sc.map.info();
  const Grid<float> edt =
      euclideanDistanceTransform(info, [&](std::size_t i) { return isWall(sc.map.data()[i]); });
  const double wm = to.wallMargin(info.resolution);
  const double robot_clear = to.robot_radius + wm + 0.02;
  const double pair_clear = to.pairRadius() + wm;
  // The goal: given, else the free cell of most clearance.
  Cell gc{0, 0};
  if (goal) {
    if (!info.worldToCell(goal->x(), goal->y(), gc) || edt(gc.x, gc.y) < robot_clear)
      throw InputError(sc.name, "goal", "the goal is outside the map or too close to a wall");
  } else {
    float best = -1.0f;
    for (int y = 0; y < info.height; ++y)
      for (int x = 0; x < info.width; ++x)
        if (edt(x, y) > best && std::isfinite(edt(x, y))) best = edt(x, y), gc = Cell{x, y};
    if (best < pair_clear) throw InputError(sc.name, "map", "no free space wide enough for a pair");
  }
  sc.goal = centre(info, gc);
  const Grid<std::uint8_t> free_r = reachable(edt, gc, robot_clear);
  const Grid<std::uint8_t> free_p = reachable(edt, gc, pair_clear);
  std::mt19937 rng(so.seed);
  std::vector<Cell> pair_cells, robot_cells;
  for (int y = 0; y < info.height; ++y)
    for (int x = 0; x < info.width; ++x) {
      if (free_p(x, y)) pair_cells.push_back(Cell{x, y});
      if (free_r(x, y)) robot_cells.push_back(Cell{x, y});
    }
  // Starts: rings around the goal.
  const double spacing = 2 * to.robot_radius + to.robotMargin() + 0.12;
  for (int ring = 1; static_cast<int>(sc.starts.size()) < to.robots && ring < 40; ++ring) {
    const double rad = 0.35 + (ring - 1) * spacing;
    const int n = std::max(1, static_cast<int>(std::floor(2 * kPi * rad / spacing)));
    for (int k = 0; k < n && static_cast<int>(sc.starts.size()) < to.robots; ++k) {
      const double a = 2 * kPi * k / n + 0.3 * ring;
      const Vec2 p = sc.goal + rad * Vec2(std::cos(a), std::sin(a));
      Cell c;
      if (!info.worldToCell(p.x(), p.y(), c) || !free_r(c.x, c.y)) continue;
      sc.starts.push_back(p);
    }
  }
  if (static_cast<int>(sc.starts.size()) < to.robots)
    throw InputError(sc.name, "starts", "no room for " + std::to_string(to.robots) + " robots");
  const double start_reach = 0.35 + (sc.starts.size() / 6.0 + 1.0) * spacing;
  // Targets: where a pair fits, away from the goal and from each other.
  std::uniform_int_distribution<std::size_t> pick(0,
                                                  pair_cells.empty() ? 0 : pair_cells.size() - 1);
  auto draw = [&]() { return centre(info, pair_cells[pick(rng)]); };
  if (pair_cells.empty() && so.small + so.big > 0)
    throw InputError(sc.name, "map", "no reachable space for targets");
  for (int k = 0; k < so.small + so.big; ++k) {
    for (int attempt = 0; attempt < 2000; ++attempt) {
      const Vec2 p = draw();
      if ((p - sc.goal).norm() < std::max(to.goal_radius + 1.0, start_reach + 0.3)) continue;
      bool ok = true;
      for (const WorldTarget& t : sc.targets) ok = ok && (t.position - p).norm() > 0.8;
      if (!ok) continue;
      sc.targets.push_back(WorldTarget{p, k >= so.small});
      break;
    }
  }
  if (static_cast<int>(sc.targets.size()) < so.small + so.big)
    throw InputError(sc.name, "targets",
                     "could not place every target (" + std::to_string(pair_cells.size()) +
                         " cells where a bonded pair fits)");
  // Sectors: squares over the map, each swept from its reachable cell nearest the square's
  // centre.
  const double s = so.sector_size;
  double x0, y0, x1, y1;
  info.gridToWorld(0, 0, x0, y0);
  info.gridToWorld(info.width, info.height, x1, y1);
  if (x1 < x0) std::swap(x0, x1);
  if (y1 < y0) std::swap(y0, y1);
  for (double y = y0; y < y1 - 1e-9; y += s)
    for (double x = x0; x < x1 - 1e-9; x += s) {
      const Vec2 mid(x + s / 2, y + s / 2);
      double best = 1e18;
      Vec2 point = Vec2::Zero();
      Cell c0, c1;
      info.worldToCell(x + 1e-6, y + 1e-6, c0);
      info.worldToCell(x + s - 1e-6, y + s - 1e-6, c1);
      for (int cy = std::max(0, c0.y); cy <= std::min(info.height - 1, c1.y); ++cy)
        for (int cx = std::max(0, c0.x); cx <= std::min(info.width - 1, c1.x); ++cx) {
          if (!free_r(cx, cy) || edt(cx, cy) < robot_clear + 0.05) continue;
          const Vec2 p = centre(info, Cell{cx, cy});
          const double d = (p - mid).norm();
          if (d < best) best = d, point = p;
        }
      if (best < 1e17) sc.sectors.push_back(Sector{point, x, y, x + s, y + s});
    }
  // Hidden obstacles: in the pair-wide space, a pair's width from walls, targets, goal, starts,
  // sector points and each other.
  std::uniform_real_distribution<double> radius(so.obstacle_radius_min, so.obstacle_radius_max);
  for (int k = 0; k < so.obstacles; ++k) {
    const double R = radius(rng);
    for (int attempt = 0; attempt < 2000; ++attempt) {
      const Vec2 p = draw();
      Cell c;
      info.worldToCell(p.x(), p.y(), c);
      if (edt(c.x, c.y) < R + 2 * pair_clear) continue;
      bool ok = (p - sc.goal).norm() > R + start_reach + 0.5;
      for (const WorldTarget& t : sc.targets)
        ok = ok && (t.position - p).norm() > R + pair_clear + 0.2;
      for (const Sector& q : sc.sectors) ok = ok && (q.point - p).norm() > R + robot_clear + 0.05;
      for (const ObstacleInfo& o : sc.obstacles)
        ok = ok && (o.centre - p).norm() > R + o.radius + 2 * pair_clear;
      if (!ok) continue;
      sc.obstacles.push_back(ObstacleInfo{p, R});
      break;
    }
  }
  return sc;
}

}  // namespace

void ScenarioOptions::validate() const {
  const char* o = "ScenarioOptions";
  if (!(width >= 2.0) || width > 200.0) bad(o, "width", width, "must be in [2, 200] m");
  if (!(height >= 2.0) || height > 200.0) bad(o, "height", height, "must be in [2, 200] m");
  if (!(resolution >= 0.01) || resolution > 0.5)
    bad(o, "resolution", resolution, "must be in [0.01, 0.5] m");
  if (small < 0 || small > 100) bad(o, "small", small, "must be in 0..100");
  if (big < 0 || big > 100) bad(o, "big", big, "must be in 0..100");
  if (obstacles < 0 || obstacles > 200) bad(o, "obstacles", obstacles, "must be in 0..200");
  if (!(obstacle_radius_min > 0.0) || !(obstacle_radius_max >= obstacle_radius_min))
    bad(o, "obstacle_radius_min", obstacle_radius_min, "must be > 0 and <= obstacle_radius_max");
  if (!(sector_size >= 0.2) || sector_size > 20.0)
    bad(o, "sector_size", sector_size, "must be in [0.2, 20] m");
}

void TeamOptions::validate() const {
  const char* o = "TeamOptions";
  nav.validate();
  nego.validate();
  if (robots < 1 || robots > 64) bad(o, "robots", robots, "must be in 1..64");
  if (!(robot_radius > 0.0) || robot_radius > 2.0)
    bad(o, "robot_radius", robot_radius, "must be in (0, 2] m");
  if (!(target_radius > 0.0) || target_radius > robot_radius)
    bad(o, "target_radius", target_radius, "must be in (0, robot_radius]");
  if (!(max_speed > 0.0) || max_speed > 10.0)
    bad(o, "max_speed", max_speed, "must be in (0, 10] m/s");
  if (!(dt > 0.0) || dt > 1.0) bad(o, "dt", dt, "must be in (0, 1] s");
  if (!(sensing_radius > max_speed * dt + robot_radius) || !std::isfinite(sensing_radius))
    bad(o, "sensing_radius", sensing_radius, "must exceed robot_radius + max_speed * dt");
  if (!(goal_radius > 0.0) || !std::isfinite(goal_radius))
    bad(o, "goal_radius", goal_radius, "must be > 0");
  if (!(pickup_distance >= robot_radius + target_radius) || pickup_distance > 2.0)
    bad(o, "pickup_distance", pickup_distance, "must be in [robot_radius + target_radius, 2] m");
  if (!(share_period >= dt) || share_period > 60.0)
    bad(o, "share_period", share_period, "must be in [dt, 60] s");
  if (full_every < 1) bad(o, "full_every", full_every, "must be >= 1");
  if (!(drop >= 0.0) || !(drop < 1.0)) bad(o, "drop", drop, "must be in [0, 1)");
  if (!(delay >= 0.0) || delay > 60.0) bad(o, "delay", delay, "must be in [0, 60] s");
  if (!(lost_after > share_period) || !std::isfinite(lost_after))
    bad(o, "lost_after", lost_after, "must exceed share_period");
  if (!(replan_period >= dt) || !std::isfinite(replan_period))
    bad(o, "replan_period", replan_period, "must be >= dt");
  if (!(time_limit > 0.0) || time_limit > 1e6)
    bad(o, "time_limit", time_limit, "must be in (0, 1e6] s");
  for (const auto& f : faults) {
    if (f.first < 0 || f.first >= robots)
      bad(o, "faults", f.first, "robot index must be in 0..robots-1");
    if (!(f.second >= 0.0) || !std::isfinite(f.second))
      bad(o, "faults", f.second, "time must be >= 0");
  }
}

TeamScenario openField(const ScenarioOptions& so, const TeamOptions& to) {
  so.validate();
  to.validate();
  TeamScenario sc;
  sc.name = "field_" + showNumber(so.width, 4) + "x" + showNumber(so.height, 4);
  GridInfo info;
  info.resolution = so.resolution;
  info.width = static_cast<int>(std::lround(so.width / so.resolution)) + 2;
  info.height = static_cast<int>(std::lround(so.height / so.resolution)) + 2;
  info.origin = Pose2D{-so.resolution, -so.resolution, 0.0};
  sc.map = OccupancyGrid(info, occupancy::kFree);
  for (int x = 0; x < info.width; ++x)
    sc.map(x, 0) = sc.map(x, info.height - 1) = occupancy::kOccupied;
  for (int y = 0; y < info.height; ++y)
    sc.map(0, y) = sc.map(info.width - 1, y) = occupancy::kOccupied;
  const Vec2 goal(std::min(1.0, so.width / 4), std::min(1.0, so.height / 4));
  return populate(std::move(sc), so, to, &goal);
}

TeamScenario onMap(OccupancyGrid map, const std::string& name, const ScenarioOptions& so,
                   const TeamOptions& to, const Vec2* goal) {
  so.validate();
  to.validate();
  if (map.info().empty()) throw InputError(name, "map", "the map is empty");
  TeamScenario sc;
  sc.name = name;
  sc.map = std::move(map);
  return populate(std::move(sc), so, to, goal);
}

}  // namespace team
}  // namespace harmonic_nav
