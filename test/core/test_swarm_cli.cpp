// The tool harmonic_nav_swarm, as a user runs it: usage errors exit 2 naming the option, a run
// prints the JSON keys of docs/swarm.md and writes the picture. Found beside harmonic_nav_plan
// ($HARMONIC_NAV_CLI, or the path CMake gives); skipped when it has not been built.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace {

std::string toolPath() {
  const char* env = std::getenv("HARMONIC_NAV_CLI");
#ifdef HARMONIC_NAV_CLI_PATH
  std::string cli = env ? env : HARMONIC_NAV_CLI_PATH;
#else
  std::string cli = env ? env : "";
#endif
  const auto slash = cli.rfind('/');
  return slash == std::string::npos ? std::string() : cli.substr(0, slash) + "/harmonic_nav_swarm";
}

std::string slurp(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

int runTool(const std::string& args, std::string& out, std::string& err) {
  const std::string base = ::testing::TempDir() + "hn_swarm_" + std::to_string(::getpid()) + "_" +
                           ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const int status =
      std::system((toolPath() + " " + args + " >" + base + ".out 2>" + base + ".err").c_str());
  out = slurp(base + ".out");
  err = slurp(base + ".err");
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

bool built() {
  return !toolPath().empty() && ::access(toolPath().c_str(), X_OK) == 0;
}

}  // namespace

TEST(SwarmTool, UsageErrorsExitTwoNamingTheOption) {
  if (!built()) GTEST_SKIP() << "harmonic_nav_swarm not built (looked for '" << toolPath() << "')";
  std::string out, err;
  EXPECT_EQ(runTool("", out, err), 2);
  EXPECT_NE(err.find("exactly one of --scenario and --map"), std::string::npos) << err;
  EXPECT_EQ(runTool("--scenario fig12 --json -", out, err), 2);
  EXPECT_NE(err.find("--scenario: expected fig11 or fig13 (got 'fig12')"), std::string::npos)
      << err;
  EXPECT_EQ(runTool("--scenario fig11 --partition maybe", out, err), 2);
  EXPECT_NE(err.find("--partition: expected on or off (got 'maybe')"), std::string::npos) << err;
  EXPECT_EQ(runTool("--scenario fig11 --robots many", out, err), 2);
  EXPECT_NE(err.find("--robots"), std::string::npos) << err;
  EXPECT_EQ(runTool("--scenario fig11 --spacing -1", out, err), 2);
  EXPECT_NE(err.find("--spacing"), std::string::npos) << err;
  EXPECT_EQ(runTool("--scenario fig11 --frobnicate 1", out, err), 2);
  EXPECT_NE(err.find("unknown option --frobnicate"), std::string::npos) << err;
  const std::string map = std::string(HARMONIC_NAV_SOURCE_DIR) + "/maps/turtlebot3_world/map.yaml";
  EXPECT_EQ(runTool("--map " + map + " --start 0,0", out, err), 2);
  EXPECT_NE(err.find("--map needs --start X,Y and --goal X,Y"), std::string::npos) << err;
  EXPECT_EQ(runTool("--map /nonexistent/map.yaml --start 0,0 --goal 1,1", out, err), 1);
}

TEST(SwarmTool, RunPrintsTheJsonKeysAndWritesThePicture) {
  if (!built()) GTEST_SKIP() << "harmonic_nav_swarm not built (looked for '" << toolPath() << "')";
  const std::string png = ::testing::TempDir() + "hn_swarm_" + std::to_string(::getpid()) + ".png";
  std::string out, err;
  const int code = runTool(
      "--scenario fig11 --robots 6 --seed 2 --time-limit 15 --out " + png + " --json -", out, err);
  EXPECT_TRUE(code == 0 || code == 3) << code << err;
  const nlohmann::json j = nlohmann::json::parse(out);
  for (const char* key : {"robots", "reached", "trapped", "collisions", "min_separation_m",
                          "spacing_error_m", "groups_max", "time_s", "status"})
    EXPECT_TRUE(j.contains(key)) << key << " missing in " << j.dump();
  EXPECT_EQ(j["robots"].get<int>(), 6);
  EXPECT_EQ(j["collisions"].get<int>(), 0);
  EXPECT_EQ(code == 0, j["status"].get<std::string>() == "reached");
  EXPECT_LE(j["time_s"].get<double>(), 15.0 + 1e-9);
  const std::string bytes = slurp(png);
  ASSERT_GT(bytes.size(), 8u);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
  std::remove(png.c_str());
}

TEST(SwarmTool, RunsOnAMapServerMap) {
  if (!built()) GTEST_SKIP() << "harmonic_nav_swarm not built (looked for '" << toolPath() << "')";
  const std::string map = std::string(HARMONIC_NAV_SOURCE_DIR) + "/maps/turtlebot3_world/map.yaml";
  std::string out, err;
  const int code = runTool("--map " + map +
                               " --start -1.5,0 --goal 1.5,0 --robots 3 --spacing 0.4 "
                               "--time-limit 10 --json -",
                           out, err);
  ASSERT_TRUE(code == 0 || code == 3) << code << err << out;
  const nlohmann::json j = nlohmann::json::parse(out);
  EXPECT_EQ(j["robots"].get<int>(), 3);
  EXPECT_EQ(j["collisions"].get<int>(), 0) << j.dump();
}
