// harmonic_nav_plan's planners of issue 17 parts 3, 4, 6 as a user runs them: --world ...
// --planner navfunction, --planner apf, and the harmonic planner's --figure/--contours/--starts.
// Also --kernel quadtree (issue 16).
// The binary: $HARMONIC_NAV_CLI when set, else the one built beside this test.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <nlohmann/json.hpp>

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

std::string tmp(const std::string& suffix) {
  return ::testing::TempDir() + "hn_cli_nav_" +
         ::testing::UnitTest::GetInstance()->current_test_info()->name() + suffix;
}

const std::string kSrc = HARMONIC_NAV_SOURCE_DIR;
const std::string kShadow = kSrc + "/maps/sphere_worlds/shadow.yaml";
const std::string kArena = kSrc + "/maps/lse_arena/lse_arena.yaml";
const std::string kFig1 = kSrc + "/maps/seed000_figure1/figure1_64.yaml";

}  // namespace

TEST(CliNavFunction, SearchesKAndReachesTheGoal) {
  const CliRun r =
      runCli("--world " + kShadow + " --planner navfunction --out " + tmp(".png") + " --json -");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = r.json();
  EXPECT_EQ(j["status"], "found");
  EXPECT_EQ(j["k"], 2.0);
  ASSERT_EQ(j["k_trials"].size(), 2u);
  EXPECT_LT(j["k_trials"][0]["reached"].get<int>(), 100);
  EXPECT_EQ(j["k_trials"][1]["reached"].get<int>(), 100);
  // k = 1: one spurious minimum behind the obstacle; k = 2: one saddle, nothing else
  const nlohmann::json c1 = j["k_trials"][0]["critical_points"],
                       c2 = j["k_trials"][1]["critical_points"];
  ASSERT_EQ(c1["spurious_minima"].size(), 1u);
  EXPECT_NEAR(c1["spurious_minima"][0][0].get<double>(), -4.706, 0.01);
  EXPECT_EQ(c2["spurious_minima"].size(), 0u);
  EXPECT_EQ(c2["saddles"], 1);
  EXPECT_EQ(c2["euler_sum"], 0);
  const auto& last = j["path"].back();
  EXPECT_NEAR(last[0].get<double>(), 8.0, 0.02);
  EXPECT_NEAR(last[1].get<double>(), 0.0, 0.02);
  EXPECT_GT(slurp(tmp(".png")).size(), 1000u);
}

TEST(CliNavFunction, TooSmallKIsStuckAndBadOptionsAreNamed) {
  CliRun r = runCli("--world " + kShadow + " --planner navfunction --k 1 --json -");
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.json()["status"], "error");
  EXPECT_NE(r.json()["reason"].get<std::string>().find("stuck"), std::string::npos);
  r = runCli("--world " + kShadow + " --planner navfunction --k 0.5");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--k"), std::string::npos);
  r = runCli("--world random --world-obstacles 500 --goal 0,0");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--world-obstacles"), std::string::npos);
  r = runCli("--map " + kArena + " --planner navfunction --start 1,1 --goal 2,1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--world"), std::string::npos);
  r = runCli("--world " + kShadow +
             " --planner navfunction --goal 3,0 --json -");  // inside the obstacle
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.json()["status"], "invalid_goal");
  r = runCli("--world " + kSrc + "/maps/lse_arena/lse_arena.yaml --planner navfunction");
  EXPECT_EQ(r.code, 1);  // not a sphere world: the file and the key are named
  EXPECT_NE(r.err.find("lse_arena.yaml"), std::string::npos);
}

TEST(CliApf, PlansOnARealMapAndNamesBadOptions) {
  // lse_arena, (0.5, 0.6) -> (0.5, 2.5): plain APF stops at a local minimum (exit 1), GNRON +
  // vortex escapes it and arrives with every point in free C-space.
  const std::string se = " --start 0.5,0.6 --goal 0.5,2.5 --json -";
  CliRun r = runCli("--map " + kArena + " --planner apf" + se);
  EXPECT_EQ(r.code, 1) << r.err;
  nlohmann::json j = r.json();
  EXPECT_EQ(j["status"], "error");
  EXPECT_EQ(j["apf_status"], "stuck");
  EXPECT_GE(j["local_minima"].get<int>(), 1);
  r = runCli("--map " + kArena + " --planner apf --gnron --escape vortex" + se);
  ASSERT_EQ(r.code, 0) << r.err;
  j = r.json();
  EXPECT_EQ(j["status"], "found");
  EXPECT_EQ(j["escape"], "vortex");
  EXPECT_GE(j["escapes"].get<int>(), 1);
  EXPECT_GE(j["clearance_min_m"].get<double>(), 0.2);  // robot radius: every point in free C-space
  const auto& last = j["path"].back();
  EXPECT_LE(std::hypot(last[0].get<double>() - 0.525, last[1].get<double>() - 2.525), 0.1 + 1e-9);
  r = runCli("--map " + kArena + " --planner apf --escape sideways" + se);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("sideways"), std::string::npos);
  r = runCli("--map " + kArena + " --planner apf --rho0 -1" + se);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("rho0"), std::string::npos);
  r = runCli("--map " + kArena + " --planner apf --alpha 3" + se);  // an option of planner pt
  EXPECT_EQ(r.code, 2);
}

TEST(CliHarmonicFigure, ContoursAndStartsOnSeed000sWorld) {
  const CliRun r = runCli("--map " + kFig1 +
                          " --robot-radius 0 --planner harmonic --start 0.55,0.55 --goal 6.15,6.15"
                          " --figure " +
                          tmp(".png") + " --contours 12 --starts 16 --json -");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = r.json();
  EXPECT_EQ(j["figure_contour_levels"].size(), 12u);
  EXPECT_EQ(j["figure_starts_drawn"], 16);
  EXPECT_EQ(j["figure_starts_reached"], 16);  // the harmonic field has no spurious minimum
  EXPECT_GT(slurp(tmp(".png")).size(), 1000u);
  CliRun bad = runCli("--map " + kFig1 +
                      " --robot-radius 0 --planner harmonic --start 0.55,0.55 --goal 6.15,6.15"
                      " --contours 12");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--out"), std::string::npos);
  // On --out: the same contours and starts drawn on the CLI's picture.
  const CliRun out =
      runCli("--map " + kFig1 +
             " --robot-radius 0 --planner harmonic --start 0.55,0.55 --goal 6.15,6.15"
             " --out " +
             tmp("3.png") + " --contours 12 --starts 16 --json -");
  ASSERT_EQ(out.code, 0) << out.err;
  const nlohmann::json jo = out.json();
  EXPECT_EQ(jo["figure_contour_levels"], j["figure_contour_levels"]);
  EXPECT_EQ(jo["figure_starts_reached"], 16);
  EXPECT_EQ(jo["out"], tmp("3.png"));
  EXPECT_FALSE(jo.contains("figure"));
  EXPECT_GT(slurp(tmp("3.png")).size(), 1000u);
  bad = runCli("--map " + kFig1 +
               " --robot-radius 0 --planner harmonic --start 0.55,0.55 --goal 6.15,6.15"
               " --figure " +
               tmp("2.png") + " --starts -3");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--starts"), std::string::npos);
}

// --mg-krylov: the Krylov-accelerated multigrid from the CLI converges by the sound rule on
// lse_arena in fewer cycles than the default plain cycle; a bad value is exit 2 naming it.
TEST(CliHarmonicKrylov, ConvergesInFewerCyclesAndBadValuesAreNamed) {
  const std::string q =
      "--map " + kArena + " --start 0.5,0.5 --goal 3.5,2.5 --planner harmonic --json -";
  CliRun plain = runCli(q);
  CliRun k = runCli(q + " --mg-krylov 8");
  ASSERT_EQ(plain.code, 0) << plain.err;
  ASSERT_EQ(k.code, 0) << k.err;
  const nlohmann::json jp = plain.json(), jk = k.json();
  EXPECT_EQ(jk["status"], "found");
  EXPECT_EQ(jk["solver_status"], "converged");
  EXPECT_EQ(jk["mg_krylov"], 8);
  EXPECT_EQ(jp["mg_krylov"], 0);
  EXPECT_LT(jk["iterations"].get<int>(), jp["iterations"].get<int>());
  EXPECT_LE(jk["residual"].get<double>(), 1e-6);
  CliRun bad = runCli(q + " --mg-krylov 51");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("mg_krylov"), std::string::npos) << bad.err;
}

// --kernel (issue 16): the quadtree kernel from the CLI on a real map (the package's
// turtlebot3_world), against the uniform kernel's run of the same query.
TEST(CliKernel, QuadtreeIsConvergedCertifiedWithFewerUnknownsAndItsPathReachesTheGoal) {
  const std::string map = kSrc + "/maps/turtlebot3_world/map.yaml";
  const std::string q = "--map " + map + " --start -1.9,-0.5 --goal 1.9,0.5 --planner harmonic";
  const CliRun rq = runCli(q + " --kernel quadtree --valid-descent --json -");
  ASSERT_EQ(rq.code, 0) << rq.err;
  const CliRun ru = runCli(q + " --json -");
  ASSERT_EQ(ru.code, 0) << ru.err;
  const nlohmann::json jq = rq.json(), ju = ru.json();
  EXPECT_EQ(jq["status"], "found");
  EXPECT_EQ(jq["kernel"], "quadtree");
  EXPECT_EQ(ju["kernel"], "uniform");
  EXPECT_EQ(jq["solver_status"], "converged");
  EXPECT_TRUE(jq["descent_certified"].get<bool>());
  EXPECT_EQ(jq["cells_without_descent"], 0);
  // the unknowns are the goal-connected cells for both kernels; the leaves are fewer
  EXPECT_EQ(jq["unknowns"], ju["unknowns"]);
  EXPECT_GT(jq["leaves"].get<std::size_t>(), 0u);
  EXPECT_LT(2 * jq["leaves"].get<std::size_t>(), jq["unknowns"].get<std::size_t>());
  EXPECT_EQ(jq["valid_descent_fraction"].get<double>(), 1.0);
  EXPECT_GT(jq["cells_tested"].get<long>(), 1000);
  // the path ends at the goal and is as long as the uniform kernel's within 5%
  ASSERT_GE(jq["path"].size(), 2u);
  const auto& last = jq["path"].back();
  EXPECT_NEAR(last[0].get<double>(), 1.9, 0.1);
  EXPECT_NEAR(last[1].get<double>(), 0.5, 0.1);
  EXPECT_NEAR(jq["path_length_m"].get<double>(), ju["path_length_m"].get<double>(),
              0.05 * ju["path_length_m"].get<double>());
}

TEST(CliKernel, UnknownKernelIsABadCommandLine) {
  const std::string map = kSrc + "/maps/turtlebot3_world/map.yaml";
  const CliRun r = runCli("--map " + map +
                          " --start -1.9,-0.5 --goal 1.9,0.5 --planner harmonic --kernel bogus");
  EXPECT_EQ(r.code, 2);
  const std::string first = r.err.substr(0, r.err.find('\n'));  // the message, not the usage
  EXPECT_NE(first.find("--kernel"), std::string::npos) << r.err;
  EXPECT_NE(first.find("'bogus'"), std::string::npos) << r.err;
}
