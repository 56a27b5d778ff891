// HelpNego (seed 002, Sec. 4): the negotiation that recruits one helper for a big target, as a
// pure state machine per robot. Nothing but its messages and the clock enters; the caller (the
// simulator, or a ROS node) carries the messages and says when the robot holds a big target, is
// free to help, bonded or done.
//
//   initiator (holds big target t):  Initiate(t) -> collects Reply(cost) for reply_window ->
//              Award(best: lowest cost, then lowest id) repeated until Accept -> waits for the
//              bond -> Release after delivery. A Decline, no Accept within accept_timeout or no
//              bond within arrive_timeout: that robot is released and the session starts again
//              without it for exclude_time.
//   candidate (free robot that heard an Initiate): Reply once per session, keeps searching;
//              Award to it -> helper (Accept); Award to another, Release, or nothing within
//              candidate_timeout -> free.
//   helper:    goes to t; Award from another initiator -> Decline; Release -> free.
//
// One helper per target: an initiator awards one robot at a time and a robot helps one target
// at a time (it declines every other award). No deadlock when two robots hold big targets at
// once: initiates carry a priority (when the session began, then the robot id; smaller is
// first); an initiator with no reply and no awardee that hears a prior initiate yields (drops
// its target, which stays found for later) and answers it, so the first session always finds
// its helper while there is a free robot. Messages may be lost or repeated: every one is
// resent until its answer is seen and handled idempotently.
// ROS-free.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace harmonic_nav {
namespace team {

enum class NegoKind : std::uint8_t { kInitiate, kReply, kAward, kAccept, kDecline, kRelease };
const char* toString(NegoKind k);

struct NegoMessage {
  NegoKind kind = NegoKind::kInitiate;
  int from = -1;
  int to = -1;                ///< -1: everyone (Initiate); else the one it is for
  int target = -1;            ///< the big target
  int initiator = -1;         ///< the robot that holds it
  std::int64_t priority = 0;  ///< Initiate / Award: the session's priority (smaller first)
  double cost = 0.0;          ///< Reply: the helper's distance to the target [m]
  double x = 0.0, y = 0.0;    ///< where the target is [m] (from the initiator's session)
};

struct HelpNegoOptions {
  double reply_window = 0.5;       ///< [s] replies collected before the award, > 0
  double resend_period = 0.5;      ///< [s] Initiate / Award / Accept repeated this often, > 0
  double accept_timeout = 3.0;     ///< [s] awardee silent this long: released, > 0
  double arrive_timeout = 60.0;    ///< [s] awardee not bonded within this: released, > 0
  double candidate_timeout = 4.0;  ///< [s] no award this long after a reply: free again, > 0
  double exclude_time = 10.0;      ///< [s] a released robot is not awarded again this long, >= 0
  /// Throws harmonic_nav::InputError naming the key and value.
  void validate() const;
};

enum class NegoRole : std::uint8_t { kFree, kInitiator, kCandidate, kHelper };
const char* toString(NegoRole r);

class HelpNego {
 public:
  /// cost(initiate) is this robot's distance to the initiate's target [m] (+inf: cannot help).
  using CostFn = std::function<double(const NegoMessage& initiate)>;

  HelpNego(int self, HelpNegoOptions options = {});
  int self() const { return self_; }
  NegoRole role() const { return role_; }
  int target() const { return target_; }       ///< the big target of the session (-1: none)
  int partner() const { return partner_; }     ///< initiator's awardee / helper's initiator
  bool accepted() const { return accepted_; }  ///< initiator: its awardee has accepted
  std::int64_t priority() const { return priority_; }
  double targetX() const { return x_; }  ///< the session's target position [m]
  double targetY() const { return y_; }

  /// This robot holds big target `target` and needs a helper; `step` is its control step
  /// (the priority is step * 4096 + id). A running session for the same target is kept.
  void initiate(int target, double x, double y, double now, std::int64_t step);
  /// The session ends: bonded pair delivered, or the caller gives up. An initiator releases
  /// its awardee; a helper or candidate just goes free. Returns the messages to send.
  std::vector<NegoMessage> release(double now);
  /// The partner failed (a teammate heard from no more): the session ends without messages.
  void partnerLost();
  /// Teammate `robot` is taken as failed: an initiator whose awardee it is starts again without
  /// it; a candidate or helper of its session goes free (takeDropped()).
  void lost(int robot, double now);
  /// An incoming message; `free` says whether this robot may take up a new session (not
  /// carrying, not holding a target). Returns the answers to send now.
  std::vector<NegoMessage> receive(const NegoMessage& m, double now, bool free, const CostFn& cost);
  /// Periodic work: awards, resends, timeouts. Returns the messages to send.
  std::vector<NegoMessage> tick(double now);
  /// True once after this robot yielded its own session to a prior initiate (the caller
  /// switches AssignmentInitiate -> AssignmentReply and puts the target back).
  bool takeYielded();
  /// True once after a candidate or helper session ended without a bond.
  bool takeDropped();

 private:
  NegoMessage make(NegoKind k, int to) const;
  void becomeFree(bool dropped);
  void restartSession(double now);

  int self_;
  HelpNegoOptions o_;
  NegoRole role_ = NegoRole::kFree;
  int target_ = -1, partner_ = -1;
  std::int64_t priority_ = 0;
  double x_ = 0.0, y_ = 0.0;
  double since_ = 0.0, last_send_ = -1e9, award_time_ = 0.0;
  bool accepted_ = false, yielded_ = false, dropped_ = false;
  std::map<int, double> replies_;   ///< initiator: robot -> cost in this window
  std::map<int, double> excluded_;  ///< initiator: robot -> excluded until
};

}  // namespace team
}  // namespace harmonic_nav
