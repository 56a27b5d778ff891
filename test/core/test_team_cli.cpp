// The tool harmonic_nav_team, as a user runs it: usage errors exit 2 naming the option, --help
// shows the defaults of the options structs, a run prints the JSON keys of docs/team.md and
// writes the picture, on the open field and on a map_server map, with a fault and a lossy
// channel. Found beside harmonic_nav_plan ($HARMONIC_NAV_CLI, or the path CMake gives; see
// cli_run.hpp).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <string>

#include "cli_run.hpp"
#include "harmonic_nav/core/team/simulator.hpp"

namespace {

using harmonic_nav_test::slurp;

// harmonic_nav_team with `args` (cli_run.hpp: a tool that is not built fails the test).
int runTool(const std::string& args, std::string& out, std::string& err) {
  const harmonic_nav_test::CliRun r = harmonic_nav_test::runTool("harmonic_nav_team", args);
  out = r.out;
  err = r.err;
  return r.code;
}

}  // namespace

TEST(TeamTool, UsageErrorsExitTwoNamingTheOption) {
  std::string out, err;
  EXPECT_EQ(runTool("", out, err), 2);
  EXPECT_NE(err.find("exactly one of --field and --map"), std::string::npos) << err;
  const struct {
    const char* args;
    const char* message;
  } cases[] = {
      {"--field 10", "--field: expected MxN in metres (got '10')"},
      {"--field 10x1", "--field: expected sides in 2..200 m (got '10x1')"},
      {"--field 10x10 --law newtonian", "--law: expected newton or steepest (got 'newtonian')"},
      {"--field 10x10 --field-model apf",
       "--field-model: expected gaussian or harmonic (got 'apf')"},
      {"--field 10x10 --drop 1", "--drop: expected a share in [0, 1) (got '1')"},
      {"--field 10x10 --robots 0", "--robots: expected an integer in 1..64 (got '0')"},
      {"--field 10x10 --robots 2 --fail 2@10", "--fail: expected an integer in 0..1 (got '2')"},
      {"--field 10x10 --fail 1", "--fail: expected ROBOT@SECONDS (got '1')"},
      {"--field 10x10 --delay-ms -5", "--delay-ms: expected milliseconds in 0..60000 (got '-5')"},
      {"--field 10x10 --goal 1,1", "--goal goes with --map"},
      {"--field 10x10 --frobnicate 1", "unknown option --frobnicate"},
  };
  for (const auto& c : cases) {
    EXPECT_EQ(runTool(c.args, out, err), 2) << c.args;
    EXPECT_NE(err.find(c.message), std::string::npos) << c.args << ": " << err;
  }
  EXPECT_EQ(runTool("--map /nonexistent/map.yaml", out, err), 1);
}

TEST(TeamTool, HelpShowsTheStructsDefaults) {
  std::string out, err;
  ASSERT_EQ(runTool("--help", out, err), 0);
  const harmonic_nav::team::TeamOptions to;
  const harmonic_nav::team::ScenarioOptions so;
  EXPECT_NE(out.find("team size, 1..64 (default " + std::to_string(to.robots) + ")"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("(default " + std::to_string(so.small) + ")"), std::string::npos) << out;
  EXPECT_NE(out.find("steepest (default newton)"), std::string::npos) << out;
}

TEST(TeamTool, RunPrintsTheJsonKeysAndWritesThePicture) {
  const std::string png = ::testing::TempDir() + "hn_team_" + std::to_string(::getpid()) + ".png";
  std::string out, err;
  const int code = runTool(
      "--field 8x8 --robots 4 --small 2 --big 1 --obstacles 3 --seed 4 "
      "--drop 0.2 --delay-ms 100 --fail 3@40 --out " +
          png + " --json -",
      out, err);
  ASSERT_EQ(code, 0) << err << out;
  const nlohmann::json j = nlohmann::json::parse(out);
  for (const char* key : {"completed", "targets_total", "targets_returned", "time_s", "steps",
                          "collisions_robot_robot", "collisions_obstacle", "min_separation_m",
                          "messages_sent", "messages_dropped", "modes", "status"})
    EXPECT_TRUE(j.contains(key)) << key << " missing in " << j.dump();
  EXPECT_TRUE(j["completed"].get<bool>());
  EXPECT_FALSE(j.contains("reason"));
  EXPECT_EQ(j["targets_total"].get<int>(), 3);
  EXPECT_EQ(j["targets_returned"].get<int>(), 3);
  EXPECT_EQ(j["collisions_robot_robot"].get<int>(), 0);
  EXPECT_GT(j["messages_dropped"].get<int>(), 0);
  EXPECT_EQ(j["modes"].size(), 5u);
  EXPECT_EQ(j["faults"][0]["robot"].get<int>(), 3);
  const std::string bytes = slurp(png);
  ASSERT_GT(bytes.size(), 8u);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
  std::remove(png.c_str());
}

TEST(TeamTool, ATimeLimitGivesAReasonAndExitThree) {
  const std::string map = std::string(HARMONIC_NAV_SOURCE_DIR) + "/maps/turtlebot3_world/map.yaml";
  std::string out, err;
  ASSERT_EQ(runTool("--map " + map + " --robots 3 --time-limit 5 --json -", out, err), 3) << err;
  const nlohmann::json j = nlohmann::json::parse(out);
  EXPECT_FALSE(j["completed"].get<bool>());
  EXPECT_EQ(j["status"].get<std::string>(), "incomplete");
  EXPECT_NE(j["reason"].get<std::string>().find("time limit"), std::string::npos) << j.dump();
  EXPECT_LE(j["time_s"].get<double>(), 5.0 + 1e-9);
  EXPECT_EQ(j["robots"].get<int>(), 3);
}
