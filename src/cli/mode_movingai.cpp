// harmonic_nav_plan --movingai MAP --scen SCEN [--planner dijkstra|astar|dt] [--weight W]
//
// Runs every scenario of a MovingAI benchmark on the map (no inflation: the .map's passable
// cells as they are), prints each failure (scenario line, start, goal, expected, got) and ends
// with the line "N passed, N failed"; exit status 0 when all pass, 1 otherwise. A scenario
// passes when the planner finds a path whose length matches the file's optimal length
// (planning/movingai_check.hpp: the file's own precision, and sqrt 2 = 1.41421 for the older
// files). With --planner astar --weight W > 1 (weighted A*) a scenario passes when the path is
// at most W times the optimal length (planning::withinBound); the summary then gives the
// largest ratio found.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>

#include "cli.hpp"
#include "harmonic_nav/core/movingai.hpp"
#include "harmonic_nav/core/planning/dijkstra.hpp"
#include "harmonic_nav/core/planning/distance_transform.hpp"
#include "harmonic_nav/core/planning/movingai_check.hpp"

namespace hn = harmonic_nav;
namespace cli = harmonic_nav::cli;
namespace pl = harmonic_nav::planning;

namespace {

int runMovingAi(const cli::Args& args) {
  const std::string map_path = args.get("movingai");
  if (map_path.empty()) throw cli::UsageError("--movingai needs the .map file");
  if (!args.has("scen")) throw cli::UsageError("--movingai needs --scen FILE (the .map.scen)");
  const std::string planner = args.get("planner", "dijkstra");
  if (planner != "dijkstra" && planner != "astar" && planner != "dt")
    throw cli::UsageError("--movingai runs --planner dijkstra, astar or dt (got '" + planner +
                          "')");
  pl::GridSearchOptions opt;
  opt.weight = args.getDouble("weight", opt.weight);
  if (!(opt.weight >= 1.0) || !std::isfinite(opt.weight))
    throw cli::UsageError("--weight must be finite and >= 1 (got " + hn::showNumber(opt.weight) +
                          ")");
  const bool bounded = opt.weight > 1.0;
  if (bounded && planner != "astar")
    throw cli::UsageError("--weight " + hn::showNumber(opt.weight) +
                          " needs --planner astar (got '" + planner + "')");
  const hn::MovingAiMap map = hn::loadMovingAiMap(map_path);
  const hn::ScenarioFile scen = hn::loadScenarios(args.get("scen"), &map);
  const hn::Grid<std::uint8_t> mask = pl::maskFromOccupancy(map.grid);
  pl::GridSearch gs(mask);
  std::size_t passed = 0, failed = 0, legacy = 0, expansions = 0, suboptimal = 0;
  double worst_ratio = 1.0;
  const auto t0 = std::chrono::steady_clock::now();
  for (const hn::Scenario& s : scen.scenarios) {
    pl::GridPlan p;
    if (planner == "dijkstra") {
      p = gs.dijkstra(s.startCell(), s.goalCell());
    } else if (planner == "astar") {
      p = gs.astar(s.startCell(), s.goalCell(), opt);
    } else {
      p = pl::planDistanceTransform(mask, s.startCell(), s.goalCell());
    }
    expansions += p.expansions;
    pl::ScenarioCheck c = p.found() ? pl::checkScenario(s, p.cells) : pl::ScenarioCheck{};
    if (bounded && p.found() && !c.pass) {
      c.pass = pl::withinBound(s, c.exact, opt.weight);
      suboptimal += c.pass;
      if (c.pass && s.optimal_length > 0.0)
        worst_ratio = std::max(worst_ratio, c.exact / s.optimal_length);
    }
    if (c.pass) {
      ++passed;
      legacy += c.legacy;
      continue;
    }
    ++failed;
    char buf[512];
    std::snprintf(
        buf, sizeof buf, "FAIL %s line %d: start (%d, %d) goal (%d, %d): expected %s%.8g, got %s",
        scen.name.c_str(), s.line, s.start_x, s.start_y, s.goal_x, s.goal_y,
        bounded ? ("<= " + std::to_string(opt.weight) + " x ").c_str() : "", s.optimal_length,
        p.found() ? std::to_string(c.exact).c_str() : pl::toString(p.status));
    std::cout << buf;
    if (!p.found()) std::cout << " (" << p.summary << ")";
    std::cout << "\n";
  }
  const double ms = pl::msSince(t0);
  std::cout << scen.name << ": planner " << planner << ", " << scen.scenarios.size()
            << " scenarios in " << ms / 1000.0 << " s (" << expansions << " expansions); " << legacy
            << " matched only with the older files' sqrt 2 = 1.41421";
  if (bounded)
    std::cout << "; weight " << opt.weight << ": " << suboptimal
              << " longer than optimal, largest length / optimal " << worst_ratio;
  std::cout << "\n";
  std::cout << passed << " passed, " << failed << " failed" << std::endl;
  return failed == 0 ? 0 : 1;
}

cli::ModeRegistrar reg_movingai(
    {"movingai",
     "run every scenario of a MovingAI benchmark: optimal lengths",
     {{"movingai", true, "MovingAI .map file"},
      {"scen", true, "its .map.scen scenario file"},
      {"planner", true, "dijkstra | astar | dt (default dijkstra)"},
      {"weight", true,
       "astar only: weighted A*, pass = length <= W x optimal (default " +
           cli::showDefault(pl::GridSearchOptions{}.weight) + " = optimal)"}},
     runMovingAi});

}  // namespace
