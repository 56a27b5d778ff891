// The decision-making layer's modes (seed 002, Sec. 4.1): five generic modes and the events that
// switch between them, as a pure function, and the specific modes that make the switching graph
// acyclic.
//
//   Search              attracted to unsearched sectors (and to a found target to collect)
//   AssignmentInitiate  holds a big target; HelpNego recruits a helper; waits for it
//   AssignmentReply     replied to a teammate's initiate; keeps searching until awarded, then
//                       goes to that big target
//   TransportSObject    carries a small target to the goal
//   TransportBObject    bonded with a teammate to a big target, carried to the goal
//
// Specific modes. The seed makes the graph acyclic by counting unsearched sectors, found
// obstacles and found targets. Those three alone allow a cycle with equal counts (Search ->
// TransportSObject -> Search after a delivery changes none of them), so two more counters that
// the switching events raise are part of a specific mode here: targets this robot has finished
// (delivered) and negotiation sessions it has closed. Every switch raises the key
//   (finished, sessions, found targets, found obstacles, searched sectors, generic rank)
// lexicographically (the rank orders Search < Initiate < Reply < TransportS < TransportB), and
// the knowledge counts never fall (the KBase only grows), so no path of switches returns to a
// specific mode: test/core/test_team.cpp checks it on random event sequences and on the
// simulator's recorded switches.
// Header-only; ROS-free.
#pragma once

#include <cstdint>
#include <optional>
#include <tuple>

namespace harmonic_nav {
namespace team {

enum class GenericMode : std::uint8_t {
  kSearch = 0,
  kAssignmentInitiate = 1,
  kAssignmentReply = 2,
  kTransportSObject = 3,
  kTransportBObject = 4,
};
constexpr int kGenericModes = 5;

inline const char* toString(GenericMode m) {
  switch (m) {
    case GenericMode::kSearch:
      return "Search";
    case GenericMode::kAssignmentInitiate:
      return "AssignmentInitiate";
    case GenericMode::kAssignmentReply:
      return "AssignmentReply";
    case GenericMode::kTransportSObject:
      return "TransportSObject";
    case GenericMode::kTransportBObject:
      return "TransportBObject";
  }
  return "?";
}

enum class ModeEvent : std::uint8_t {
  kPickedSmall,    ///< Search -> TransportSObject
  kReachedBig,     ///< Search -> AssignmentInitiate (holds a big target)
  kHeardInitiate,  ///< Search -> AssignmentReply (replied to an initiate)
  kYielded,        ///< AssignmentInitiate -> AssignmentReply (a prior initiate won; session++)
  kBonded,         ///< AssignmentInitiate or AssignmentReply -> TransportBObject
  kNotAwarded,     ///< AssignmentReply -> Search (award elsewhere, release, timeout; session++)
  kDelivered,      ///< TransportSObject or TransportBObject -> Search (finished++)
  kPartnerLost,    ///< TransportBObject, or AssignmentReply at the target -> AssignmentInitiate
                   ///< (the other robot failed; this one holds the target; session++)
};
const char* toString(ModeEvent e);

/// The switching state of one robot: its generic mode and the two counters its switches raise.
struct ModeState {
  GenericMode mode = GenericMode::kSearch;
  std::uint32_t finished = 0;  ///< targets this robot delivered
  std::uint32_t sessions = 0;  ///< negotiation sessions it closed
  bool operator==(const ModeState& o) const {
    return mode == o.mode && finished == o.finished && sessions == o.sessions;
  }
};

/// The switch an event causes in a state, or nothing when the event does not apply there.
inline std::optional<ModeState> switchMode(const ModeState& s, ModeEvent e) {
  ModeState n = s;
  using G = GenericMode;
  switch (e) {
    case ModeEvent::kPickedSmall:
      if (s.mode != G::kSearch) return std::nullopt;
      n.mode = G::kTransportSObject;
      return n;
    case ModeEvent::kReachedBig:
      if (s.mode != G::kSearch) return std::nullopt;
      n.mode = G::kAssignmentInitiate;
      return n;
    case ModeEvent::kHeardInitiate:
      if (s.mode != G::kSearch) return std::nullopt;
      n.mode = G::kAssignmentReply;
      return n;
    case ModeEvent::kYielded:
      if (s.mode != G::kAssignmentInitiate) return std::nullopt;
      n.mode = G::kAssignmentReply;
      ++n.sessions;
      return n;
    case ModeEvent::kBonded:
      if (s.mode != G::kAssignmentInitiate && s.mode != G::kAssignmentReply) return std::nullopt;
      n.mode = G::kTransportBObject;
      return n;
    case ModeEvent::kNotAwarded:
      if (s.mode != G::kAssignmentReply) return std::nullopt;
      n.mode = G::kSearch;
      ++n.sessions;
      return n;
    case ModeEvent::kDelivered:
      if (s.mode != G::kTransportSObject && s.mode != G::kTransportBObject) return std::nullopt;
      n.mode = G::kSearch;
      ++n.finished;
      return n;
    case ModeEvent::kPartnerLost:
      if (s.mode != G::kTransportBObject && s.mode != G::kAssignmentReply) return std::nullopt;
      n.mode = G::kAssignmentInitiate;
      ++n.sessions;
      return n;
  }
  return std::nullopt;
}

/// A specific mode: the generic mode, the switch counters and the knowledge counts.
struct SpecificMode {
  ModeState state;
  int unsearched = 0;  ///< sectors not yet searched
  int obstacles = 0;   ///< obstacles found
  int targets = 0;     ///< targets found
  /// The order every switch raises (see the file comment).
  auto key() const {
    return std::make_tuple(state.finished, state.sessions, targets, obstacles, -unsearched,
                           static_cast<int>(state.mode));
  }
  bool operator<(const SpecificMode& o) const { return key() < o.key(); }
  bool operator==(const SpecificMode& o) const { return key() == o.key(); }
};

inline const char* toString(ModeEvent e) {
  switch (e) {
    case ModeEvent::kPickedSmall:
      return "picked_small";
    case ModeEvent::kReachedBig:
      return "reached_big";
    case ModeEvent::kHeardInitiate:
      return "heard_initiate";
    case ModeEvent::kYielded:
      return "yielded";
    case ModeEvent::kBonded:
      return "bonded";
    case ModeEvent::kNotAwarded:
      return "not_awarded";
    case ModeEvent::kDelivered:
      return "delivered";
    case ModeEvent::kPartnerLost:
      return "partner_lost";
  }
  return "?";
}

}  // namespace team
}  // namespace harmonic_nav
