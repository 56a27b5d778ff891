// The team simulator's private state (src/core/team/): robots, world targets, channel.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <random>
#include <set>
#include <vector>

#include "harmonic_nav/core/edt.hpp"
#include "harmonic_nav/core/fields/grid_field.hpp"
#include "harmonic_nav/core/kinematics.hpp"
#include "harmonic_nav/core/planning/dijkstra.hpp"
#include "harmonic_nav/core/sim/footprint.hpp"
#include "harmonic_nav/core/team/simulator.hpp"

namespace harmonic_nav {
namespace team {
namespace detail {

struct Message {
  enum Type { kShare, kNego } type = kShare;
  int from = -1, to = -1;
  double deliver_at = 0.0;
  KBase share;
  NegoMessage nego;
};

/// A target as the world has it.
struct WorldTargetState {
  Vec2 position = Vec2::Zero();
  int carrier = -1;  ///< carrying robot (small) or the pair's initiator (big)
  int helper = -1;   ///< the pair's helper
  int holder = -1;   ///< an initiator holding it while it waits for a helper
  bool returned = false;
};

struct Robot {
  Robot(int i, const HelpNegoOptions& no) : id(i), nego(i, no) {}
  int id;
  Vec2 pos = Vec2::Zero(), vel = Vec2::Zero(), last_pos = Vec2::Zero();
  bool alive = true;
  double fail_at = std::numeric_limits<double>::infinity();
  KBase kb, fresh;
  int broadcasts = 0;
  double last_share = -1e9;
  ModeState ms;
  HelpNego nego;
  int task = -1;               ///< the target it goes for, holds or carries
  int sector = -1;             ///< the sector it goes to search
  int carrying = -1;           ///< world: small target it carries, or the big one it leads
  int bond = -1;               ///< world: the bonded partner (set on the leader only)
  bool bonded_helper = false;  ///< world: moved by its leader
  bool bond_broken = false;    ///< world: its partner failed while bonded
  bool in_contact = false;
  // Planning.
  Grid<std::uint8_t> mask_robot, mask_pair;
  std::unique_ptr<planning::GridSearchF> search_robot, search_pair;
  int mask_obstacles = 0;
  std::vector<int> mask_lost;  ///< teammates taken as failed when the masks were made
  std::vector<Vec2> path;
  Vec2 path_aim = Vec2(1e18, 1e18);
  double planned_at = -1e9;
  std::set<int> unreachable;  ///< sectors its planner found no way to
  // Stuck handling.
  Vec2 stuck_anchor = Vec2::Zero();
  double stuck_since = 0.0, escape_until = -1.0;
  Vec2 escape_dir = Vec2::Zero();
  std::mt19937 rng;
  // Figures.
  double heading = 0.0;
  bool has_heading = false;
  std::vector<Vec2> trajectory;
};

struct Impl {
  Impl(const TeamScenario& scenario, TeamOptions options);
  const TeamScenario& sc;
  TeamOptions o;
  OccupancyGrid truth;  ///< the known map and the hidden obstacles
  Grid<float> known_edt;
  Grid<std::uint8_t> base_mask_robot, base_mask_pair;
  std::shared_ptr<const fields::GridField> harmonic_robot, harmonic_pair;  ///< toward the goal
  std::vector<WorldTargetState> targets;
  std::vector<Robot> robots;
  std::vector<Message> queue;
  std::mt19937 rng;
  std::uniform_real_distribution<double> uniform{0.0, 1.0};
  int steps = 0;
  double completed_at = -1.0;
  int collisions_rr = 0, collisions_obstacle = 0, messages_sent = 0, messages_dropped = 0;
  int safety_stops = 0, negotiations = 0, escapes = 0;
  double min_sep = 0.0, heading_sum = 0.0;
  std::array<double, kGenericModes> mode_time{};
  std::vector<std::uint8_t> pair_contact;
  std::vector<ModeSwitch> switches;
  /// When set, send() hands every message here instead of the channel (team/agent.hpp: a
  /// robot's own layers in a node of its own, whose messages leave over ROS topics).
  std::function<void(const Message&)> outbox;

  double now() const { return steps * o.dt; }
  static void stampDisc(OccupancyGrid& g, const Vec2& c, double radius);
  void step();
  /// The motion part of a step (after every robot decided): kinematics, collisions, figures,
  /// completion. The headless step and team/agent.hpp's TeamWorld share it.
  void stepMotion(const std::vector<Vec2>& cmd, const std::vector<char>& mover);
  bool done() const;
  TeamResult result(double wall) const;
  KinematicsOptions kinematics() const;
  // World and channel (simulator.cpp).
  void faults();
  void deliver();
  void sense(Robot& r);
  void share(Robot& r);
  void send(Message m);
  void sendNego(const Robot& r, const NegoMessage& n);
  bool bodiesFree(const std::vector<Vec2>& c, const std::vector<double>& rad) const;
  void move(Robot& r, const Vec2& v);
  // Decisions (team_robot.cpp).
  SpecificMode specific(const Robot& r) const;
  bool robotFree(const Robot& r) const;
  bool teammateLost(const Robot& r, int j) const;
  void switchTo(Robot& r, ModeEvent e);
  void decide(Robot& r, Vec2& cmd, bool& moves);
  bool chooseTask(Robot& r, Vec2& aim, bool claim_targets);
  Vec2 where(const Robot& r, const TargetState& s) const;
  Vec2 navigate(Robot& r, const Vec2& aim, bool has_aim, bool pair, bool to_goal = false);
  Vec2 carrot(Robot& r, const Vec2& aim, bool pair);
  Vec2 safe(Robot& r, const Vec2& v, bool pair);
  void writeState(Robot& r, int target, TargetPhase phase, int robot, int helper, const Vec2& p);
};

}  // namespace detail
}  // namespace team
}  // namespace harmonic_nav
