// The parameters a node really uses when none are set (default_params.test starts
// global_planner and local_planner with no parameters at all): every dynamic_reconfigure
// parameter on the server must equal the core struct's default, not the .cfg's value (the
// dynamic_reconfigure server writes the .cfg defaults to the parameter server when it is made,
// so a node that made it before reading its parameters ran on the .cfg's values). And a value
// outside a .cfg range must stop the node with an error naming the parameter, the range and the
// value instead of being clamped.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <functional>
#include <map>
#include <string>

#include <ros/ros.h>
#include <unistd.h>

#include <harmonic_nav/GlobalPlannerConfig.h>
#include <harmonic_nav/LocalPlannerConfig.h>

#include "harmonic_nav/core/cspace.hpp"
#include "harmonic_nav/core/navigation/global_plan.hpp"
#include "harmonic_nav/core/navigation/local_window.hpp"
#include "harmonic_nav/core/steering/approach.hpp"

namespace {

using Expected = std::map<std::string, std::function<void(const std::string& param)>>;

void expectDouble(const std::string& param, double want) {
  double got = -12345.0;
  ASSERT_TRUE(ros::param::get(param, got)) << param << " is not on the parameter server";
  EXPECT_DOUBLE_EQ(got, want) << param << ": the node runs on " << got << ", the core struct's default is " << want;
}
void expectBool(const std::string& param, bool want) {
  bool got = !want;
  ASSERT_TRUE(ros::param::get(param, got)) << param << " is not on the parameter server";
  EXPECT_EQ(got, want) << param;
}
void expectString(const std::string& param, const std::string& want) {
  std::string got;
  ASSERT_TRUE(ros::param::get(param, got)) << param << " is not on the parameter server";
  EXPECT_EQ(got, want) << param;
}

/// Every parameter of the .cfg must have an expectation, so that a tunable added to the .cfg
/// without its default checked fails here.
template <class Config>
void checkAll(const std::string& node, const Expected& expected) {
  ASSERT_TRUE(ros::service::waitForService(node + "/set_parameters", ros::Duration(30.0)))
      << node << " did not start its dynamic_reconfigure server within 30 s";
  int checked = 0;
  for (const auto& d : Config::__getParamDescriptions__()) {
    auto it = expected.find(d->name);
    ASSERT_NE(it, expected.end()) << node << ": the .cfg parameter '" << d->name << "' has no expected default here";
    it->second(node + "/" + d->name);
    ++checked;
  }
  EXPECT_EQ(checked, static_cast<int>(expected.size()));
}

/// Runs a program for at most `seconds`, returns its exit status and its output.
int runFor(const std::string& cmd, int seconds, std::string& out) {
  const std::string full = "timeout -k 5 " + std::to_string(seconds) + " " + cmd + " 2>&1";
  FILE* p = popen(full.c_str(), "r");
  if (!p) return -1;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = pclose(p);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string nodeProgram(const std::string& name) {
  std::array<char, 4096> self{};
  const ssize_t n = readlink("/proc/self/exe", self.data(), self.size() - 1);
  std::string dir = n > 0 ? std::string(self.data(), static_cast<std::size_t>(n)) : std::string();
  return dir.substr(0, dir.rfind('/') + 1) + name;
}

}  // namespace

TEST(DefaultParams, LocalPlannerRunsOnTheCoreDefaults) {
  namespace nav = harmonic_nav::navigation;
  const nav::LocalWindowOptions o;
  const Expected expected = {
      {"window_size", [&](const std::string& p) { expectDouble(p, o.size); }},
      {"xy_goal_tolerance", [&](const std::string& p) { expectDouble(p, o.xy_goal_tolerance); }},
      {"yaw_goal_tolerance", [&](const std::string& p) { expectDouble(p, o.yaw_goal_tolerance); }},
      {"max_vel_x", [&](const std::string& p) { expectDouble(p, o.limits.max_vel_x); }},
      {"max_vel_theta", [&](const std::string& p) { expectDouble(p, o.limits.max_vel_theta); }},
      {"lookahead", [&](const std::string& p) { expectDouble(p, o.lookahead); }},
      {"steering_law", [&](const std::string& p) { expectString(p, harmonic_nav::steering::toString(o.steering_law)); }},
      {"approach", [&](const std::string& p) { expectBool(p, o.approach); }},
  };
  checkAll<harmonic_nav::LocalPlannerConfig>("/move_base", expected);
}

TEST(DefaultParams, GlobalPlannerRunsOnTheCoreDefaults) {
  namespace nav = harmonic_nav::navigation;
  const nav::GlobalPlannerOptions g;
  const harmonic_nav::CSpaceOptions c;
  const Expected expected = {
      {"planner", [&](const std::string& p) { expectString(p, nav::toString(g.method)); }},
      {"default_tolerance", [&](const std::string& p) { expectDouble(p, g.default_tolerance); }},
      {"alpha", [&](const std::string& p) { expectDouble(p, g.path_transform.alpha); }},
      {"influence_distance", [&](const std::string& p) { expectDouble(p, g.path_transform.influence_distance); }},
      {"planner_frequency", [&](const std::string& p) { expectDouble(p, 0.0); }},  // off unless asked for
      {"robot_radius", [&](const std::string& p) { expectDouble(p, c.robot_radius); }},
      {"cspace_tolerance", [&](const std::string& p) { expectDouble(p, c.tolerance); }},
      {"inflation_radius", [&](const std::string& p) { expectDouble(p, c.inflation_radius); }},
  };
  checkAll<harmonic_nav::GlobalPlannerConfig>("/global_planner", expected);
}

TEST(DefaultParams, AValueOutsideTheCfgRangeIsRefusedNotClamped) {
  // window_size 25 m is above cfg/LocalPlanner.cfg's maximum of 20.
  std::string out;
  const int rc = runFor(nodeProgram("local_planner") + " __name:=range_check_planner __ns:=/range_check _window_size:=25.0",
                        20, out);
  EXPECT_EQ(rc, 1) << "the node should exit 1; output:\n" << out;
  EXPECT_NE(out.find("/range_check/range_check_planner/window_size"), std::string::npos) << out;
  EXPECT_NE(out.find("25"), std::string::npos) << out;
  EXPECT_NE(out.find("[0.3, 20]"), std::string::npos) << out;
  EXPECT_NE(out.find("cfg/LocalPlanner.cfg"), std::string::npos) << out;

  // The global planner too: alpha 2000 is above cfg/GlobalPlanner.cfg's 1000.
  out.clear();
  const int rc2 = runFor(nodeProgram("global_planner") + " __name:=range_check_global __ns:=/range_check _alpha:=2000",
                         20, out);
  EXPECT_EQ(rc2, 1) << out;
  EXPECT_NE(out.find("/range_check/range_check_global/alpha"), std::string::npos) << out;
  EXPECT_NE(out.find("[0, 1000]"), std::string::npos) << out;
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_default_params");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
