// The parameters a node really uses when none are set (default_params.test starts
// global_planner and local_planner with no parameters at all): every dynamic_reconfigure
// parameter on the server must equal the core struct's default, not the .cfg's value (the
// dynamic_reconfigure server writes the .cfg defaults to the parameter server when it is made,
// so a node that made it before reading its parameters ran on the .cfg's values). And a value
// outside a .cfg range must stop the node with an error naming the parameter, the range and the
// value instead of being clamped.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <ros/master.h>
#include <ros/ros.h>
#include <unistd.h>

#include <harmonic_nav/GlobalPlannerConfig.h>
#include <harmonic_nav/LocalPlannerConfig.h>

#include "harmonic_nav/core/cspace.hpp"
#include "harmonic_nav/core/navigation/global_plan.hpp"
#include "harmonic_nav/core/navigation/local_window.hpp"
#include "harmonic_nav/core/steering/approach.hpp"

namespace {

/// name -> a check of the parameter's value on the server: "" when it is right, else what is wrong.
using Expected = std::map<std::string, std::function<std::string(const std::string& param)>>;

std::string wantDouble(const std::string& param, double want) {
  double got = 0.0;
  if (!ros::param::get(param, got)) return param + " is not on the parameter server";
  if (std::abs(got - want) > 1e-12 * std::max(1.0, std::abs(want)))
    return param + ": the node runs on " + std::to_string(got) + ", the core struct's default is " +
           std::to_string(want);
  return "";
}
std::string wantBool(const std::string& param, bool want) {
  bool got = !want;
  if (!ros::param::get(param, got)) return param + " is not on the parameter server";
  return got == want ? "" : param + ": the node runs on " + (got ? "true" : "false");
}
std::string wantString(const std::string& param, const std::string& want) {
  std::string got;
  if (!ros::param::get(param, got)) return param + " is not on the parameter server";
  return got == want ? ""
                     : param + ": the node runs on '" + got + "', the core struct's default is '" +
                           want + "'";
}

/// Whether a publisher of `topic` is registered with the master.
bool published(const std::string& topic) {
  ros::master::V_TopicInfo topics;
  if (!ros::master::getTopics(topics)) return false;
  for (const auto& t : topics)
    if (t.name == topic) return true;
  return false;
}

/// Every parameter of the .cfg must have an expectation, so that a tunable added to the .cfg
/// without its default checked fails here. `ready` is the node's sign that it has finished
/// starting (its reconfigure server first writes the .cfg's defaults, then the node's values:
/// the values are read after that, and again until they hold, for at most 10 s).
template <class Config>
void checkAll(const std::string& node, const Expected& expected,
              const std::function<bool()>& ready) {
  const ros::WallTime t0 = ros::WallTime::now();
  while (!ready()) {
    ASSERT_LT((ros::WallTime::now() - t0).toSec(), 30.0)
        << node << " did not finish starting within 30 s";
    ros::WallDuration(0.1).sleep();
  }
  std::vector<std::string> wrong;
  const ros::WallTime t1 = ros::WallTime::now();
  do {
    wrong.clear();
    for (const auto& d : Config::__getParamDescriptions__()) {
      auto it = expected.find(d->name);
      ASSERT_NE(it, expected.end())
          << node << ": the .cfg parameter '" << d->name << "' has no expected default here";
      const std::string why = it->second(node + "/" + d->name);
      if (!why.empty()) wrong.push_back(why);
    }
    if (wrong.empty()) break;
    ros::WallDuration(0.2).sleep();
  } while ((ros::WallTime::now() - t1).toSec() < 10.0);
  for (const std::string& w : wrong) ADD_FAILURE() << w;
  EXPECT_EQ(Config::__getParamDescriptions__().size(), expected.size())
      << "expectations for parameters the .cfg lacks";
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
      {"window_size", [&](const std::string& p) { return wantDouble(p, o.size); }},
      {"xy_goal_tolerance",
       [&](const std::string& p) { return wantDouble(p, o.xy_goal_tolerance); }},
      {"yaw_goal_tolerance",
       [&](const std::string& p) { return wantDouble(p, o.yaw_goal_tolerance); }},
      {"max_vel_x", [&](const std::string& p) { return wantDouble(p, o.limits.max_vel_x); }},
      {"max_vel_theta",
       [&](const std::string& p) { return wantDouble(p, o.limits.max_vel_theta); }},
      {"lookahead", [&](const std::string& p) { return wantDouble(p, o.lookahead); }},
      {"steering_law",
       [&](const std::string& p) {
         return wantString(p, harmonic_nav::steering::toString(o.steering_law));
       }},
      {"approach", [&](const std::string& p) { return wantBool(p, o.approach); }},
  };
  // The action server comes up after the controller (and its reconfigure server) is made.
  checkAll<harmonic_nav::LocalPlannerConfig>("/move_base", expected,
                                             [] { return published("/move_base/status"); });
}

TEST(DefaultParams, GlobalPlannerRunsOnTheCoreDefaults) {
  namespace nav = harmonic_nav::navigation;
  const nav::GlobalPlannerOptions g;
  const harmonic_nav::CSpaceOptions c;
  const Expected expected = {
      {"planner", [&](const std::string& p) { return wantString(p, nav::toString(g.method)); }},
      {"default_tolerance",
       [&](const std::string& p) { return wantDouble(p, g.default_tolerance); }},
      {"alpha", [&](const std::string& p) { return wantDouble(p, g.path_transform.alpha); }},
      {"influence_distance",
       [&](const std::string& p) { return wantDouble(p, g.path_transform.influence_distance); }},
      {"planner_frequency",
       [&](const std::string& p) { return wantDouble(p, 0.0); }},  // off unless asked for
      {"robot_radius", [&](const std::string& p) { return wantDouble(p, c.robot_radius); }},
      {"cspace_tolerance", [&](const std::string& p) { return wantDouble(p, c.tolerance); }},
      {"inflation_radius", [&](const std::string& p) { return wantDouble(p, c.inflation_radius); }},
  };
  // The reconfigure server is the last thing the node makes.
  checkAll<harmonic_nav::GlobalPlannerConfig>(
      "/global_planner", expected, [] { return published("/global_planner/parameter_updates"); });
}

TEST(DefaultParams, AValueOutsideTheCfgRangeIsRefusedNotClamped) {
  // window_size 25 m is above cfg/LocalPlanner.cfg's maximum of 20.
  std::string out;
  const int rc = runFor(nodeProgram("local_planner") +
                            " __name:=range_check_planner __ns:=/range_check _window_size:=25.0",
                        20, out);
  EXPECT_EQ(rc, 1) << "the node should exit 1; output:\n" << out;
  EXPECT_NE(out.find("/range_check/range_check_planner/window_size"), std::string::npos) << out;
  EXPECT_NE(out.find("25"), std::string::npos) << out;
  EXPECT_NE(out.find("[0.3, 20]"), std::string::npos) << out;
  EXPECT_NE(out.find("cfg/LocalPlanner.cfg"), std::string::npos) << out;

  // The global planner too: alpha 2000 is above cfg/GlobalPlanner.cfg's 1000.
  out.clear();
  const int rc2 = runFor(
      nodeProgram("global_planner") + " __name:=range_check_global __ns:=/range_check _alpha:=2000",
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
