// The robot team's messages (msg/: ShareInfo, HelpNego, TeamSense, TeamCommand) to and from the
// core's types (core/team/kbase.hpp, helpnego.hpp, agent.hpp), and the team nodes' parameters.
// Every number travels as float64, so a KBase merged from messages equals the sender's (the
// join compares exact values). Header-only.
#pragma once

#include <harmonic_nav/HelpNego.h>
#include <harmonic_nav/ShareInfo.h>
#include <harmonic_nav/TeamCommand.h>
#include <harmonic_nav/TeamSense.h>
#include <ros/package.h>
#include <ros/ros.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "harmonic_nav/core/team/agent.hpp"
#include "harmonic_nav/ros/params.hpp"

namespace harmonic_nav_ros {

namespace tm = harmonic_nav::team;

inline harmonic_nav::ShareInfo toMsg(int from, const tm::KBase& kb) {
  harmonic_nav::ShareInfo m;
  m.from = from;
  m.searched.assign(kb.searched.begin(), kb.searched.end());
  for (const auto& o : kb.obstacles) {
    harmonic_nav::TeamObstacle e;
    e.id = o.first, e.x = o.second.centre.x(), e.y = o.second.centre.y();
    e.radius = o.second.radius;
    m.obstacles.push_back(e);
  }
  for (const auto& t : kb.targets) {
    harmonic_nav::TeamTarget e;
    e.id = t.first, e.x = t.second.position.x(), e.y = t.second.position.y(), e.big = t.second.big;
    m.targets.push_back(e);
  }
  for (const auto& s : kb.states) {
    harmonic_nav::TeamTargetState e;
    e.id = s.first, e.phase = static_cast<std::uint8_t>(s.second.phase);
    e.robot = s.second.robot, e.helper = s.second.helper;
    e.x = s.second.position.x(), e.y = s.second.position.y();
    e.stamp = s.second.stamp, e.writer = s.second.writer;
    m.states.push_back(e);
  }
  for (const auto& p : kb.teammates) {
    harmonic_nav::TeamPose e;
    e.robot = p.first, e.stamp = p.second.stamp;
    e.x = p.second.position.x(), e.y = p.second.position.y();
    e.mode = static_cast<std::uint8_t>(p.second.mode);
    m.teammates.push_back(e);
  }
  return m;
}

inline tm::KBase fromMsg(const harmonic_nav::ShareInfo& m) {
  tm::KBase kb;
  kb.searched.insert(m.searched.begin(), m.searched.end());
  for (const auto& e : m.obstacles)
    kb.obstacles[e.id] = tm::ObstacleInfo{tm::Vec2(e.x, e.y), e.radius};
  for (const auto& e : m.targets) kb.targets[e.id] = tm::TargetInfo{tm::Vec2(e.x, e.y), e.big != 0};
  for (const auto& e : m.states) {
    tm::TargetState s;
    s.phase = static_cast<tm::TargetPhase>(std::min<int>(e.phase, 3));
    s.robot = e.robot, s.helper = e.helper, s.position = tm::Vec2(e.x, e.y);
    s.stamp = e.stamp, s.writer = e.writer;
    kb.states[e.id] = s;
  }
  for (const auto& e : m.teammates) {
    tm::PoseEntry p;
    p.stamp = e.stamp, p.position = tm::Vec2(e.x, e.y), p.mode = e.mode;
    kb.teammates[e.robot] = p;
  }
  return kb;
}

inline harmonic_nav::HelpNego toMsg(const tm::NegoMessage& n) {
  harmonic_nav::HelpNego m;
  m.kind = static_cast<std::uint8_t>(n.kind);
  m.from = n.from, m.to = n.to, m.target = n.target, m.initiator = n.initiator;
  m.priority = n.priority, m.cost = n.cost, m.x = n.x, m.y = n.y;
  return m;
}

inline tm::NegoMessage fromMsg(const harmonic_nav::HelpNego& m) {
  tm::NegoMessage n;
  n.kind = static_cast<tm::NegoKind>(std::min<int>(m.kind, 5));
  n.from = m.from, n.to = m.to, n.target = m.target, n.initiator = m.initiator;
  n.priority = m.priority, n.cost = m.cost, n.x = m.x, n.y = m.y;
  return n;
}

inline harmonic_nav::TeamSense toMsg(const tm::Perception& p, const ros::Time& stamp) {
  harmonic_nav::TeamSense m;
  m.header.stamp = stamp;
  m.header.frame_id = "map";
  m.step = p.step, m.alive = p.alive;
  m.x = p.position.x(), m.y = p.position.y(), m.vx = p.velocity.x(), m.vy = p.velocity.y();
  for (const auto& o : p.obstacles) {
    harmonic_nav::TeamObstacle e;
    e.id = o.first, e.x = o.second.centre.x(), e.y = o.second.centre.y();
    e.radius = o.second.radius;
    m.obstacles.push_back(e);
  }
  for (const tm::SensedTarget& t : p.targets) {
    harmonic_nav::TeamSensedTarget e;
    e.id = t.id, e.found_x = t.found.x(), e.found_y = t.found.y();
    e.x = t.position.x(), e.y = t.position.y(), e.big = t.big;
    e.carrier = t.carrier, e.holder = t.holder, e.helper = t.helper, e.returned = t.returned;
    m.targets.push_back(e);
  }
  for (const tm::SensedRobot& r : p.robots) {
    harmonic_nav::TeamSensedRobot e;
    e.id = r.id, e.x = r.position.x(), e.y = r.position.y(), e.alive = r.alive;
    e.mode = static_cast<std::uint8_t>(r.mode);
    m.robots.push_back(e);
  }
  m.bonded_target = p.bonded_target, m.bonded_helper = p.bonded_helper;
  m.delivered = p.delivered, m.bond_broken = p.bond_broken;
  return m;
}

inline tm::GenericMode modeFromMsg(std::uint8_t mode) {
  return static_cast<tm::GenericMode>(std::min<int>(mode, tm::kGenericModes - 1));
}

inline tm::Perception fromMsg(const harmonic_nav::TeamSense& m) {
  tm::Perception p;
  p.step = m.step, p.alive = m.alive;
  p.position = tm::Vec2(m.x, m.y), p.velocity = tm::Vec2(m.vx, m.vy);
  for (const auto& e : m.obstacles)
    p.obstacles.emplace_back(e.id, tm::ObstacleInfo{tm::Vec2(e.x, e.y), e.radius});
  for (const auto& e : m.targets) {
    tm::SensedTarget t;
    t.id = e.id, t.found = tm::Vec2(e.found_x, e.found_y), t.position = tm::Vec2(e.x, e.y);
    t.big = e.big, t.carrier = e.carrier, t.holder = e.holder, t.helper = e.helper;
    t.returned = e.returned;
    p.targets.push_back(t);
  }
  for (const auto& e : m.robots)
    p.robots.push_back(
        tm::SensedRobot{e.id, tm::Vec2(e.x, e.y), e.alive != 0, modeFromMsg(e.mode)});
  p.bonded_target = m.bonded_target, p.bonded_helper = m.bonded_helper;
  p.delivered = m.delivered, p.bond_broken = m.bond_broken;
  return p;
}

inline std::vector<tm::TeamAction> actionsFromMsg(const harmonic_nav::TeamCommand& m) {
  std::vector<tm::TeamAction> out;
  for (const auto& a : m.actions)
    if (a.kind <= harmonic_nav::TeamAction::DELIVER)
      out.push_back(tm::TeamAction{static_cast<tm::ActionKind>(a.kind), a.target, a.partner});
  return out;
}

/// The team's parameters, the same on team_world and every team_robot (team.launch sets them
/// once): the map, the team size, the sector size, the control law and field model. The world
/// alone reads small, big, obstacles and seed (what the robots do not know).
struct TeamParams {
  std::string map;
  double real_time_factor = 0.0;  ///< world: 0 = as fast as the robots answer
  double fail_timeout = 3.0;      ///< world: [s wall] a robot silent this long has failed
  double drop_share = 0.0;        ///< robot: share of incoming ShareInfo dropped, [0, 1)
  int robot = 0;                  ///< robot: its index
};

inline void readTeamParams(const ros::NodeHandle& nh, TeamParams& p, tm::ScenarioOptions& so,
                           tm::TeamOptions& to, bool world) {
  auto bad = [&](const std::string& name, const std::string& rule, const std::string& got) {
    throw std::invalid_argument("parameter " + nh.resolveName(name) + " " + rule + " (got " + got +
                                ")");
  };
  // default: team.launch's map, the package's turtlebot3_world
  if (p.map.empty())
    p.map = ros::package::getPath("harmonic_nav") + "/maps/turtlebot3_world/map.yaml";
  readParam(nh, "map", p.map);
  if (p.map.empty()) bad("map", "must name a map_server YAML file", "''");
  readParam(nh, "robots", to.robots);
  if (to.robots < 1 || to.robots > 16)
    bad("robots", "must be in 1 .. 16", std::to_string(to.robots));
  readParam(nh, "sector", so.sector_size);
  readParam(nh, "time_limit", to.time_limit);
  std::string law = tm::toString(to.nav.law), field = tm::toString(to.nav.field_model);
  readParam(nh, "law", law);
  readParam(nh, "field_model", field);
  if (law != "newton" && law != "steepest") bad("law", "must be newton or steepest", law);
  if (field != "gaussian" && field != "harmonic")
    bad("field_model", "must be gaussian or harmonic", field);
  to.nav.law = law == "newton" ? tm::Law::kNewton : tm::Law::kSteepest;
  to.nav.field_model = field == "gaussian" ? tm::FieldModel::kGaussian : tm::FieldModel::kHarmonic;
  readParam(nh, "seed", so.seed);
  to.seed = so.seed;
  if (world) {
    readParam(nh, "small", so.small);
    readParam(nh, "big", so.big);
    readParam(nh, "obstacles", so.obstacles);
    readParam(nh, "real_time_factor", p.real_time_factor);
    readParam(nh, "fail_timeout", p.fail_timeout);
    if (!(p.real_time_factor >= 0.0) || !std::isfinite(p.real_time_factor))
      bad("real_time_factor", "must be >= 0", std::to_string(p.real_time_factor));
    if (!(p.fail_timeout > 0.0) || !std::isfinite(p.fail_timeout))
      bad("fail_timeout", "must be > 0", std::to_string(p.fail_timeout));
  } else {
    so.small = so.big = so.obstacles = 0;  // a robot knows the map, not what hides on it
    readParam(nh, "robot", p.robot);
    readParam(nh, "drop_share", p.drop_share);
    if (p.robot < 0 || p.robot >= to.robots)
      bad("robot", "must be in 0 .. robots-1", std::to_string(p.robot));
    if (!(p.drop_share >= 0.0) || !(p.drop_share < 1.0))
      bad("drop_share", "must be in [0, 1)", std::to_string(p.drop_share));
  }
  so.validate();
  to.validate();
}

}  // namespace harmonic_nav_ros
