// The ROS layer's conversions, against tf2 (yaw, transform composition) and nav_msgs'
// documented layout; and parameter reading into the core's options (needs a master: rostest
// ros_conversions.test starts one; run alone, those tests are skipped).
#include <functional>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include <ros/ros.h>
#include <tf2/LinearMath/Quaternion.h>
#include <tf2/LinearMath/Transform.h>
#include <tf2/utils.h>

#include "harmonic_nav/core/sim/kinematics.hpp"
#include "harmonic_nav/ros/conversions.hpp"
#include "harmonic_nav/ros/local_planner_node.hpp"
#include "harmonic_nav/ros/params.hpp"

using namespace harmonic_nav_ros;
using harmonic_nav::Cell;
using harmonic_nav::GridInfo;
using harmonic_nav::OccupancyGrid;
using harmonic_nav::Pose2D;

namespace {
using harmonic_nav::kPi;

tf2::Quaternion toTf(const geometry_msgs::Quaternion& q) {
  return tf2::Quaternion(q.x, q.y, q.z, q.w);
}
}  // namespace

TEST(Conversions, YawAgreesWithTf2) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-kPi, kPi);
  for (int i = 0; i < 200; ++i) {
    const double yaw = u(rng);
    const geometry_msgs::Quaternion q = yawToQuaternion(yaw);
    tf2::Quaternion t;
    t.setRPY(0.0, 0.0, yaw);
    EXPECT_NEAR(std::abs(toTf(q).dot(t)), 1.0, 1e-12);  // same rotation (up to sign)
    EXPECT_NEAR(harmonic_nav::sim::wrapAngle(quaternionToYaw(q) - yaw), 0.0, 1e-12);
    // With roll and pitch, the yaw is tf2::getYaw's.
    tf2::Quaternion rp;
    rp.setRPY(0.3 * u(rng) / kPi, 0.3 * u(rng) / kPi, yaw);
    geometry_msgs::Quaternion m;
    m.x = rp.x();
    m.y = rp.y();
    m.z = rp.z();
    m.w = rp.w();
    EXPECT_NEAR(harmonic_nav::sim::wrapAngle(quaternionToYaw(m) - tf2::getYaw(rp)), 0.0, 1e-9);
  }
  geometry_msgs::Quaternion zero;
  zero.w = 0.0;
  EXPECT_EQ(quaternionToYaw(zero), 0.0);
}

TEST(Conversions, TransformsComposeAsTf2Does) {
  const Pose2D a{1.0, -2.0, 0.7}, b{0.3, 0.4, -2.0};
  tf2::Transform ta, tb;
  const geometry_msgs::Transform ma = toRosTransform(a), mb = toRosTransform(b);
  ta.setOrigin(tf2::Vector3(ma.translation.x, ma.translation.y, ma.translation.z));
  ta.setRotation(toTf(ma.rotation));
  tb.setOrigin(tf2::Vector3(mb.translation.x, mb.translation.y, mb.translation.z));
  tb.setRotation(toTf(mb.rotation));
  const tf2::Transform tc = ta * tb;
  const Pose2D c = harmonic_nav::sim::compose(a, b);
  EXPECT_NEAR(tc.getOrigin().x(), c.x, 1e-12);
  EXPECT_NEAR(tc.getOrigin().y(), c.y, 1e-12);
  EXPECT_NEAR(harmonic_nav::sim::wrapAngle(tf2::getYaw(tc.getRotation()) - c.yaw), 0.0, 1e-12);
  const Pose2D back = fromRos(ma);
  EXPECT_DOUBLE_EQ(back.x, a.x);
  EXPECT_NEAR(back.yaw, a.yaw, 1e-15);
  const geometry_msgs::TransformStamped ts =
      toRosTransformStamped(a, "map", "odom", ros::Time(5, 0));
  EXPECT_EQ(ts.header.frame_id, "map");
  EXPECT_EQ(ts.child_frame_id, "odom");
  EXPECT_EQ(ts.header.stamp, ros::Time(5, 0));
}

TEST(Conversions, OccupancyGridKeepsLayoutFrameAndValues) {
  GridInfo info;
  info.width = 7;
  info.height = 3;
  info.resolution = 0.05;
  info.origin = {-1.5, 2.25, 0.0};
  OccupancyGrid g(info, harmonic_nav::occupancy::kFree);
  g(6, 0) = 100;
  g(0, 2) = -1;
  g(3, 1) = 42;
  const nav_msgs::OccupancyGrid m = toRos(g, "map", ros::Time(7, 0));
  EXPECT_EQ(m.header.frame_id, "map");
  EXPECT_EQ(m.info.width, 7u);
  EXPECT_EQ(m.info.height, 3u);
  EXPECT_FLOAT_EQ(m.info.resolution, 0.05f);
  EXPECT_EQ(m.info.origin.position.x, -1.5);
  EXPECT_EQ(m.info.origin.position.y, 2.25);
  ASSERT_EQ(m.data.size(), 21u);
  // nav_msgs/OccupancyGrid: row-major, starting with (0, 0).
  EXPECT_EQ(m.data[0 * 7 + 6], 100);
  EXPECT_EQ(m.data[2 * 7 + 0], -1);
  EXPECT_EQ(m.data[1 * 7 + 3], 42);
  const OccupancyGrid r = fromRos(m);
  EXPECT_EQ(r.data(), g.data());
  EXPECT_EQ(r.resolution(), 0.05);  // float32 on the wire, the YAML's decimal value back
  EXPECT_TRUE(r.info().sameFrame(g.info()));
  // The cell of a world point is costmap_2d's worldToMap: floor((w - origin) / resolution).
  Cell c;
  ASSERT_TRUE(r.info().worldToCell(-1.5 + 0.05 * 3.2, 2.25 + 0.05 * 1.7, c));
  EXPECT_EQ(c, (Cell{3, 1}));
  // Bad sizes are refused.
  nav_msgs::OccupancyGrid bad = m;
  bad.data.pop_back();
  EXPECT_THROW(fromRos(bad), std::invalid_argument);
  bad = m;
  bad.info.resolution = 0.0f;
  EXPECT_THROW(fromRos(bad), std::invalid_argument);
}

TEST(Conversions, OddResolutionsSurviveTheFloatRoundTrip) {
  for (double res : {0.05, 0.025, 0.1, 0.3, 1.0, 0.0123456, 2.5}) {
    nav_msgs::MapMetaData m;
    m.width = 2;
    m.height = 2;
    m.resolution = static_cast<float>(res);
    m.origin.orientation.w = 1.0;
    EXPECT_EQ(fromRos(m).resolution, res) << res;
  }
}

TEST(Conversions, PathsTwistsFootprintsAndScans) {
  const std::vector<Pose2D> path = {{0, 0, 0}, {1, 0.5, 0.3}, {2, 1, -1.0}};
  const nav_msgs::Path m = toRos(path, "map", ros::Time(3, 0));
  ASSERT_EQ(m.poses.size(), 3u);
  EXPECT_EQ(m.poses[1].header.frame_id, "map");
  const std::vector<Pose2D> back = fromRos(m);
  for (std::size_t i = 0; i < path.size(); ++i) {
    EXPECT_DOUBLE_EQ(back[i].x, path[i].x);
    EXPECT_NEAR(back[i].yaw, path[i].yaw, 1e-15);
  }
  geometry_msgs::Twist t;
  t.linear.x = 0.3;
  t.linear.y = -0.1;
  t.linear.z = 9.0;
  t.angular.z = 0.5;
  const harmonic_nav::sim::Twist2D v = fromRos(t);
  EXPECT_EQ(v.vx, 0.3);
  EXPECT_EQ(v.vy, -0.1);
  EXPECT_EQ(v.wz, 0.5);
  EXPECT_EQ(toRos(v).linear.z, 0.0);
  harmonic_nav::sim::Footprint f;
  f.radius = 0.25;
  const geometry_msgs::PolygonStamped disc = toRos(f, "base_link", ros::Time());
  ASSERT_EQ(disc.polygon.points.size(), 32u);
  for (const auto& p : disc.polygon.points) EXPECT_NEAR(std::hypot(p.x, p.y), 0.25, 1e-6);
  f.polygon = {{0.2, 0.1}, {-0.2, 0.1}, {-0.2, -0.1}, {0.2, -0.1}};
  EXPECT_EQ(toRos(f, "base_link", ros::Time()).polygon.points.size(), 4u);
  harmonic_nav::sim::LaserOptions lo;
  lo.angle_min = -1.0;
  lo.angle_max = 1.0;
  lo.num_beams = 5;
  harmonic_nav::sim::ScanResult s;
  s.ranges = {1, 2, 3, 4, 5};
  const sensor_msgs::LaserScan scan = toRos(s, lo, "laser", ros::Time(1, 0), 0.1);
  EXPECT_FLOAT_EQ(scan.angle_increment, 0.5f);
  // sensor_msgs/LaserScan: the last beam is at angle_min + (n - 1) * angle_increment = angle_max.
  EXPECT_FLOAT_EQ(scan.angle_min + 4 * scan.angle_increment, scan.angle_max);
  EXPECT_EQ(scan.ranges, s.ranges);
  EXPECT_FLOAT_EQ(scan.scan_time, 0.1f);
}

TEST(Conversions, ScanPointsSplitReturnsAndBeamEndsInTheMapFrame) {
  // Oracle: each beam's point by hand, the laser at (1, 2) facing +y.
  sensor_msgs::LaserScan scan;
  scan.angle_min = -0.5f * static_cast<float>(M_PI);
  scan.angle_increment = 0.25f * static_cast<float>(M_PI);
  scan.range_min = 0.05f;
  scan.range_max = 6.0f;
  const float inf = std::numeric_limits<float>::infinity();
  // beams at -90, -45, 0, 45, 90, 135 degrees (laser frame)
  scan.ranges = {1.0f, inf, std::nanf(""), 0.01f, 7.0f, 2.0f};
  std::vector<Pose2D> hits{Pose2D{9, 9, 0}}, misses;
  scanPoints(scan, Pose2D{1.0, 2.0, 0.5 * M_PI}, hits, misses);
  ASSERT_EQ(hits.size(), 2u);    // 1 m at -90, 2 m at 135 (the old content replaced)
  ASSERT_EQ(misses.size(), 2u);  // +inf at -45 and 7 m at 90: at range_max
  // -90 in the laser = 0 in the map: (2, 2); 135 -> 225: (1 - sqrt 2, 2 - sqrt 2).
  EXPECT_NEAR(hits[0].x, 2.0, 1e-6);
  EXPECT_NEAR(hits[0].y, 2.0, 1e-6);
  EXPECT_NEAR(hits[1].x, 1.0 - std::sqrt(2.0), 1e-6);
  EXPECT_NEAR(hits[1].y, 2.0 - std::sqrt(2.0), 1e-6);
  // -45 -> 45: 6 m along (1, 1)/sqrt 2; 90 -> 180: (-5, 2).
  EXPECT_NEAR(misses[0].x, 1.0 + 6.0 / std::sqrt(2.0), 1e-5);
  EXPECT_NEAR(misses[0].y, 2.0 + 6.0 / std::sqrt(2.0), 1e-5);
  EXPECT_NEAR(misses[1].x, -5.0, 1e-5);
  EXPECT_NEAR(misses[1].y, 2.0, 1e-5);
}

TEST(Params, FootprintStringAsCostmap2dWritesIt) {
  const auto p = parseFootprintString("[[0.2, 0.1], [-0.2, 0.1], [-0.2,-0.1],[0.2 ,-0.1]]");
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(p[2].x, -0.2);
  EXPECT_EQ(p[2].y, -0.1);
  EXPECT_THROW(parseFootprintString("[[0.2, 0.1], [-0.2]]"), std::invalid_argument);
  EXPECT_THROW(parseFootprintString("[0.2, 0.1]"), std::invalid_argument);
  EXPECT_THROW(parseFootprintString("[[0.2, x]]"), std::invalid_argument);
}

TEST(Params, UnsetParametersKeepTheStructsDefaults) {
  if (!ros::master::check())
    GTEST_SKIP() << "no ROS master (run through rostest ros_conversions.test)";
  ros::NodeHandle pnh("~");
  pnh.setParam("max_vel_x", 0.8);
  pnh.setParam("drive", std::string("holonomic"));
  pnh.setParam("scan/num_beams", 90);
  pnh.setParam("drift/seed", 42);
  pnh.setParam("footprint", std::string("[[0.3, 0.2], [-0.3, 0.2], [-0.3, -0.2], [0.3, -0.2]]"));
  harmonic_nav::sim::SimBaseOptions o;
  readParams(pnh, o);
  const harmonic_nav::sim::SimBaseOptions d;
  EXPECT_EQ(o.kinematics.max_vel_x, 0.8);
  EXPECT_EQ(o.kinematics.model, harmonic_nav::sim::DriveModel::kHolonomic);
  EXPECT_EQ(o.laser.num_beams, 90);
  EXPECT_EQ(o.drift.seed, 42u);
  ASSERT_EQ(o.footprint.polygon.size(), 4u);
  // Everything else as the core's struct says.
  EXPECT_EQ(o.kinematics.acc_lim_x, d.kinematics.acc_lim_x);
  EXPECT_EQ(o.kinematics.max_vel_theta, d.kinematics.max_vel_theta);
  EXPECT_EQ(o.laser.range_max, d.laser.range_max);
  EXPECT_EQ(o.cmd_timeout, d.cmd_timeout);
  EXPECT_EQ(o.collision.blocking.occupied_threshold, d.collision.blocking.occupied_threshold);
  // A bad value is named.
  pnh.setParam("acc_lim_theta", -1.0);
  try {
    readParams(pnh, o);
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("acc_lim_theta"), std::string::npos) << e.what();
  }
  pnh.deleteParam("acc_lim_theta");
  // A footprint given as a YAML list.
  XmlRpc::XmlRpcValue list;
  list.setSize(3);
  for (int i = 0; i < 3; ++i) {
    list[i].setSize(2);
    list[i][0] = std::cos(2 * kPi * i / 3) * 0.3;
    list[i][1] = std::sin(2 * kPi * i / 3) * 0.3;
  }
  pnh.setParam("footprint", list);
  harmonic_nav::sim::SimBaseOptions o2;
  readParams(pnh, o2);
  ASSERT_EQ(o2.footprint.polygon.size(), 3u);
  EXPECT_NEAR(o2.footprint.circumscribedRadius(), 0.3, 1e-12);
}

TEST(Params, WrongTypesAreNamedLosslessConversionsAccepted) {
  if (!ros::master::check())
    GTEST_SKIP() << "no ROS master (run through rostest ros_conversions.test)";
  ros::NodeHandle pnh("~types");
  // Lossless: an int for a double, an integral double (as YAML writes 271.0) for an int.
  pnh.setParam("d", 3);
  pnh.setParam("i", 271.0);
  pnh.setParam("u", 7.0);
  double d = 0.5;
  int i = 1;
  std::uint32_t u = 2;
  readParam(pnh, "d", d);
  readParam(pnh, "i", i);
  readParam(pnh, "u", u);
  EXPECT_EQ(d, 3.0);
  EXPECT_EQ(i, 271);
  EXPECT_EQ(u, 7u);
  // Unset: the default stays.
  double unset = 0.25;
  readParam(pnh, "not_set", unset);
  EXPECT_EQ(unset, 0.25);
  // Refused, naming the resolved parameter and the value: roscpp's param() keeps the default
  // silently.
  auto message = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(no exception)");
  };
  pnh.setParam("half", 2.5);
  pnh.setParam("text", std::string("fast"));
  pnh.setParam("negative", -3);
  pnh.setParam("one", 1);
  const std::string m1 = message([&] { readParam(pnh, "half", i); });
  EXPECT_NE(m1.find("/types/half"), std::string::npos) << m1;
  EXPECT_NE(m1.find("integer"), std::string::npos) << m1;
  EXPECT_NE(m1.find("2.5"), std::string::npos) << m1;
  const std::string m2 = message([&] { readParam(pnh, "text", d); });
  EXPECT_NE(m2.find("/types/text"), std::string::npos) << m2;
  EXPECT_NE(m2.find("fast"), std::string::npos) << m2;
  const std::string m3 = message([&] { readParam(pnh, "negative", u); });
  EXPECT_NE(m3.find(">= 0"), std::string::npos) << m3;
  bool b = false;
  const std::string m4 = message([&] { readParam(pnh, "one", b); });
  EXPECT_NE(m4.find("bool"), std::string::npos) << m4;
  std::string s = "x";
  const std::string m5 = message([&] { readParam(pnh, "one", s); });
  EXPECT_NE(m5.find("string"), std::string::npos) << m5;
  // Nothing refused changed its target.
  EXPECT_EQ(i, 271);
  EXPECT_EQ(d, 3.0);
  EXPECT_EQ(u, 7u);
  EXPECT_FALSE(b);
  EXPECT_EQ(s, "x");
  // Through a whole options struct: scan/num_beams given as 271.0 is read (it was ignored before).
  ros::NodeHandle sim("~sim");
  sim.setParam("scan/num_beams", 271.0);
  harmonic_nav::sim::SimBaseOptions o;
  o.laser.num_beams = 10;
  readParams(sim, o);
  EXPECT_EQ(o.laser.num_beams, 271);
}

TEST(Params, MoveBaseRecoveryParametersAreRead) {
  if (!ros::master::check())
    GTEST_SKIP() << "no ROS master (run through rostest ros_conversions.test)";
  namespace hn = harmonic_nav::navigation;
  ros::NodeHandle pnh("~move_base");
  // Unset: move_base's defaults and its default list with 4 x the robot radius.
  hn::RecoveryOptions d;
  readParams(pnh, d, 0.2);
  EXPECT_EQ(d.planner_patience, 5.0);
  EXPECT_EQ(d.controller_patience, 15.0);
  EXPECT_EQ(d.max_planning_retries, -1);
  ASSERT_EQ(d.behaviors.size(), 4u);
  EXPECT_EQ(d.behaviors[0].reset_distance, 3.0);
  EXPECT_DOUBLE_EQ(d.behaviors[2].reset_distance, 0.8);
  // move_base's names as a user sets them, the list in its YAML form.
  pnh.setParam("planner_patience", 2.5);
  pnh.setParam("max_planning_retries", 3);
  pnh.setParam("oscillation_timeout", 10.0);
  pnh.setParam("clearing_rotation_allowed", false);
  pnh.setParam("conservative_reset_dist", 2.0);
  hn::RecoveryOptions o;
  readParams(pnh, o, 0.2);
  EXPECT_EQ(o.planner_patience, 2.5);
  EXPECT_EQ(o.max_planning_retries, 3);
  EXPECT_EQ(o.oscillation_timeout, 10.0);
  ASSERT_EQ(o.behaviors.size(), 2u);  // no rotations
  EXPECT_EQ(o.behaviors[0].reset_distance, 2.0);
  XmlRpc::XmlRpcValue list;
  const char* entries[3][2] = {{"wide", "clear_costmap_recovery/ClearCostmapRecovery"},
                               {"spin", "rotate_recovery/RotateRecovery"},
                               {"slow", "move_slow_and_clear/MoveSlowAndClear"}};
  for (int i = 0; i < 3; ++i) {
    list[i]["name"] = std::string(entries[i][0]);
    list[i]["type"] = std::string(entries[i][1]);
  }
  pnh.setParam("recovery_behaviors", list);
  pnh.setParam("wide/reset_distance", 1.5);
  readParams(pnh, o, 0.2);
  ASSERT_EQ(o.behaviors.size(), 2u);  // the unknown type skipped with a warning
  EXPECT_EQ(o.behaviors[0].name, "wide");
  EXPECT_EQ(o.behaviors[0].kind, hn::RecoveryKind::kClearCostmap);
  EXPECT_EQ(o.behaviors[0].reset_distance, 1.5);
  EXPECT_EQ(o.behaviors[1].kind, hn::RecoveryKind::kRotate);
  // A malformed list is refused naming it.
  pnh.setParam("recovery_behaviors", std::string("conservative_reset"));
  try {
    readParams(pnh, o, 0.2);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("recovery_behaviors"), std::string::npos) << e.what();
  }
  // move_base's parameters without a counterpart: accepted, named.
  pnh.setParam("shutdown_costmaps", true);
  pnh.setParam("planner_frequency", 1.0);
  const std::vector<std::string> ignored = warnIgnoredMoveBaseParams(pnh);
  EXPECT_EQ(ignored, (std::vector<std::string>{"shutdown_costmaps", "planner_frequency"}));
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_ros_conversions", ros::init_options::NoSigintHandler);
  return RUN_ALL_TESTS();
}
