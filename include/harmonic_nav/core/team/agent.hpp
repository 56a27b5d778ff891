// The team of team/simulator.hpp split at the robot's boundary, for robots that run apart (one
// ROS node each, include/harmonic_nav/ros/team_nodes.hpp): a TeamAgent is one robot's four
// layers (decision making, KBase, ShareInfo/HelpNego, the navigation function and control law:
// the very code of the headless simulator, src/core/team/team_robot.cpp), fed only with what
// the robot senses and the messages it receives; a TeamWorld owns the targets, the hidden
// obstacles and the robots' kinematics, tells each robot what it senses, and carries out the
// physical actions the robots ask for (pick up a small target, hold a big one, bond to it,
// deliver), refusing those the world does not allow.
//
// One step: world.perceive(i) for every robot -> agent_i.step(perception) -> commands, actions
// and outgoing messages -> world.step(...). Messages sent in one step are received by the
// others before their next step (or later: the agents take any delay and loss). What the
// headless simulator does at once inside one step (robot A bonds to B's target and B switches
// mode) takes one step here: B learns it from its next perception's events.
// ROS-free.
#pragma once

#include <cstdint>
#include <vector>

#include "harmonic_nav/core/team/simulator.hpp"

namespace harmonic_nav {
namespace team {

namespace detail {
struct Impl;
}

/// A target as a robot senses it.
struct SensedTarget {
  int id = -1;
  Vec2 found = Vec2::Zero();     ///< where it was first put (the KBase's fact)
  Vec2 position = Vec2::Zero();  ///< where it is now
  bool big = false;
  int carrier = -1, holder = -1, helper = -1;
  bool returned = false;
};

/// A teammate as a robot senses it (its body, and the mode its lights show).
struct SensedRobot {
  int id = -1;
  Vec2 position = Vec2::Zero();
  bool alive = true;
  GenericMode mode = GenericMode::kSearch;
};

/// What the world tells robot i each step.
struct Perception {
  std::int64_t step = 0;
  bool alive = true;
  Vec2 position = Vec2::Zero(), velocity = Vec2::Zero();
  std::vector<std::pair<int, ObstacleInfo>> obstacles;  ///< hidden obstacles in range, by id
  std::vector<SensedTarget> targets;                    ///< targets in range
  std::vector<SensedRobot> robots;                      ///< teammates in range
  int bonded_target = -1;    ///< event: a helper bonded to the big target this robot holds
  int bonded_helper = -1;    ///< ... that helper
  bool delivered = false;    ///< event: the pair this robot helped delivered its target
  bool bond_broken = false;  ///< event: the bond broke (partner failed, or bond refused)
};

enum class ActionKind : std::uint8_t { kPick, kHold, kUnhold, kBond, kDeliver };
const char* toString(ActionKind k);

/// A physical action a robot asks the world for.
struct TeamAction {
  ActionKind kind = ActionKind::kPick;
  int target = -1;
  int partner = -1;  ///< kBond: the initiator holding the target
};

struct AgentOutput {
  Vec2 command = Vec2::Zero();  ///< [m/s] holonomic velocity
  bool moves = false;           ///< false: the robot stands (or is moved by its bond's leader)
  GenericMode mode = GenericMode::kSearch;
  std::vector<TeamAction> actions;
  std::vector<KBase> shares;       ///< ShareInfo broadcasts
  std::vector<NegoMessage> negos;  ///< HelpNego messages (to = -1: everyone)
};

/// One robot's layers. `known` is the scenario as the robot knows it beforehand: the map,
/// sectors, goal and starts (its hidden obstacles and targets are ignored).
class TeamAgent {
 public:
  TeamAgent(const TeamScenario& known, TeamOptions options, int self);
  ~TeamAgent();
  TeamAgent(const TeamAgent&) = delete;
  TeamAgent& operator=(const TeamAgent&) = delete;
  int self() const { return self_; }
  /// Messages from teammates, handled at the start of the next step.
  void receive(const KBase& share);
  void receive(const NegoMessage& nego);
  AgentOutput step(const Perception& p);
  const KBase& kbase() const;
  GenericMode mode() const;
  const HelpNego& nego() const;
  /// The target it goes for, holds or carries (-1: none), and its sector (-1: none).
  int task() const;
  int sector() const;

 private:
  void ensureTargets(std::size_t n);

  int self_;
  TeamScenario known_;
  detail::Impl* impl_;
  std::vector<KBase> shares_in_;
  std::vector<NegoMessage> negos_in_;
};

/// The world: targets, hidden obstacles, kinematics, collisions, faults.
class TeamWorld {
 public:
  TeamWorld(TeamScenario scenario, TeamOptions options);
  ~TeamWorld();
  TeamWorld(const TeamWorld&) = delete;
  TeamWorld& operator=(const TeamWorld&) = delete;
  const TeamScenario& scenario() const { return scenario_; }
  const TeamOptions& options() const;
  double time() const;
  std::int64_t steps() const;
  int robots() const;
  /// What robot i senses now, with the events since its last perception (they are cleared).
  Perception perceive(int i);
  /// One control interval: robots with failed[i] stop for good now; then each robot's actions
  /// (in robot order; refused ones are dropped, a refused bond breaks it), the reported modes,
  /// and the motion of the robots with moves[i].
  void step(const std::vector<Vec2>& command, const std::vector<char>& moves,
            const std::vector<GenericMode>& modes,
            const std::vector<std::vector<TeamAction>>& actions, const std::vector<char>& failed);
  bool done() const;
  TeamResult result() const;
  /// For pictures and markers.
  Vec2 position(int i) const;
  bool alive(int i) const;
  GenericMode mode(int i) const;
  int bond(int i) const;  ///< the partner a leader is bonded to (-1: none)
  Vec2 targetPosition(int t) const;
  bool targetReturned(int t) const;
  int targetCarrier(int t) const;
  int refused() const { return refused_; }  ///< actions refused so far

 private:
  TeamScenario scenario_;
  detail::Impl* impl_;
  std::vector<Perception> events_;
  int refused_ = 0;
};

}  // namespace team
}  // namespace harmonic_nav
