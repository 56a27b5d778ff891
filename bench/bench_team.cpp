// bench_team: the figures of docs/team.md. Seed 002's team (core/team/) over seeded scenarios:
// completion of the 20-seed sweep at Q = 4 on the open field and on a real map, modified Newton
// against steepest descent (completion time, control steps, sum of heading changes), completion
// with channel drop rates 0 / 0.2 / 0.5 and with one robot failing, and the simulator's cost for
// Q = 2 ... 32.
//
//   bench_team [--seeds K] [--scale-seeds K] [--skip-scale | --scale-only]
//
// Prints markdown tables; never fails.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "harmonic_nav/core/map_io.hpp"
#include "harmonic_nav/core/team/simulator.hpp"

#include "stats.hpp"

namespace tt = harmonic_nav::team;

namespace {

using harmonic_nav_bench::Stat;

struct Row {
  int runs = 0, completed = 0, collisions = 0;
  Stat time, steps, heading, wall_per_sim_s, min_sep;
};

using MakeScenario = std::function<tt::TeamScenario(std::uint32_t seed, const tt::TeamOptions&)>;

Row sweep(const MakeScenario& make, tt::TeamOptions to, int seeds) {
  Row row;
  to.record = false;
  for (int s = 1; s <= seeds; ++s) {
    to.seed = static_cast<std::uint32_t>(s);
    const tt::TeamScenario sc = make(to.seed, to);
    const tt::TeamResult r = tt::runTeam(sc, to);
    ++row.runs;
    const bool ok = r.status == tt::TeamStatus::kCompleted;
    row.completed += ok;
    row.collisions += r.collisions_robot_robot + r.collisions_obstacle;
    row.min_sep.v.push_back(r.min_separation);
    row.wall_per_sim_s.v.push_back(1000.0 * r.wall_seconds / std::max(r.time, 1e-9));
    if (!ok) continue;  // time, steps and turning of the completed runs
    row.time.v.push_back(r.time);
    row.steps.v.push_back(r.steps);
    row.heading.v.push_back(r.heading_change_sum);
  }
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  int seeds = 20, scale_seeds = 3;
  bool scale = true, tables = true;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--seeds") && i + 1 < argc)
      seeds = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--scale-seeds") && i + 1 < argc)
      scale_seeds = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--skip-scale"))
      scale = false;
    else if (!std::strcmp(argv[i], "--scale-only"))
      tables = false;
  }
  seeds = std::max(1, seeds);
  const tt::ScenarioOptions so;  // 10 x 10 m, 3 small, 1 big, 4 obstacles, 1 m sectors
  const MakeScenario field = [&](std::uint32_t seed, const tt::TeamOptions& to) {
    tt::ScenarioOptions o = so;
    o.seed = seed;
    return tt::openField(o, to);
  };
  const std::string map_path =
      std::string(HARMONIC_NAV_SOURCE_DIR) + "/maps/turtlebot3_world/map.yaml";
  const harmonic_nav::OccupancyGrid map = harmonic_nav::loadMap(map_path).grid;
  const MakeScenario real = [&](std::uint32_t seed, const tt::TeamOptions& to) {
    tt::ScenarioOptions o = so;
    o.seed = seed;
    return tt::onMap(map, "turtlebot3_world", o, to);
  };
  const tt::TeamOptions base;
  std::printf("# bench_team: %d seeds, Q = %d, %d small + %d big targets, %d obstacles asked\n\n",
              seeds, base.robots, so.small, so.big, so.obstacles);
  if (tables) {
    std::printf("## Newton against steepest descent (completed runs: median (min-max))\n\n");
    std::printf(
        "| world | law, field model | completed | collisions | time [s] | control steps | heading "
        "changes [rad] |\n");
    std::printf("|---|---|---|---|---|---|---|\n");
    for (int w = 0; w < 2; ++w)
      for (int k = 0; k < 4; ++k) {
        tt::TeamOptions to = base;
        to.nav.law = k % 2 == 0 ? tt::Law::kNewton : tt::Law::kSteepest;
        to.nav.field_model = k < 2 ? tt::FieldModel::kGaussian : tt::FieldModel::kHarmonic;
        const Row r = sweep(w == 0 ? field : real, to, seeds);
        std::printf("| %s | %s, %s | %d/%d | %d | %s | %s | %s |\n",
                    w == 0 ? "field 10x10" : "turtlebot3_world", tt::toString(to.nav.law),
                    tt::toString(to.nav.field_model), r.completed, r.runs, r.collisions,
                    r.time.show().c_str(), r.steps.show(0).c_str(), r.heading.show(0).c_str());
        std::fflush(stdout);
      }
    std::printf("\n## Lossy channel and a failing robot (Newton)\n\n");
    std::printf(
        "| world | channel / fault | completed | collisions | time [s] |\n|---|---|---|---|---|\n");
    struct Case {
      const char* name;
      double drop, delay;
      bool fail;
    };
    const Case cases[] = {{"drop 0", 0.0, 0.0, false},
                          {"drop 0.2", 0.2, 0.0, false},
                          {"drop 0.5", 0.5, 0.0, false},
                          {"drop 0.2, delay 200 ms", 0.2, 0.2, false},
                          {"robot 0 stops at 30 s", 0.0, 0.0, true},
                          {"robot 0 stops at 30 s, drop 0.2", 0.2, 0.0, true}};
    for (int w = 0; w < 2; ++w)
      for (const Case& c : cases) {
        tt::TeamOptions to = base;
        to.drop = c.drop;
        to.delay = c.delay;
        if (c.fail) to.faults = {{0, 30.0}};
        const Row r = sweep(w == 0 ? field : real, to, seeds);
        std::printf("| %s | %s | %d/%d | %d | %s |\n", w == 0 ? "field 10x10" : "turtlebot3_world",
                    c.name, r.completed, r.runs, r.collisions, r.time.show().c_str());
        std::fflush(stdout);
      }
  }
  if (!scale) return 0;
  std::printf(
      "\n## Scale (open field 16x16, 6 small + 2 big targets, 6 obstacles; %d seeds; "
      "time limit 3000 s)\n\n",
      scale_seeds);
  std::printf(
      "| Q | completed | collisions | time [s] | wall per simulated s [ms] "
      "|\n|---|---|---|---|---|\n");
  for (int q : {2, 4, 8, 16, 32}) {
    tt::TeamOptions to = base;
    to.robots = q;
    to.time_limit = 3000.0;  // two robots need more than the default on 16 x 16 m
    const MakeScenario big_field = [&](std::uint32_t seed, const tt::TeamOptions& o) {
      tt::ScenarioOptions s = so;
      s.width = s.height = 16.0;
      s.small = 6;
      s.big = 2;
      s.obstacles = 6;
      s.seed = seed;
      return tt::openField(s, o);
    };
    const Row r = sweep(big_field, to, scale_seeds);
    std::printf("| %d | %d/%d | %d | %s | %s |\n", q, r.completed, r.runs, r.collisions,
                r.time.show().c_str(), r.wall_per_sim_s.show(2).c_str());
    std::fflush(stdout);
  }
  return 0;
}
