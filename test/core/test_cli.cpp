// harmonic_nav_plan as a user runs it: exit codes, messages, --info figures, JSON statuses.
// The binary: $HARMONIC_NAV_CLI when set, else the one built beside this test.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "cli_run.hpp"

namespace {

using harmonic_nav_test::CliRun;  // cli_run.hpp
using harmonic_nav_test::runCli;
using harmonic_nav_test::slurp;

const std::string kSrc = HARMONIC_NAV_SOURCE_DIR;
const std::string kArena = kSrc + "/maps/lse_arena/lse_arena.yaml";
const std::string kWillow = kSrc + "/maps/willow_full/willow-full-0.05.yaml";
const std::string kDen = kSrc + "/test/data/movingai/den520d.map";

class Cli : public ::testing::Test {};

TEST_F(Cli, NoArgumentsIsAUsageError) {
  const CliRun r = runCli("");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--map FILE is required"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("usage:"), std::string::npos) << r.err;
}

TEST_F(Cli, UnknownOptionIsNamed) {
  const CliRun r = runCli("--map " + kArena + " --frobnicate 3");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unknown option --frobnicate"), std::string::npos) << r.err;
}

TEST_F(Cli, BadNumbersAreUsageErrors) {
  CliRun r = runCli("--map " + kArena + " --start 1,abc --goal 1,1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--start"), std::string::npos) << r.err;
  r = runCli("--map " + kArena + " --start 1,1 --goal 2,2 --robot-radius -0.5");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("robot_radius"), std::string::npos) << r.err;
  r = runCli("--map " + kArena + " --start 1,1,0,4 --goal 2,2");
  EXPECT_EQ(r.code, 2);
  r = runCli("--map " + kArena + " --start 1,1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--goal"), std::string::npos) << r.err;
}

TEST_F(Cli, MissingMapFileIsNamed) {
  const CliRun r = runCli("--map /nonexistent/where.yaml --info");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("/nonexistent/where.yaml"), std::string::npos) << r.err;
}

// Counts computed independently from the PGM bytes with map_server's formula
// p = (255 - v) / 255, free p < 0.196, occupied p > 0.65 (numpy, see docs/maps.md):
//   lse_arena 80 x 60: 4455 free, 345 occupied, 0 unknown
//   willow-full-0.05 1165 x 945: 549308 free, 13459 occupied, 538158 unknown
TEST_F(Cli, InfoOfRosMapsMatchesMapServerFormula) {
  CliRun r = runCli("--map " + kArena + " --info");
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["width"], 80);
  EXPECT_EQ(j["height"], 60);
  EXPECT_DOUBLE_EQ(j["resolution"].get<double>(), 0.05);
  EXPECT_EQ(j["origin"], nlohmann::json::array({0.0, 0.0, 0.0}));
  EXPECT_EQ(j["free"], 4455);
  EXPECT_EQ(j["occupied"], 345);
  EXPECT_EQ(j["unknown"], 0);

  r = runCli("--map " + kWillow + " --info");
  ASSERT_EQ(r.code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["width"], 1165);
  EXPECT_EQ(j["height"], 945);
  EXPECT_EQ(j["free"], 549308);
  EXPECT_EQ(j["occupied"], 13459);
  EXPECT_EQ(j["unknown"], 538158);
}

// den520d: 256 wide x 257 high, 28,178 passable (shared/maps/SOURCES.md).
TEST_F(Cli, InfoOfMovingAiMap) {
  const CliRun r = runCli("--map " + kDen + " --info");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["width"], 256);
  EXPECT_EQ(j["height"], 257);
  EXPECT_EQ(j["free"], 28178);
  EXPECT_EQ(j["occupied"], 256 * 257 - 28178);
  EXPECT_EQ(j["unknown"], 0);
  EXPECT_EQ(j["format"], "movingai");
}

TEST_F(Cli, StartOutsideTheMapIsInvalidStart) {
  const CliRun r = runCli("--map " + kArena + " --start 9,1 --goal 1,1 --json -");
  EXPECT_EQ(r.code, 3) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "invalid_start");
  EXPECT_NE(j["reason"].get<std::string>().find("outside the map"), std::string::npos) << j.dump();
}

TEST_F(Cli, GoalInAWallIsInvalidGoal) {
  // Cell (0, 0) of the arena is its outer wall (a black border).
  const CliRun r = runCli("--map " + kArena + " --cells --start 29,18 --goal 0,0 --json -");
  EXPECT_EQ(r.code, 3) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "invalid_goal");
  EXPECT_NE(j["reason"].get<std::string>().find("obstacle"), std::string::npos) << j.dump();
}

TEST_F(Cli, GoalInInflatedSpaceIsInvalidGoalWithClearance) {
  // Cell (2, 10) is free in the map but 0.1 m or less from the wall: inside a 0.2 m robot's
  // grown obstacles.
  const CliRun r = runCli("--map " + kArena + " --cells --start 29,18 --goal 2,10 --json -");
  EXPECT_EQ(r.code, 3) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "invalid_goal");
  EXPECT_NE(j["reason"].get<std::string>().find("clearance"), std::string::npos) << j.dump();
}

// The cocktail-party approach (seed 000) on the arena's open room: arriving heading east
// (yaw 0) from a start east of the goal means looping round it. Plain descent arrives
// heading west (error near 180 degrees); with --approach the error is within 10 degrees.
TEST_F(Cli, ApproachStrategyReachesTheGoalHeading) {
  const std::string base =
      "--map " + kArena + " --cells --start 70,10 --goal 29,18,0 --planner harmonic";
  CliRun r = runCli(base + " --law steepest --json -");
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  const double plain = j["final_heading_error_deg"].get<double>();
  EXPECT_GT(std::abs(plain), 90.0) << j.dump();
  r = runCli(base + " --approach --turning-radius 0.2 --json -");
  ASSERT_EQ(r.code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "found");
  EXPECT_LT(std::abs(j["final_heading_error_deg"].get<double>()), 10.0) << j.dump();
  EXPECT_GT(j["path_length_m"].get<double>(), 0.0);
  // --approach without a goal yaw is a usage error.
  r = runCli("--map " + kArena +
             " --cells --start 70,10 --goal 29,18 --planner harmonic --approach");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("goal's yaw"), std::string::npos) << r.err;
}

// The task command (seed 000: verb, destination, direction, speed) in place of --goal: the same
// approach as above when it names a direction, a bias for LEFT/RIGHT, bad tokens named.
TEST_F(Cli, TaskCommandSetsGoalApproachAndBias) {
  // Cell (29, 18) of lse_arena is (1.475, 0.925) m; the start is cell (70, 10).
  const std::string base =
      "--map " + kArena + " --start 3.525,0.525 --turning-radius 0.2 --json - --task ";
  CliRun r = runCli(base + "'goto 1.475,0.925 E slow'");
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["planner"], "harmonic");  // the default with a task
  EXPECT_EQ(j["status"], "found");
  EXPECT_EQ(j["task"]["direction"], "E");
  EXPECT_TRUE(j["task"]["has_approach"].get<bool>());
  EXPECT_DOUBLE_EQ(j["task"]["speed_mps"].get<double>(), 0.2);
  EXPECT_NEAR(j["goal"][0].get<double>(), 1.475, 1e-9);
  EXPECT_NEAR(j["approach_heading_deg"].get<double>(), 0.0, 1e-9);
  EXPECT_LT(std::abs(j["final_heading_error_deg"].get<double>()), 10.0) << j.dump();
  // A destination yaw in degrees is the same approach heading.
  r = runCli(base + "'goto 1.475,0.925,0'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_LT(std::abs(nlohmann::json::parse(r.out)["final_heading_error_deg"].get<double>()), 10.0);
  // LEFT: a bias inside the descending cone, no approach heading.
  r = runCli(base + "'goto 1.475,0.925 left'");
  ASSERT_EQ(r.code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["bias"], "LEFT");
  EXPECT_FALSE(j["task"]["has_approach"].get<bool>());
  // Errors: the bad token named; a yaw that disagrees with the direction; --goal as well.
  r = runCli(base + "'goto 1.475,0.925 NNE'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("token 3 'NNE'"), std::string::npos) << r.err;
  r = runCli(base + "'goto 1.475,0.925,90 W'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("disagrees"), std::string::npos) << r.err;
  r = runCli(base + "'goto 1.475,0.925' --goal 1,1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("exclude"), std::string::npos) << r.err;
  r = runCli(base + "'goto 1.475,0.925 E' --planner dijkstra");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--planner harmonic"), std::string::npos) << r.err;
}

TEST_F(Cli, PictureIsAPng) {
  const std::string png = ::testing::TempDir() + "hn_cli_map.png";
  std::remove(png.c_str());
  const CliRun r = runCli("--map " + kArena + " --out " + png);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string bytes = slurp(png);
  ASSERT_GT(bytes.size(), 8u);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
}

}  // namespace

// --time-budget-ms 0: the initial field alone, not refined; the fast field carries the descent
// certificate by construction, so the follower reaches the goal on it. Without the option the
// same query is refined (iterations > 0) to the sound stop rule.
TEST_F(Cli, TimeBudgetZeroGivesTheFastFieldAlone) {
  const std::string q =
      "--map " + kArena + " --start 0.5,0.5 --goal 3.5,2.5 --planner harmonic --json -";
  const CliRun fast = runCli(q + " --guess fast_distance --time-budget-ms 0");
  ASSERT_EQ(fast.code, 0) << fast.err;
  const auto jf = nlohmann::json::parse(fast.out);
  EXPECT_EQ(jf["iterations"], 0);
  EXPECT_EQ(jf["refined"], false);
  EXPECT_EQ(jf["descent_certified"], true);
  EXPECT_EQ(jf["status"], "found");
  EXPECT_TRUE(jf["residual"].is_null());  // not computed for the guess alone
  const CliRun full = runCli(q + " --guess fast_distance");
  ASSERT_EQ(full.code, 0) << full.err;
  const auto jr = nlohmann::json::parse(full.out);
  EXPECT_GT(jr["iterations"].get<int>(), 0);
  EXPECT_EQ(jr["refined"], true);
  EXPECT_EQ(jr["solver_status"], "converged");
}

// --planner astar --weight W: weighted A* on Willow (within W of the Dijkstra optimum, fewer
// expansions), the MovingAI mode's bound check, and bad values.
TEST(CliWeightedAStar, BoundOnWillowAndMovingAiAndBadValues) {
  const std::string q =
      "--map " + kWillow + " --cells --start 39,225 --goal 1116,215 --json - --planner ";
  const CliRun d = runCli(q + "dijkstra");
  const CliRun w = runCli(q + "astar --weight 1.5");
  ASSERT_EQ(d.code, 0) << d.err;
  ASSERT_EQ(w.code, 0) << w.err;
  const double opt = d.json()["length_m"], len = w.json()["length_m"];
  EXPECT_GE(len, opt - 1e-9);
  EXPECT_LE(len, 1.5 * opt + 1e-9);
  EXPECT_LT(w.json()["expansions"].get<double>(), d.json()["expansions"].get<double>());
  EXPECT_NE(w.json()["summary"].get<std::string>().find("weighted A*"), std::string::npos);
  const CliRun m =
      runCli("--movingai " + kDen + " --scen " + kDen + ".scen --planner astar --weight 1.5");
  EXPECT_EQ(m.code, 0) << m.out << m.err;
  EXPECT_NE(m.out.find("888 passed, 0 failed"), std::string::npos) << m.out;
  EXPECT_NE(m.out.find("longer than optimal"), std::string::npos) << m.out;
  const CliRun bad = runCli(q + "astar --weight 0.5");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--weight must be finite and >= 1 (got 0.5)"), std::string::npos)
      << bad.err;
  const CliRun wrong =
      runCli("--movingai " + kDen + " --scen " + kDen + ".scen --planner dijkstra --weight 2");
  EXPECT_EQ(wrong.code, 2);
  EXPECT_NE(wrong.err.find("--weight 2 needs --planner astar"), std::string::npos) << wrong.err;
}
