// harmonic_nav_dynamic --robot firebird: the Fire Bird V closed loop (core/sim/firebird_sim.hpp)
// on the tool's map, start and goal. The global path is the tool's distance transform over
// the cells where a disc of the body radius + 0.05 m fits; the moving obstacles are discs of
// --obstacle-size moving at --obstacle-speed (sim::ObstacleLayer: billiard bounces off walls,
// they wait for the robot and turn away after 2 s), placed near the static path as the grid
// mode places its obstacles.
#pragma once

#include <nlohmann/json.hpp>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "harmonic_nav/core/map_io.hpp"
#include "harmonic_nav/core/render.hpp"
#include "harmonic_nav/core/sim/firebird_sim.hpp"

namespace hn_dynamic_tool {

namespace hn = harmonic_nav;

/// The body clearance added to the radius for the global path's free cells [m].
constexpr double kFireBirdPathClearance = 0.05;

struct FireBirdModeInput {
  const hn::OccupancyGrid* map = nullptr;
  hn::Grid<double> goal_distance;  ///< the DT, in cells
  std::vector<hn::Cell> path;      ///< the static steepest-descent path, start first
  int obstacles = 3;
  double obstacle_radius = 0.1;  ///< [m]
  double obstacle_speed = 0.1;   ///< [m/s]
  unsigned seed = 1;
  double max_time = 300.0;  ///< [s]
  std::string out;          ///< PNG prefix, or empty
  bool ir_rules = true;     ///< false: the DT path alone (a bump still turns)
};

/// Runs it; fills `j` and returns the exit code (0 reached with no bump, 3 otherwise).
inline int runFireBirdMode(const FireBirdModeInput& in, nlohmann::json& j) {
  const hn::OccupancyGrid& map = *in.map;
  const hn::GridInfo& info = map.info();
  const hn::Pose2D goal = info.cellCentre(in.path.back());
  hn::Pose2D start = info.cellCentre(in.path.front());
  if (in.path.size() > 1) {
    const hn::Pose2D n = info.cellCentre(in.path[std::min<std::size_t>(in.path.size() - 1, 5)]);
    start.yaw = std::atan2(n.y - start.y, n.x - start.x);
  }
  hn::sim::FireBirdOptions robot;
  hn::sim::FireBirdSimOptions so;
  so.seed = in.seed;
  so.max_time = in.max_time;
  so.ir_rules = in.ir_rules;
  const hn::sim::IrFit fit = hn::sim::fitTable1(robot);
  const hn::sim::FireBirdSim sim(map, in.goal_distance, goal, robot, hn::sim::FireBirdThresholds(),
                                 so, &fit.model);
  hn::sim::Footprint body;
  body.radius = robot.radius;
  hn::sim::ObstacleMotionOptions mo;
  mo.robot_gap = 0.02;
  mo.seed = in.seed;
  hn::sim::ObstacleLayer layer(mo);
  layer.setStatic(map);
  std::mt19937 rng(in.seed * 7919u + 17u);
  std::uniform_real_distribution<double> heading(-hn::kPi, hn::kPi);
  int placed = 0;
  for (int tries = 0; placed < in.obstacles && tries < 4000; ++tries) {
    const std::size_t k =
        in.path.size() * 20 / 100 + (in.path.size() * 60 / 100) * (placed + 1) / (in.obstacles + 1);
    const int spread = 2 + tries / 50;
    std::uniform_int_distribution<int> off(-spread, spread);
    const hn::Cell c{in.path[k].x + off(rng), in.path[k].y + off(rng)};
    if (!info.inBounds(c)) continue;
    hn::sim::MovingObstacle o;
    o.id = "obstacle_" + std::to_string(placed);
    o.shape.radius = in.obstacle_radius;
    o.pose = info.cellCentre(c);
    const double h = heading(rng);
    o.velocity = hn::Twist2D{in.obstacle_speed * std::cos(h), in.obstacle_speed * std::sin(h), 0.0};
    hn::sim::CollisionOptions co;
    if (hn::sim::checkCollision(map, o.shape, o.pose, co).collides()) continue;
    if (std::hypot(o.pose.x - start.x, o.pose.y - start.y) <
        in.obstacle_radius + robot.radius + 0.3)
      continue;
    if (std::hypot(o.pose.x - goal.x, o.pose.y - goal.y) <
        in.obstacle_radius + so.goal_radius + 0.1)
      continue;
    bool apart = true;
    for (const auto& e : layer.obstacles())
      if (std::hypot(e.pose.x - o.pose.x, e.pose.y - o.pose.y) < 2.0 * in.obstacle_radius + 0.05)
        apart = false;
    if (apart && layer.add(o, body, start) == hn::sim::ObstacleStatus::kAdded) ++placed;
  }
  const hn::sim::FireBirdRun r = sim.run(start, layer);

  auto finiteOrNull = [](double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
  };
  j["robot"] = "firebird";
  j["ir_rules"] = in.ir_rules;
  j["status"] = hn::sim::toString(r.status);
  j["reached"] = r.status == hn::sim::FireBirdStatus::kReached;
  j["obstacles"] = placed;
  j["obstacles_requested"] = in.obstacles;
  j["obstacle_speed_mps"] = in.obstacle_speed;
  j["time_s"] = r.time_s;
  j["steps"] = r.steps;
  j["bumps"] = r.bumps;
  j["path_length_m"] = r.path_length_m;
  j["static_path_length_m"] = in.goal_distance[in.path.front()] * info.resolution;
  j["goal_error_m"] = r.goal_error_m;
  j["min_obstacle_clearance_m"] = finiteOrNull(r.min_obstacle_clearance_m);
  j["min_wall_clearance_m"] = finiteOrNull(r.min_wall_clearance_m);
  j["speed_up_steps"] = r.speed_up_steps;
  j["bump_turns"] = r.bump_turns;
  nlohmann::json rs, re;
  for (int k = 0; k < hn::sim::kFireBirdRuleCount; ++k) {
    rs[hn::sim::toString(static_cast<hn::sim::FireBirdRule>(k))] = r.rule_steps[k];
    re[hn::sim::toString(static_cast<hn::sim::FireBirdRule>(k))] = r.rule_events[k];
  }
  j["rule_steps"] = rs;
  j["rule_events"] = re;
  j["ir_model"] = {{"exponent", fit.model.exponent},
                   {"base", fit.model.base},
                   {"drop", fit.model.drop},
                   {"d_ref_m", fit.model.d_ref},
                   {"table1_rms_counts", fit.rms_error},
                   {"table1_max_counts", fit.max_error}};
  const hn::sim::FireBirdThresholds th;
  j["thresholds"] = {{"ir1", th.ir1},
                     {"ir3", th.ir3},
                     {"ir5", th.ir5},
                     {"ir7", th.ir7},
                     {"white_line", th.white_line}};
  j["start"] = {{"m", {start.x, start.y, start.yaw}}};
  j["goal"] = {{"m", {goal.x, goal.y}}};
  j["summary"] = r.summary();
  if (!in.out.empty()) {  // the known part of the map (and 10 cells round it)
    int x0 = info.width, y0 = info.height, x1 = -1, y1 = -1;
    for (int y = 0; y < info.height; ++y)
      for (int x = 0; x < info.width; ++x)
        if (map(x, y) >= 0)
          x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
    if (x1 < 0 || info.origin.yaw != 0.0) x0 = y0 = 0, x1 = info.width - 1, y1 = info.height - 1;
    x0 = std::max(0, x0 - 10), y0 = std::max(0, y0 - 10);
    x1 = std::min(info.width - 1, x1 + 10), y1 = std::min(info.height - 1, y1 + 10);
    hn::GridInfo ci = info;
    ci.width = x1 - x0 + 1;
    ci.height = y1 - y0 + 1;
    const hn::Pose2D o = info.cellCentre(hn::Cell{x0, y0});
    ci.origin.x = o.x - 0.5 * info.resolution;  // axis-aligned maps (the tool's maps are)
    ci.origin.y = o.y - 0.5 * info.resolution;
    hn::OccupancyGrid crop(ci, hn::occupancy::kUnknown);
    for (int y = 0; y < ci.height; ++y)
      for (int x = 0; x < ci.width; ++x) crop(x, y) = map(x + x0, y + y0);
    const int scale = hn::render::autoScale(ci, 768);
    hn::RgbImage img = hn::render::drawOccupancy(crop, scale);
    for (int y = 0; y < ci.height; ++y)
      for (int x = 0; x < ci.width; ++x)
        if (sim.floor()(x + x0, y + y0) > 128)
          hn::render::fillCell(img, ci, scale, x, y, {250, 235, 120});
    std::vector<hn::Pose2D> dt;
    for (const hn::Cell& c : in.path) dt.push_back(ci.cellCentre(hn::Cell{c.x - x0, c.y - y0}));
    hn::render::drawPath(img, ci, scale, dt, {170, 200, 170}, 1);
    const hn::render::Colour oc[] = {{230, 80, 40}, {200, 40, 160}, {240, 150, 20}, {150, 60, 200}};
    for (std::size_t i = 0; i < r.obstacle_trails.size(); ++i) {
      hn::render::drawPath(img, ci, scale, r.obstacle_trails[i], oc[i % 4], 1);
      const int px = std::max(2, static_cast<int>(in.obstacle_radius / ci.resolution * scale));
      hn::render::drawMarker(img, ci, scale, r.obstacle_trails[i].back(), oc[i % 4], px);
    }
    hn::render::drawPath(img, ci, scale, r.trail);
    const int rp = std::max(2, static_cast<int>(robot.radius / ci.resolution * scale));
    hn::render::drawMarker(img, ci, scale, r.trail.front(), {20, 170, 40}, rp, true);
    hn::render::drawMarker(img, ci, scale, r.trail.back(), {20, 60, 230}, rp, true);
    hn::render::drawMarker(img, ci, scale, goal, {220, 30, 30}, std::max(2, scale));
    const std::string png = in.out + ".png";
    hn::writePng(img, png);
    j["picture"] = png;
  }
  return r.status == hn::sim::FireBirdStatus::kReached && r.bumps == 0 ? 0 : 3;
}

}  // namespace hn_dynamic_tool
