// Dijkstra and A* against the MovingAI benchmarks' optimal lengths (octile, no corner
// cutting): a seeded sample of 500 scenarios of each of the 4 maps in test/data/movingai (all
// of them run in the CLI: harmonic_nav_plan --movingai MAP --scen SCEN). The lengths are real
// data nobody here computed; Scenario::lengthMatches applies the file's own precision.
// A smaller sample checks that the distance transform gives the same lengths.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "harmonic_nav/core/movingai.hpp"
#include "harmonic_nav/core/planning/dijkstra.hpp"
#include "harmonic_nav/core/planning/distance_transform.hpp"
#include "harmonic_nav/core/planning/movingai_check.hpp"

using namespace harmonic_nav;
using namespace harmonic_nav::planning;

namespace {

const char* const kMaps[] = {"32room_000.map", "Boston_0_512.map", "den520d.map",
                             "maze512-4-0.map"};

std::string dataPath(const std::string& name) {
  return std::string(HARMONIC_NAV_TEST_DATA) + "/movingai/" + name;
}

std::vector<std::size_t> sample(std::size_t n, std::size_t k, unsigned seed) {
  std::vector<std::size_t> idx(n);
  std::iota(idx.begin(), idx.end(), 0);
  std::mt19937 rng(seed);
  std::shuffle(idx.begin(), idx.end(), rng);
  idx.resize(std::min(n, k));
  return idx;
}

class MovingAi : public ::testing::TestWithParam<const char*> {};

TEST_P(MovingAi, DijkstraAndAStarOptimalOnSeededSample) {
  const std::string name = GetParam();
  const MovingAiMap map = loadMovingAiMap(dataPath(name));
  const ScenarioFile scen = loadScenarios(dataPath(name + ".scen"), &map);
  ASSERT_GE(scen.scenarios.size(), 500u) << name;
  const Grid<std::uint8_t> mask = maskFromOccupancy(map.grid);
  GridSearch gs(mask);
  int passed = 0, legacy = 0;
  for (std::size_t i : sample(scen.scenarios.size(), 500, 4u)) {
    const Scenario& s = scen.scenarios[i];
    const GridPlan dj = gs.dijkstra(s.startCell(), s.goalCell());
    const GridPlan as = gs.astar(s.startCell(), s.goalCell());
    ASSERT_TRUE(dj.found()) << name << " line " << s.line << ": " << dj.summary;
    ASSERT_TRUE(as.found()) << name << " line " << s.line << ": " << as.summary;
    const ScenarioCheck cd = checkScenario(s, dj.cells), ca = checkScenario(s, as.cells);
    EXPECT_TRUE(cd.pass) << name << " line " << s.line << ": expected " << s.optimal_length
                         << ", Dijkstra " << dj.length;
    EXPECT_TRUE(ca.pass) << name << " line " << s.line << ": expected " << s.optimal_length
                         << ", A* " << as.length;
    // Both optimal: the same exact length, whatever path each took.
    EXPECT_NEAR(dj.length, as.length, 1e-9 * (1.0 + dj.length)) << name << " line " << s.line;
    legacy += cd.legacy;
    EXPECT_EQ(checkPath(mask, dj.cells, Connectivity::kEight), "") << name << " line " << s.line;
    EXPECT_EQ(checkPath(mask, as.cells, Connectivity::kEight), "") << name << " line " << s.line;
    EXPECT_EQ(dj.cells.front(), s.startCell());
    EXPECT_EQ(as.cells.back(), s.goalCell());
    // A* with an admissible heuristic never settles more cells than Dijkstra (both stop at
    // the goal), and usually far fewer.
    EXPECT_LE(as.expansions, dj.expansions + 1) << name << " line " << s.line;
    passed += cd.pass && ca.pass;
  }
  EXPECT_EQ(passed, 500) << name;
  std::printf("%s: %d of 500 sampled scenarios optimal (%d matched only with sqrt 2 = 1.41421)\n",
              name.c_str(), passed, legacy);
}

TEST_P(MovingAi, DistanceTransformGivesDijkstraLengths) {
  // The octile, 8-connected, no-corner-cutting DT from a goal equals Dijkstra's field there:
  // checked on every cell of the map for 2 goals, and against the benchmark for their starts.
  const std::string name = GetParam();
  const MovingAiMap map = loadMovingAiMap(dataPath(name));
  const ScenarioFile scen = loadScenarios(dataPath(name + ".scen"), &map);
  const Grid<std::uint8_t> mask = maskFromOccupancy(map.grid);
  GridSearch gs(mask);
  for (std::size_t i : sample(scen.scenarios.size(), 2, 11u)) {
    const Scenario& s = scen.scenarios[i];
    const DistanceTransform dt = distanceTransform(mask, {s.goalCell()});
    ASSERT_TRUE(dt.converged);
    gs.potential(s.goalCell());
    std::size_t cells = 0;
    for (int y = 0; y < mask.height(); ++y)
      for (int x = 0; x < mask.width(); ++x) {
        const double a = dt.value(x, y), b = gs.distance(Cell{x, y});
        if (b < GridSearch::kInf) {
          ASSERT_NEAR(a, b, 1e-9 * (1.0 + b)) << name << " cell " << x << ", " << y;
          ++cells;
        } else {
          ASSERT_FALSE(a < GridSearch::kInf) << name << " cell " << x << ", " << y;
        }
      }
    EXPECT_GT(cells, 1000u);
    const GridPlan p = descendTransform(dt, mask, s.startCell());
    ASSERT_TRUE(p.found()) << p.summary;
    EXPECT_TRUE(checkScenario(s, p.cells).pass) << name << " line " << s.line << ": expected "
                                           << s.optimal_length << ", DT " << p.length;
    EXPECT_EQ(checkPath(mask, p.cells, Connectivity::kEight), "");
  }
}

// The CLI mode: every scenario of den520d (888) passes and the last line says so; a scenario
// file with one optimal length made wrong fails exactly that one, names it, and exits 1.
std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

int runCli(const std::string& args, std::string& out) {
  const char* env = std::getenv("HARMONIC_NAV_CLI");
  const std::string cli = env ? env : HARMONIC_NAV_CLI_PATH;
  const std::string base = ::testing::TempDir() + "hn_movingai_" +
                           ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const int status = std::system((cli + " " + args + " >" + base + ".out 2>&1").c_str());
  out = slurp(base + ".out");
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string lastLine(const std::string& text) {
  std::string t = text;
  while (!t.empty() && t.back() == '\n') t.pop_back();
  return t.substr(t.rfind('\n') == std::string::npos ? 0 : t.rfind('\n') + 1);
}

TEST(MovingAiCli, AllScenariosOfDen520dPass) {
  std::string out;
  const int code = runCli(
      "--movingai " + dataPath("den520d.map") + " --scen " + dataPath("den520d.map.scen"), out);
  EXPECT_EQ(code, 0) << out;
  EXPECT_EQ(lastLine(out), "888 passed, 0 failed") << out;
  EXPECT_EQ(out.find("FAIL"), std::string::npos) << out;
}

TEST(MovingAiCli, AWrongLengthIsReportedAndFails) {
  std::string text = slurp(dataPath("den520d.map.scen"));
  // Line 3 (the second scenario): "... 100 163 98 165 2.82843" -> 2.9
  const std::string from = "\t100\t163\t98\t165\t2.82843";
  const std::size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, from.size(), "\t100\t163\t98\t165\t2.9");
  const std::string bad = ::testing::TempDir() + "den520d_bad.map.scen";
  std::ofstream(bad) << text;
  for (const char* planner : {"dijkstra", "astar"}) {
    std::string out;
    const int code = runCli(
        "--movingai " + dataPath("den520d.map") + " --scen " + bad + " --planner " + planner, out);
    EXPECT_EQ(code, 1) << out;
    EXPECT_EQ(lastLine(out), "887 passed, 1 failed") << out;
    EXPECT_NE(out.find("FAIL den520d_bad.map.scen line 3: start (100, 163) goal (98, 165): "
                       "expected 2.9, got 2.828427"),
              std::string::npos)
        << out;
  }
  std::string out;
  EXPECT_EQ(
      runCli("--movingai " + dataPath("den520d.map") + " --scen " + bad + " --planner wavefront",
             out),
      2)
      << out;
  EXPECT_EQ(runCli("--movingai " + dataPath("den520d.map"), out), 2) << out;
}

INSTANTIATE_TEST_SUITE_P(AllMaps, MovingAi, ::testing::ValuesIn(kMaps),
                         [](const ::testing::TestParamInfo<const char*>& param) {
                           std::string n = param.param;
                           n = n.substr(0, n.find('.'));
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

}  // namespace
