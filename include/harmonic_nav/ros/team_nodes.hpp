// The robot team of seed 002 (core/team/, docs/team.md) in ROS: a world node and one robot node
// per robot, modelled on the swarm's nodes (swarm_nodes.hpp). Header-only node classes;
// nodes/team_world.cpp and nodes/team_robot.cpp are their mains. The world and the robots run
// in lockstep, one control interval at a time (core/team/agent.hpp's TeamWorld and TeamAgent).
//
// team_world (private parameters: map, robots, small, big, obstacles, seed, sector, law,
// field_model, time_limit, real_time_factor (0: as fast as the robots answer), fail_timeout)
// owns the targets, the hidden obstacles and the robots' kinematics. Each step it publishes
//   robot_i/team_sense  harmonic_nav/TeamSense: the robot's pose and velocity, the obstacles,
//                       targets and teammates within its sensing radius, the world's events
//   robot_i/odom        nav_msgs/Odometry: the robot's pose and velocity in "map"
// and waits for robot_i/team_command (harmonic_nav/TeamCommand, the same step) from every
// robot alive; a robot silent for fail_timeout wall seconds, or whose command topic lost its
// publisher (its node ended), has failed from then on. ~status (std_msgs/String, JSON, latched
// once a second and at the end): harmonic_nav_team's figures and "done". ~markers
// (visualization_msgs/MarkerArray): sectors (searched ones green, from the ShareInfo it hears),
// targets, hidden obstacles, the goal, the robots with their mode as text, bonds.
//
// team_robot (in namespace robot_i; private parameters robot, robots, map, sector, law,
// field_model, seed, drop_share) knows the map, the sectors and the goal, nothing else: it
// subscribes team_sense, /team/share_info and /team/help_nego, and publishes team_command,
// cmd_vel (geometry_msgs/Twist) and its own ShareInfo and HelpNego on the shared topics.
// drop_share drops that share of the ShareInfo it receives (seeded by seed and robot).
#pragma once

#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <std_msgs/String.h>
#include <visualization_msgs/MarkerArray.h>

#include <memory>
#include <random>
#include <set>
#include <sstream>

#include "harmonic_nav/core/map_io.hpp"
#include "harmonic_nav/ros/team_messages.hpp"

namespace harmonic_nav_ros {

/// The scenario both node kinds build from the same parameters (a robot's has no targets and
/// no hidden obstacles: its so says 0 of each).
inline tm::TeamScenario teamScenario(const TeamParams& p, const tm::ScenarioOptions& so,
                                     const tm::TeamOptions& to) {
  return tm::onMap(harmonic_nav::loadMap(p.map).grid, p.map, so, to);
}

class TeamWorldNode {
 public:
  TeamWorldNode(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh) {
    tm::ScenarioOptions so;
    tm::TeamOptions to;
    readTeamParams(pnh, p_, so, to, true);
    logEffectiveParams("team_world");
    to.record = false;
    world_ = std::make_unique<tm::TeamWorld>(teamScenario(p_, so, to), to);
    const std::size_t n = static_cast<std::size_t>(to.robots);
    for (std::size_t i = 0; i < n; ++i) {
      const std::string ns = "robot_" + std::to_string(i) + "/";
      sense_pubs_.push_back(nh_.advertise<harmonic_nav::TeamSense>(ns + "team_sense", 2));
      odom_pubs_.push_back(nh_.advertise<nav_msgs::Odometry>(ns + "odom", 2));
      cmd_subs_.push_back(nh_.subscribe<harmonic_nav::TeamCommand>(
          ns + "team_command", 4,
          [this, i](const harmonic_nav::TeamCommandConstPtr& m) { onCommand(i, *m); }));
    }
    share_sub_ = nh_.subscribe<harmonic_nav::ShareInfo>(
        "team/share_info", 64, [this](const harmonic_nav::ShareInfoConstPtr& m) {
          ++shares_;
          searched_.insert(m->searched.begin(), m->searched.end());
        });
    nego_sub_ = nh_.subscribe<harmonic_nav::HelpNego>(
        "team/help_nego", 64, [this](const harmonic_nav::HelpNegoConstPtr&) { ++negos_; });
    commands_.assign(n, harmonic_nav::team::AgentOutput());
    got_.assign(n, 0);
    failed_.assign(n, 0);
    dropped_.assign(n, 0);
    status_ = pnh.advertise<std_msgs::String>("status", 1, true);
    markers_ = pnh.advertise<visualization_msgs::MarkerArray>("markers", 1, true);
    timer_ = nh_.createWallTimer(ros::WallDuration(0.001),
                                 [this](const ros::WallTimerEvent&) { tick(); });
    ROS_INFO_STREAM("team_world: " << p_.map << ", " << n << " robots, "
                                   << world_->scenario().targets.size() << " targets, "
                                   << world_->scenario().sectors.size() << " sectors, seed "
                                   << so.seed);
  }

 private:
  ros::Time stamp() const { return ros::Time(1.0 + world_->time()); }  // > 0: a valid stamp

  bool everyoneListens() const {
    for (std::size_t i = 0; i < sense_pubs_.size(); ++i)
      if (sense_pubs_[i].getNumSubscribers() == 0 || cmd_subs_[i].getNumPublishers() == 0)
        return false;
    return true;
  }

  void publishSenses() {
    const ros::Time t = stamp();
    for (std::size_t i = 0; i < sense_pubs_.size(); ++i) {
      if (!world_->alive(static_cast<int>(i))) continue;
      if (!got_[i]) {
        if (!resend_) pending_[i] = world_->perceive(static_cast<int>(i));
        sense_pubs_[i].publish(toMsg(pending_[i], t));
      }
      nav_msgs::Odometry odom;
      odom.header.stamp = t;
      odom.header.frame_id = "map";
      odom.child_frame_id = "robot_" + std::to_string(i) + "/base_link";
      odom.pose.pose.position.x = pending_[i].position.x();
      odom.pose.pose.position.y = pending_[i].position.y();
      odom.pose.pose.orientation.w = 1.0;
      odom.twist.twist.linear.x = pending_[i].velocity.x();
      odom.twist.twist.linear.y = pending_[i].velocity.y();
      if (!resend_) odom_pubs_[i].publish(odom);
    }
    resent_ = ros::WallTime::now();
    if (!resend_) sent_ = resent_;
  }

  void onCommand(std::size_t i, const harmonic_nav::TeamCommand& m) {
    if (!started_ || finished_ || m.step != world_->steps() || got_[i]) return;
    tm::AgentOutput& c = commands_[i];
    c.command = tm::Vec2(m.vx, m.vy);
    c.moves = m.moves;
    c.mode = modeFromMsg(m.mode);
    c.actions = actionsFromMsg(m);
    dropped_[i] = m.shares_dropped;
    got_[i] = 1;
  }

  std::string statusJson(bool done) const {
    const tm::TeamResult r = world_->result();
    int failed = 0, dropped = 0;
    for (std::size_t i = 0; i < failed_.size(); ++i) failed += !world_->alive(static_cast<int>(i));
    for (int d : dropped_) dropped += d;
    const double wall = (ros::WallTime::now() - t0_).toSec();
    std::ostringstream js;
    js << "{\"robots\": " << r.robots
       << ", \"completed\": " << (r.status == tm::TeamStatus::kCompleted ? "true" : "false")
       << ", \"targets_total\": " << r.targets_total
       << ", \"targets_returned\": " << r.targets_returned
       << ", \"sectors_total\": " << r.sectors_total
       << ", \"sectors_searched\": " << searched_.size() << ", \"time_s\": " << r.time
       << ", \"steps\": " << r.steps << ", \"collisions_robot_robot\": " << r.collisions_robot_robot
       << ", \"collisions_obstacle\": " << r.collisions_obstacle
       << ", \"collisions\": " << r.collisions_robot_robot + r.collisions_obstacle
       << ", \"min_separation_m\": " << r.min_separation << ", \"share_info_sent\": " << shares_
       << ", \"help_nego_sent\": " << negos_ << ", \"shares_dropped\": " << dropped
       << ", \"robots_failed\": " << failed << ", \"refused_actions\": " << world_->refused()
       << ", \"modes\": {";
    for (int k = 0; k < tm::kGenericModes; ++k)
      js << (k ? ", " : "") << "\"" << tm::toString(static_cast<tm::GenericMode>(k))
         << "\": " << r.mode_time[static_cast<std::size_t>(k)];
    js << "}, \"wall_s\": " << wall
       << ", \"steps_per_wall_s\": " << (wall > 0 ? r.steps / wall : 0.0) << ", \"status\": \""
       << tm::toString(r.status) << "\", \"reason\": \"" << r.reason
       << "\", \"done\": " << (done ? "true" : "false") << "}";
    return js.str();
  }

  void publishStatus(bool done) {
    std_msgs::String msg;
    msg.data = statusJson(done);
    status_.publish(msg);
  }

  void publishMarkers();  // below

  void tick() {
    if (finished_) return;
    if (!started_) {
      if (!everyoneListens()) return;
      started_ = true;
      t0_ = ros::WallTime::now();
      pending_.assign(sense_pubs_.size(), tm::Perception());
      publishSenses();
      publishStatus(false);
      publishMarkers();
      return;
    }
    const double waited = (ros::WallTime::now() - sent_).toSec();
    bool all = true;
    for (std::size_t i = 0; i < got_.size(); ++i) {
      if (got_[i] || !world_->alive(static_cast<int>(i))) continue;
      // A robot whose node ended (no publisher left) or that stayed silent has failed.
      if (cmd_subs_[i].getNumPublishers() == 0 || waited > p_.fail_timeout) {
        failed_[i] = 1;
        ROS_WARN_STREAM("team_world: robot " << i << " failed (silent at step " << world_->steps()
                                             << ")");
        continue;
      }
      all = false;
    }
    if (!all) {
      if ((ros::WallTime::now() - resent_).toSec() > 1.0) {  // a robot missed it: again
        resend_ = true;
        publishSenses();
        resend_ = false;
      }
      return;
    }
    if (p_.real_time_factor > 0.0 &&
        (ros::WallTime::now() - t0_).toSec() < world_->time() / p_.real_time_factor)
      return;
    const std::size_t n = got_.size();
    std::vector<tm::Vec2> cmd(n, tm::Vec2::Zero());
    std::vector<char> moves(n, 0), failed(n, 0);
    std::vector<tm::GenericMode> modes(n, tm::GenericMode::kSearch);
    std::vector<std::vector<tm::TeamAction>> actions(n);
    for (std::size_t i = 0; i < n; ++i) {
      failed[i] = failed_[i];
      if (!got_[i]) continue;
      cmd[i] = commands_[i].command;
      moves[i] = commands_[i].moves;
      modes[i] = commands_[i].mode;
      actions[i] = commands_[i].actions;
    }
    world_->step(cmd, moves, modes, actions, failed);
    std::fill(got_.begin(), got_.end(), 0);
    if (world_->done()) {
      finished_ = true;
      publishStatus(true);
      publishMarkers();
      ROS_INFO_STREAM("team_world: done: " << statusJson(true));
      return;
    }
    if (world_->time() - last_status_ >= 1.0 - 1e-9) {
      publishStatus(false);
      publishMarkers();
      last_status_ = world_->time();
    }
    publishSenses();
  }

  ros::NodeHandle nh_;
  TeamParams p_;
  std::unique_ptr<tm::TeamWorld> world_;
  std::vector<ros::Publisher> sense_pubs_, odom_pubs_;
  std::vector<ros::Subscriber> cmd_subs_;
  ros::Subscriber share_sub_, nego_sub_;
  std::vector<tm::AgentOutput> commands_;
  std::vector<tm::Perception> pending_;
  std::vector<int> got_, dropped_;
  std::vector<char> failed_;
  std::set<int> searched_;
  long shares_ = 0, negos_ = 0;
  ros::Publisher status_, markers_;
  ros::WallTimer timer_;
  ros::WallTime t0_, sent_, resent_;
  double last_status_ = 0.0;
  bool started_ = false, finished_ = false, resend_ = false;
};

class TeamRobotNode {
 public:
  TeamRobotNode(ros::NodeHandle nh, ros::NodeHandle pnh) {
    tm::ScenarioOptions so;
    tm::TeamOptions to;
    readTeamParams(pnh, p_, so, to, false);
    logEffectiveParams("team_robot");
    to.record = false;
    agent_ = std::make_unique<tm::TeamAgent>(teamScenario(p_, so, to), to, p_.robot);
    rng_.seed(so.seed * 7919u + static_cast<std::uint32_t>(p_.robot) + 17u);
    // Outgoing first, so that the world sees a publisher when it sees the subscriber.
    share_pub_ = nh.advertise<harmonic_nav::ShareInfo>("/team/share_info", 16);
    nego_pub_ = nh.advertise<harmonic_nav::HelpNego>("/team/help_nego", 16);
    cmd_ = nh.advertise<geometry_msgs::Twist>("cmd_vel", 4);
    command_pub_ = nh.advertise<harmonic_nav::TeamCommand>("team_command", 4);
    share_sub_ = nh.subscribe<harmonic_nav::ShareInfo>(
        "/team/share_info", 64, [this](const harmonic_nav::ShareInfoConstPtr& m) {
          if (m->from == p_.robot) return;
          if (p_.drop_share > 0.0 && uniform_(rng_) < p_.drop_share) {
            ++dropped_;
            return;
          }
          agent_->receive(fromMsg(*m));
        });
    nego_sub_ = nh.subscribe<harmonic_nav::HelpNego>(
        "/team/help_nego", 64, [this](const harmonic_nav::HelpNegoConstPtr& m) {
          if (m->from == p_.robot || (m->to >= 0 && m->to != p_.robot)) return;
          agent_->receive(fromMsg(*m));
        });
    sense_sub_ = nh.subscribe<harmonic_nav::TeamSense>(
        "team_sense", 2, [this](const harmonic_nav::TeamSenseConstPtr& m) { onSense(*m); });
  }

 private:
  void onSense(const harmonic_nav::TeamSense& m) {
    if (m.step == last_step_) {  // the world sent it again: answer again, decide once
      if (last_.step == m.step) command_pub_.publish(last_);
      return;
    }
    last_step_ = m.step;
    const tm::AgentOutput out = agent_->step(fromMsg(m));
    for (const tm::KBase& s : out.shares) share_pub_.publish(toMsg(p_.robot, s));
    for (const tm::NegoMessage& n : out.negos) nego_pub_.publish(toMsg(n));
    harmonic_nav::TeamCommand c;
    c.header = m.header;
    c.robot = p_.robot;
    c.step = m.step;
    c.vx = out.command.x();
    c.vy = out.command.y();
    c.moves = out.moves;
    c.mode = static_cast<std::uint8_t>(out.mode);
    for (const tm::TeamAction& a : out.actions) {
      harmonic_nav::TeamAction e;
      e.kind = static_cast<std::uint8_t>(a.kind);
      e.target = a.target;
      e.partner = a.partner;
      c.actions.push_back(e);
    }
    c.shares_dropped = dropped_;
    last_ = c;
    command_pub_.publish(c);
    geometry_msgs::Twist tw;
    tw.linear.x = out.moves ? c.vx : 0.0;
    tw.linear.y = out.moves ? c.vy : 0.0;
    cmd_.publish(tw);
  }

  TeamParams p_;
  std::unique_ptr<tm::TeamAgent> agent_;
  std::mt19937 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  int dropped_ = 0;
  std::int64_t last_step_ = -1;
  harmonic_nav::TeamCommand last_;
  ros::Publisher share_pub_, nego_pub_, cmd_, command_pub_;
  ros::Subscriber share_sub_, nego_sub_, sense_sub_;
};

}  // namespace harmonic_nav_ros

#include "harmonic_nav/ros/team_markers.hpp"
