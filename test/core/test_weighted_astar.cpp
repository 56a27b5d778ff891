// Weighted A* (GridSearchOptions::weight) against the MovingAI benchmarks' optimal lengths:
// at W = 1.5 every scenario of 32room_000, Boston_0_512 and den520d in test/data/movingai (the
// repository's copies of the shared MovingAI maps) is found, the path is valid and its
// exact octile length is at most 1.5 times the file's optimum (planning::withinBound). The
// maze's 9,730 scenarios take about a minute (the heuristic prunes nothing there): a seeded
// sample of 100 here, all of them in the CLI (harmonic_nav_plan --movingai ... --planner astar
// --weight 1.5; docs/global_planning.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "harmonic_nav/core/movingai.hpp"
#include "harmonic_nav/core/planning/dijkstra.hpp"
#include "harmonic_nav/core/planning/movingai_check.hpp"

using namespace harmonic_nav;
using namespace harmonic_nav::planning;

namespace {

constexpr double kWeight = 1.5;

struct Tally {
  std::size_t scenarios = 0, longer = 0;
  double worst = 1.0;
};

// Runs all scenarios of map `dir/name` (sample_size > 0: a seeded sample of that many).
Tally checkMap(const std::string& dir, const std::string& name, std::size_t sample_size) {
  Tally t;
  const MovingAiMap map = loadMovingAiMap(dir + "/" + name);
  const ScenarioFile scen = loadScenarios(dir + "/" + name + ".scen", &map);
  const Grid<std::uint8_t> mask = maskFromOccupancy(map.grid);
  GridSearch gs(mask);
  GridSearchOptions o;
  o.weight = kWeight;
  std::vector<std::size_t> idx(scen.scenarios.size());
  std::iota(idx.begin(), idx.end(), 0);
  if (sample_size > 0 && sample_size < idx.size()) {
    std::mt19937 rng(15);
    std::shuffle(idx.begin(), idx.end(), rng);
    idx.resize(sample_size);
  }
  for (std::size_t i : idx) {
    const Scenario& s = scen.scenarios[i];
    const GridPlan p = gs.astar(s.startCell(), s.goalCell(), o);
    EXPECT_TRUE(p.found()) << name << " line " << s.line << ": " << p.summary;
    if (!p.found()) continue;
    EXPECT_EQ(checkPath(mask, p.cells, Connectivity::kEight), "") << name << " line " << s.line;
    const double len = pathLength(p.cells);
    EXPECT_TRUE(withinBound(s, len, kWeight)) << name << " line " << s.line << ": length " << len
                                              << " > " << kWeight << " x " << s.optimal_length;
    EXPECT_LE(len, p.cost + 1e-9) << name << " line " << s.line;
    ++t.scenarios;
    if (!s.lengthMatches(len)) ++t.longer;
    if (s.optimal_length > 0.0) t.worst = std::max(t.worst, len / s.optimal_length);
  }
  return t;
}

class WeightedAStar : public ::testing::TestWithParam<const char*> {};

TEST_P(WeightedAStar, EveryScenarioWithinWeightOfOptimal) {
  const std::string name = GetParam();
  const bool maze = name.rfind("maze", 0) == 0;
  const Tally t = checkMap(std::string(HARMONIC_NAV_TEST_DATA) + "/movingai", name, maze ? 100 : 0);
  EXPECT_GT(t.longer, 0u) << name
                          << ": the weight never lengthened a path, the bound is not exercised";
  EXPECT_LE(t.worst, kWeight);
  std::printf(
      "%s: %zu scenarios at W = %.2f, %zu longer than optimal, largest length / optimal %.4f\n",
      name.c_str(), t.scenarios, kWeight, t.longer, t.worst);
}

INSTANTIATE_TEST_SUITE_P(Maps, WeightedAStar,
                         ::testing::Values("32room_000.map", "Boston_0_512.map", "den520d.map",
                                           "maze512-4-0.map"));

}  // namespace
