// The knowledge base of one team robot (seed 002, McIsaac, Ren & Huang 2003, Sec. 4): its own map
// of searched sectors, the obstacles and targets found, the targets' states and the teammates'
// last poses. Local sensing and ShareInfo messages from teammates enter the same way, through
// merge(), and "no distinction is made between them during motion planning".
//
// merge() is a join: every part is a grow-only set or a register whose value only moves up a
// total order, so merging is idempotent (m; m == m), commutative (a; b == b; a) and associative.
// Whatever order and however often the channel delivers the same messages, every receiver ends
// with the same KBase (test/core/test_team.cpp checks this on random permutations and
// duplications). The parts:
//   searched     sector ids (grow-only set)
//   obstacles    id -> disc (the seed's superscribed circle), immutable facts (grow-only map)
//   targets      id -> position and size, immutable facts (grow-only map)
//   target state id -> last-writer-wins register ordered by (returned, stamp, writer, content):
//                a returned target stays returned whatever arrives later
//   teammates    robot -> pose register ordered by (stamp, content)
// Header-only; standard library and Eigen only. ROS-free.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <map>
#include <set>
#include <tuple>

namespace harmonic_nav {
namespace team {

using Vec2 = Eigen::Vector2d;

struct ObstacleInfo {
  Vec2 centre = Vec2::Zero();
  double radius = 0.0;  ///< [m] superscribed circle
  bool operator==(const ObstacleInfo& o) const { return centre == o.centre && radius == o.radius; }
};

struct TargetInfo {
  Vec2 position = Vec2::Zero();  ///< where it was found [m]
  bool big = false;              ///< needs two robots
  bool operator==(const TargetInfo& o) const { return position == o.position && big == o.big; }
};

enum class TargetPhase : std::uint8_t { kFound = 0, kClaimed = 1, kCarried = 2, kReturned = 3 };
const char* toString(TargetPhase p);

/// A target's state: who claimed or carries it, and where it is now.
struct TargetState {
  TargetPhase phase = TargetPhase::kFound;
  int robot = -1;                ///< claimer / carrier (-1: none)
  int helper = -1;               ///< the second carrier of a big target (-1: none)
  Vec2 position = Vec2::Zero();  ///< [m] last known position
  std::int64_t stamp = 0;        ///< the writer's logical time (its control step)
  int writer = -1;               ///< robot that wrote this value
  auto key() const {
    return std::make_tuple(phase == TargetPhase::kReturned, stamp, writer, static_cast<int>(phase),
                           robot, helper, position.x(), position.y());
  }
  bool operator==(const TargetState& o) const { return key() == o.key(); }
};

/// A teammate's pose as last heard.
struct PoseEntry {
  std::int64_t stamp = 0;  ///< its control step
  Vec2 position = Vec2::Zero();
  int mode = 0;  ///< its generic mode (team/modes.hpp), for pictures and priorities
  auto key() const { return std::make_tuple(stamp, position.x(), position.y(), mode); }
  bool operator==(const PoseEntry& o) const { return key() == o.key(); }
};

/// The knowledge base, and also the payload of a ShareInfo message (the entries to merge).
struct KBase {
  std::set<int> searched;
  std::map<int, ObstacleInfo> obstacles;
  std::map<int, TargetInfo> targets;
  std::map<int, TargetState> states;
  std::map<int, PoseEntry> teammates;

  /// The join of this and `in` (idempotent, commutative, associative). Returns true when
  /// anything changed.
  bool merge(const KBase& in) {
    bool changed = false;
    for (int s : in.searched) changed |= searched.insert(s).second;
    for (const auto& o : in.obstacles) changed |= obstacles.insert(o).second;
    for (const auto& t : in.targets) changed |= targets.insert(t).second;
    for (const auto& s : in.states) changed |= raise(states, s.first, s.second);
    for (const auto& p : in.teammates) changed |= raise(teammates, p.first, p.second);
    return changed;
  }
  /// Sets a target's state when it is above the one held (local writes go through here too).
  bool setState(int id, const TargetState& s) { return raise(states, id, s); }
  bool setPose(int robot, const PoseEntry& p) { return raise(teammates, robot, p); }
  /// The state of a known target (kFound at its found position when none was written).
  TargetState state(int id) const {
    const auto it = states.find(id);
    if (it != states.end()) return it->second;
    TargetState s;
    const auto t = targets.find(id);
    if (t != targets.end()) s.position = t->second.position;
    return s;
  }
  int returned() const {
    int n = 0;
    for (const auto& s : states) n += s.second.phase == TargetPhase::kReturned;
    return n;
  }
  bool empty() const {
    return searched.empty() && obstacles.empty() && targets.empty() && states.empty() &&
           teammates.empty();
  }
  bool operator==(const KBase& o) const {
    return searched == o.searched && obstacles == o.obstacles && targets == o.targets &&
           states == o.states && teammates == o.teammates;
  }
  bool operator!=(const KBase& o) const { return !(*this == o); }

 private:
  template <class Map, class V>
  static bool raise(Map& m, int id, const V& v) {
    auto it = m.find(id);
    if (it == m.end()) {
      m.emplace(id, v);
      return true;
    }
    if (it->second.key() < v.key()) {
      it->second = v;
      return true;
    }
    return false;
  }
};

inline const char* toString(TargetPhase p) {
  switch (p) {
    case TargetPhase::kFound:
      return "found";
    case TargetPhase::kClaimed:
      return "claimed";
    case TargetPhase::kCarried:
      return "carried";
    case TargetPhase::kReturned:
      return "returned";
  }
  return "?";
}

}  // namespace team
}  // namespace harmonic_nav
