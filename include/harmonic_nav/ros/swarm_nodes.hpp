// The swarm of seed 003 (core/swarm/) in ROS: a simulator node and one controller node per
// robot. Header-only node classes; nodes/swarm_sim.cpp and nodes/swarm_robot.cpp are their
// mains. The robots and the simulator run in lockstep, one control period at a time, as in
// the headless simulator (the messages carry floats: runs agree to float precision only).
//
// swarm_sim (private parameters: scenario fig11|fig13, robots, seed, spacing, time_limit,
// goal_sensing, real_time_factor (0: as fast as the robots answer)) publishes for each robot i,
// stamped with the step's simulated time:
//   robot_i/scan        sensor_msgs/LaserScan, 90 beams over 360 degrees cut at SB, frame
//   robot_i/base_link robot_i/neighbours  sensor_msgs/PointCloud: the robots within SB in robot_i's
//   frame, channels
//                       vx, vy (their velocity in that frame)
//   robot_i/goal        geometry_msgs/PointStamped: the goal in robot_i's frame, NaN when not
//   sensed robot_i/odom        nav_msgs/Odometry: the robot's own velocity (twist, body frame)
// and waits for robot_i/cmd_vel_stamped (geometry_msgs/TwistStamped, the same stamp) from
// every robot before it moves them. ~status (std_msgs/String, JSON, latched): the figures of
// harmonic_nav_swarm's JSON and "done". ~markers (visualization_msgs/MarkerArray): robots,
// their sensing boundaries (coloured by group), the goal.
//
// swarm_robot (in namespace robot_i; private parameters spacing, partition, escape,
// unification) subscribes to those four topics only and publishes cmd_vel_stamped and cmd_vel.
#pragma once

#include <geometry_msgs/PointStamped.h>
#include <geometry_msgs/Twist.h>
#include <geometry_msgs/TwistStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud.h>
#include <std_msgs/String.h>
#include <visualization_msgs/MarkerArray.h>

#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "harmonic_nav/core/geometry.hpp"
#include "harmonic_nav/core/swarm/simulator.hpp"
#include "harmonic_nav/ros/params.hpp"

namespace harmonic_nav_ros {

namespace sw = harmonic_nav::swarm;

/// The controller's options from a node's private parameters (readParams in src/ros/params.cpp;
/// defaults: the struct's), logged as the node's effective parameters.
inline sw::SwarmOptions readSwarmOptions(const ros::NodeHandle& pnh) {
  sw::SwarmOptions o;
  readParams(pnh, o);
  return o;
}

class SwarmSimNode {
 public:
  SwarmSimNode(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh) {
    SwarmSimParams p;
    sw::SimOptions so;
    readParams(pnh, p, so);  // src/ros/params.cpp
    logEffectiveParams("swarm_sim");
    pace_ = p.real_time_factor;
    so.record = false;
    sim_ = std::make_unique<sw::Simulator>(sw::scenarioByName(p.scenario), so);
    const std::size_t n = sim_->robots().size();
    for (std::size_t i = 0; i < n; ++i) {
      const std::string ns = "robot_" + std::to_string(i) + "/";
      Pubs p;
      p.scan = nh_.advertise<sensor_msgs::LaserScan>(ns + "scan", 2);
      p.neighbours = nh_.advertise<sensor_msgs::PointCloud>(ns + "neighbours", 2);
      p.goal = nh_.advertise<geometry_msgs::PointStamped>(ns + "goal", 2);
      p.odom = nh_.advertise<nav_msgs::Odometry>(ns + "odom", 2);
      pubs_.push_back(p);
      subs_.push_back(nh_.subscribe<geometry_msgs::TwistStamped>(
          ns + "cmd_vel_stamped", 4,
          [this, i](const geometry_msgs::TwistStampedConstPtr& m) { onTwist(i, *m); }));
    }
    commands_.assign(n, harmonic_nav::Twist2D());
    got_.assign(n, 0);
    status_ = pnh.advertise<std_msgs::String>("status", 1, true);
    markers_ = pnh.advertise<visualization_msgs::MarkerArray>("markers", 1);
    timer_ = nh_.createWallTimer(ros::WallDuration(0.001),
                                 [this](const ros::WallTimerEvent&) { tick(); });
    ROS_INFO_STREAM("swarm_sim: " << p.scenario << ", " << n << " robots, seed " << so.seed);
  }

 private:
  struct Pubs {
    ros::Publisher scan, neighbours, goal, odom;
  };

  ros::Time stamp() const { return ros::Time(1.0 + sim_->time()); }  // > 0: a valid stamp

  bool everyoneListens() const {
    for (const Pubs& p : pubs_)
      if (p.scan.getNumSubscribers() == 0 || p.neighbours.getNumSubscribers() == 0 ||
          p.goal.getNumSubscribers() == 0 || p.odom.getNumSubscribers() == 0)
        return false;
    for (const ros::Subscriber& s : subs_)
      if (s.getNumPublishers() == 0) return false;
    return true;
  }

  void publishSenses() {
    const ros::Time t = stamp();
    const std::size_t n = pubs_.size();
    const double sb = sim_->options().robot.sensingBoundary();
    for (std::size_t i = 0; i < n; ++i) {
      const sw::Perception s = sim_->sense(i);
      const std::string frame = "robot_" + std::to_string(i) + "/base_link";
      sensor_msgs::LaserScan scan;
      scan.header.stamp = t;
      scan.header.frame_id = frame;
      scan.angle_min = static_cast<float>(-harmonic_nav::kPi);
      scan.angle_increment = static_cast<float>(2.0 * harmonic_nav::kPi / s.ranges.size());
      scan.angle_max = static_cast<float>(
          -harmonic_nav::kPi + (s.ranges.size() - 1) * 2.0 * harmonic_nav::kPi / s.ranges.size());
      scan.range_min = 0.0f;
      scan.range_max = static_cast<float>(sb);
      for (double r : s.ranges) scan.ranges.push_back(static_cast<float>(r));
      sensor_msgs::PointCloud cloud;
      cloud.header = scan.header;
      cloud.channels.resize(2);
      cloud.channels[0].name = "vx";
      cloud.channels[1].name = "vy";
      for (const sw::SensedNeighbour& nb : s.neighbours) {
        geometry_msgs::Point32 p;
        p.x = static_cast<float>(nb.position.x());
        p.y = static_cast<float>(nb.position.y());
        cloud.points.push_back(p);
        cloud.channels[0].values.push_back(static_cast<float>(nb.velocity.x()));
        cloud.channels[1].values.push_back(static_cast<float>(nb.velocity.y()));
      }
      geometry_msgs::PointStamped goal;
      goal.header = scan.header;
      const double nan = std::numeric_limits<double>::quiet_NaN();
      goal.point.x = s.goal_sensed ? s.goal.x() : nan;
      goal.point.y = s.goal_sensed ? s.goal.y() : nan;
      nav_msgs::Odometry odom;
      odom.header = scan.header;
      odom.child_frame_id = frame;
      odom.twist.twist.linear.x = s.odometry.x();
      odom.twist.twist.linear.y = s.odometry.y();
      pubs_[i].scan.publish(scan);
      pubs_[i].neighbours.publish(cloud);
      pubs_[i].goal.publish(goal);
      pubs_[i].odom.publish(odom);
    }
    sent_ = ros::WallTime::now();
  }

  void onTwist(std::size_t i, const geometry_msgs::TwistStamped& m) {
    if (!started_ || m.header.stamp != stamp() || got_[i]) return;
    commands_[i].vx = m.twist.linear.x;
    commands_[i].vy = m.twist.linear.y;
    commands_[i].wz = m.twist.angular.z;
    got_[i] = 1;
  }

  void publishStatus(bool done) {
    const sw::SimResult r = sim_->result();
    std::ostringstream js;
    js << "{\"robots\": " << r.robots << ", \"reached\": " << r.reached
       << ", \"trapped\": " << r.trapped << ", \"collisions\": " << r.collisions
       << ", \"min_separation_m\": " << r.min_separation
       << ", \"spacing_error_m\": " << r.spacing_error << ", \"groups_max\": " << r.groups_max
       << ", \"time_s\": " << r.time << ", \"status\": \"" << sw::toString(r.status)
       << "\", \"done\": " << (done ? "true" : "false") << "}";
    std_msgs::String msg;
    msg.data = js.str();
    status_.publish(msg);
  }

  void publishMarkers() {
    if (markers_.getNumSubscribers() == 0) return;
    visualization_msgs::MarkerArray arr;
    const double sb = sim_->options().robot.sensingBoundary();
    const double r = sim_->options().robot.robot_radius;
    int id = 0;
    for (const sw::RobotState& s : sim_->robots()) {
      visualization_msgs::Marker body;
      body.header.frame_id = "map";
      body.header.stamp = ros::Time::now();
      body.ns = "robots";
      body.id = id;
      body.type = visualization_msgs::Marker::CYLINDER;
      body.pose.position.x = s.pose.x;
      body.pose.position.y = s.pose.y;
      body.pose.orientation.w = 1.0;
      body.scale.x = body.scale.y = 2.0 * r;
      body.scale.z = 0.1;
      body.color.r = 0.1f, body.color.g = 0.3f, body.color.b = 0.9f, body.color.a = 1.0f;
      arr.markers.push_back(body);
      visualization_msgs::Marker ring = body;
      ring.ns = "sensing_boundary";
      ring.type = visualization_msgs::Marker::LINE_STRIP;
      ring.scale.x = 0.02;
      ring.pose.position.x = ring.pose.position.y = 0.0;
      ring.color.r = 0.6f, ring.color.g = 0.6f, ring.color.b = 0.6f, ring.color.a = 0.6f;
      for (int k = 0; k <= 36; ++k) {
        geometry_msgs::Point p;
        p.x = s.pose.x + sb * std::cos(k * harmonic_nav::kPi / 18.0);
        p.y = s.pose.y + sb * std::sin(k * harmonic_nav::kPi / 18.0);
        ring.points.push_back(p);
      }
      arr.markers.push_back(ring);
      ++id;
    }
    markers_.publish(arr);
  }

  void tick() {
    if (finished_) return;
    if (!started_) {
      if (!everyoneListens()) return;
      started_ = true;
      t0_ = ros::WallTime::now();
      publishSenses();
      return;
    }
    const std::size_t have = static_cast<std::size_t>(std::accumulate(got_.begin(), got_.end(), 0));
    if (have < got_.size()) {
      if ((ros::WallTime::now() - sent_).toSec() > 2.0) publishSenses();  // a robot missed it
      return;
    }
    if (pace_ > 0.0 && (ros::WallTime::now() - t0_).toSec() < sim_->time() / pace_) return;
    sim_->apply(commands_);
    std::fill(got_.begin(), got_.end(), 0);
    if (sim_->done()) {
      finished_ = true;
      publishStatus(true);
      publishMarkers();
      ROS_INFO_STREAM("swarm_sim: " << sim_->result().summary());
      return;
    }
    if (sim_->time() - last_status_ >= 1.0 - 1e-9) {
      publishStatus(false);
      publishMarkers();
      last_status_ = sim_->time();
    }
    publishSenses();
  }

  ros::NodeHandle nh_;
  std::unique_ptr<sw::Simulator> sim_;
  std::vector<Pubs> pubs_;
  std::vector<ros::Subscriber> subs_;
  std::vector<harmonic_nav::Twist2D> commands_;
  std::vector<int> got_;
  ros::Publisher status_, markers_;
  ros::WallTimer timer_;
  ros::WallTime t0_, sent_;
  double pace_ = 1.0, last_status_ = 0.0;
  bool started_ = false, finished_ = false;
};

class SwarmRobotNode {
 public:
  SwarmRobotNode(ros::NodeHandle nh, ros::NodeHandle pnh) : options_(readSwarmOptions(pnh)) {
    logEffectiveParams("swarm_robot");
    scan_sub_ = nh.subscribe<sensor_msgs::LaserScan>(
        "scan", 2, [this](const sensor_msgs::LaserScanConstPtr& m) {
          scan_ = m;
          maybeControl();
        });
    nb_sub_ = nh.subscribe<sensor_msgs::PointCloud>(
        "neighbours", 2, [this](const sensor_msgs::PointCloudConstPtr& m) {
          nb_ = m;
          maybeControl();
        });
    goal_sub_ = nh.subscribe<geometry_msgs::PointStamped>(
        "goal", 2, [this](const geometry_msgs::PointStampedConstPtr& m) {
          goal_ = m;
          maybeControl();
        });
    odom_sub_ =
        nh.subscribe<nav_msgs::Odometry>("odom", 2, [this](const nav_msgs::OdometryConstPtr& m) {
          odom_ = m;
          maybeControl();
        });
    cmd_stamped_ = nh.advertise<geometry_msgs::TwistStamped>("cmd_vel_stamped", 4);
    cmd_ = nh.advertise<geometry_msgs::Twist>("cmd_vel", 4);
  }

 private:
  /// Runs the controller once the four senses of one step (the same stamp) are in.
  void maybeControl() {
    if (!scan_ || !nb_ || !goal_ || !odom_) return;
    const ros::Time t = scan_->header.stamp;
    if (nb_->header.stamp != t || goal_->header.stamp != t || odom_->header.stamp != t ||
        t == last_)
      return;
    sw::Perception s;
    for (float r : scan_->ranges) s.ranges.push_back(static_cast<double>(r));
    const auto* vx = channel("vx");
    const auto* vy = channel("vy");
    for (std::size_t j = 0; j < nb_->points.size(); ++j) {
      sw::SensedNeighbour n;
      n.position = sw::Vec2(nb_->points[j].x, nb_->points[j].y);
      if (vx && vy && j < vx->size() && j < vy->size()) n.velocity = sw::Vec2((*vx)[j], (*vy)[j]);
      s.neighbours.push_back(n);
    }
    s.goal_sensed = std::isfinite(goal_->point.x) && std::isfinite(goal_->point.y);
    if (s.goal_sensed) s.goal = sw::Vec2(goal_->point.x, goal_->point.y);
    s.odometry = sw::Vec2(odom_->twist.twist.linear.x, odom_->twist.twist.linear.y);
    const sw::ControlOutput out = sw::control(options_, s, memory_);
    memory_ = out.memory;
    last_ = t;
    geometry_msgs::TwistStamped m;
    m.header.stamp = t;
    m.header.frame_id = scan_->header.frame_id;
    m.twist.linear.x = out.twist.vx;
    m.twist.linear.y = out.twist.vy;
    m.twist.angular.z = out.twist.wz;
    cmd_stamped_.publish(m);
    cmd_.publish(m.twist);
  }

  const std::vector<float>* channel(const std::string& name) const {
    for (const auto& c : nb_->channels)
      if (c.name == name) return &c.values;
    return nullptr;
  }

  sw::SwarmOptions options_;
  sw::RobotMemory memory_;
  sensor_msgs::LaserScanConstPtr scan_;
  sensor_msgs::PointCloudConstPtr nb_;
  geometry_msgs::PointStampedConstPtr goal_;
  nav_msgs::OdometryConstPtr odom_;
  ros::Time last_;
  ros::Subscriber scan_sub_, nb_sub_, goal_sub_, odom_sub_;
  ros::Publisher cmd_stamped_, cmd_;
};

}  // namespace harmonic_nav_ros
