// move_base's recovery logic without ROS: a state machine fed with what the planner and the
// controller did, that says when a recovery behaviour is due, which one, and when the goal is
// to be aborted (move_base's executeCycle: PLANNING -> CONTROLLING -> CLEARING).
//
//   - planner failure: a plan not found for planner_patience since the last valid one (or more
//     than max_planning_retries failures in a row) -> recovery, trigger kPlanning;
//   - controller failure: no valid command for controller_patience since the last one, or the
//     controller giving up (the local window's no-progress timeout) -> trigger kControlling;
//   - oscillation: the robot did not move oscillation_distance for oscillation_timeout while
//     controlling (0: off) -> trigger kOscillation.
// The behaviours run in the configured order (move_base's default: conservative_reset,
// rotate_recovery, aggressive_reset, rotate_recovery, the rotations only when
// clearing_rotation_allowed). After each one the planning patience starts again; a valid plan
// (command, movement) resets the list when the last recovery was due to the planner (the
// controller, an oscillation), as move_base does. When the list is used up (or recoveries are
// off) the goal is aborted with move_base's reason and the last failure.
//
//   RecoveryMachine m(options);
//   m.start(t, x, y);                       // a new goal
//   m.planFailed(t, why); m.planFound(t); m.controlFound(t); m.controlFailed(t, why); m.pose(t, x,
//   y); RecoveryDecision d = m.next(t);         // kRecover: run d.behavior, then m.recovered(t)
#pragma once

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace harmonic_nav {
namespace navigation {

enum class RecoveryKind {
  kClearCostmap,  ///< clear_costmap_recovery/ClearCostmapRecovery: hits outside a square are freed
  kRotate,        ///< rotate_recovery/RotateRecovery: one turn in place (the laser clears)
};
inline const char* toString(RecoveryKind k) {
  return k == RecoveryKind::kRotate ? "rotate" : "clear_costmap";
}

struct RecoveryBehavior {
  std::string name;  ///< as move_base's recovery_behaviors list names it
  RecoveryKind kind = RecoveryKind::kClearCostmap;
  /// [m] kClearCostmap: the laser hits outside the square of this side centred on the robot are
  /// cleared (ClearCostmapRecovery's reset_distance); 0 clears them all.
  double reset_distance = 3.0;
};

/// move_base's loadDefaultRecoveryBehaviors(): conservative_reset (reset_distance
/// conservative_reset_dist), rotate_recovery, aggressive_reset (aggressive_reset_dist, move_base's
/// 4 x the circumscribed radius), rotate_recovery; without the rotations when
/// clearing_rotation_allowed is false.
inline std::vector<RecoveryBehavior> defaultRecoveryBehaviors(
    double conservative_reset_dist = 3.0, double aggressive_reset_dist = 0.8,
    bool clearing_rotation_allowed = true) {
  std::vector<RecoveryBehavior> b;
  b.push_back({"conservative_reset", RecoveryKind::kClearCostmap, conservative_reset_dist});
  if (clearing_rotation_allowed) b.push_back({"rotate_recovery", RecoveryKind::kRotate, 0.0});
  b.push_back({"aggressive_reset", RecoveryKind::kClearCostmap, aggressive_reset_dist});
  if (clearing_rotation_allowed) b.push_back({"rotate_recovery", RecoveryKind::kRotate, 0.0});
  return b;
}

enum class RecoveryTrigger { kNone, kPlanning, kControlling, kOscillation };
inline const char* toString(RecoveryTrigger t) {
  switch (t) {
    case RecoveryTrigger::kNone:
      return "none";
    case RecoveryTrigger::kPlanning:
      return "planning";
    case RecoveryTrigger::kControlling:
      return "controlling";
    case RecoveryTrigger::kOscillation:
      return "oscillation";
  }
  return "?";
}

struct RecoveryOptions {
  bool enabled = true;                ///< move_base's recovery_behavior_enabled
  double planner_patience = 5.0;      ///< [s] >= 0
  double controller_patience = 15.0;  ///< [s] >= 0
  int max_planning_retries = -1;      ///< failures in a row before a recovery; -1 = no limit
  double oscillation_timeout = 0.0;   ///< [s] >= 0, 0 = no oscillation check
  double oscillation_distance = 0.5;  ///< [m] > 0
  std::vector<RecoveryBehavior> behaviors = defaultRecoveryBehaviors();

  /// Throws std::invalid_argument naming the field and its value.
  void validate() const {
    auto bad = [](const std::string& f, double v, const std::string& why) {
      std::ostringstream s;
      s << "RecoveryOptions." << f << " " << why << " (got " << v << ")";
      throw std::invalid_argument(s.str());
    };
    auto nonneg = [&](const char* f, double v) {
      if (!(v >= 0.0) || !std::isfinite(v)) bad(f, v, "must be finite and >= 0 [s]");
    };
    nonneg("planner_patience", planner_patience);
    nonneg("controller_patience", controller_patience);
    nonneg("oscillation_timeout", oscillation_timeout);
    if (!(oscillation_distance > 0.0) || !std::isfinite(oscillation_distance))
      bad("oscillation_distance", oscillation_distance, "must be finite and > 0 [m]");
    if (max_planning_retries < -1)
      bad("max_planning_retries", max_planning_retries, "must be >= -1");
    for (std::size_t i = 0; i < behaviors.size(); ++i) {
      const RecoveryBehavior& b = behaviors[i];
      if (b.name.empty()) bad("behaviors[" + std::to_string(i) + "].name", 0, "must not be empty");
      if (!(b.reset_distance >= 0.0) || !std::isfinite(b.reset_distance))
        bad("behaviors[" + std::to_string(i) + "].reset_distance", b.reset_distance,
            "must be finite and >= 0 [m]");
    }
  }
};

struct RecoveryDecision {
  enum class Action { kContinue, kRecover, kAbort };
  Action action = Action::kContinue;
  RecoveryBehavior behavior;  ///< kRecover: the one to run
  int number = 0;             ///< kRecover: 1-based place of the behaviour in the list
  int total = 0;              ///< the list's length
  RecoveryTrigger trigger = RecoveryTrigger::kNone;
  std::string
      reason;  ///< kRecover / kAbort: what led to it (the abort reason is move_base's text + why)
};

class RecoveryMachine {
 public:
  explicit RecoveryMachine(const RecoveryOptions& options = {}) : options_(options) {
    options_.validate();
  }
  const RecoveryOptions& options() const { return options_; }
  void setOptions(const RecoveryOptions& o) {
    o.validate();
    options_ = o;
  }

  /// A new goal at time t [s], the robot at (x, y): the list starts from its first behaviour.
  void start(double t, double x, double y) {
    state_ = State::kPlanning;
    trigger_ = RecoveryTrigger::kPlanning;  // as move_base's executeCb
    index_ = 0;
    retries_ = 0;
    last_plan_ = last_control_ = last_osc_ = t;
    osc_x_ = x, osc_y_ = y;
    why_.clear();
    ran_.clear();
  }
  void planFound(double t) {
    if (state_ == State::kRecovering || state_ == State::kIdle) return;
    last_plan_ = t;
    retries_ = 0;
    if (state_ == State::kPlanning) state_ = State::kControlling;
    if (trigger_ == RecoveryTrigger::kPlanning) index_ = 0;
  }
  void planFailed(double t, const std::string& why) {
    if (state_ == State::kRecovering || state_ == State::kIdle || state_ == State::kClearing)
      return;
    ++retries_;
    state_ = State::kPlanning;
    const bool out_of_retries =
        options_.max_planning_retries >= 0 && retries_ > options_.max_planning_retries;
    if (t > last_plan_ + options_.planner_patience || out_of_retries)
      due(RecoveryTrigger::kPlanning, why);
  }
  void controlFound(double t) {
    if (state_ != State::kControlling) return;
    last_control_ = t;
    if (trigger_ == RecoveryTrigger::kControlling) index_ = 0;
  }
  /// No valid command this cycle: a recovery once controller_patience has passed since the last.
  void controlFailed(double t, const std::string& why) {
    if (state_ != State::kControlling) return;
    if (t > last_control_ + options_.controller_patience) due(RecoveryTrigger::kControlling, why);
  }
  /// The controller gave up on the goal (no progress for its own timeout): a recovery now.
  void controlAbandoned(double /*t*/, const std::string& why) {
    if (state_ == State::kControlling || state_ == State::kPlanning)
      due(RecoveryTrigger::kControlling, why);
  }
  /// The robot's position at t: movement of oscillation_distance resets the oscillation timer.
  void pose(double t, double x, double y) {
    if (state_ == State::kIdle || state_ == State::kRecovering) return;
    if (std::hypot(x - osc_x_, y - osc_y_) >= options_.oscillation_distance) {
      last_osc_ = t;
      osc_x_ = x, osc_y_ = y;
      if (trigger_ == RecoveryTrigger::kOscillation) index_ = 0;
    }
    if (state_ == State::kControlling && options_.oscillation_timeout > 0.0 &&
        t > last_osc_ + options_.oscillation_timeout) {
      std::ostringstream s;
      s << "moved less than " << options_.oscillation_distance << " m in "
        << options_.oscillation_timeout << " s";
      due(RecoveryTrigger::kOscillation, s.str());
    }
  }

  /// What to do now: continue, run a recovery (then call recovered()), or abort.
  RecoveryDecision next(double /*t*/) {
    RecoveryDecision d;
    d.total = static_cast<int>(options_.behaviors.size());
    d.trigger = trigger_;
    if (state_ != State::kClearing) return d;
    d.reason = why_;
    if (options_.enabled && index_ < options_.behaviors.size()) {
      d.action = RecoveryDecision::Action::kRecover;
      d.behavior = options_.behaviors[index_];
      d.number = static_cast<int>(index_) + 1;
      ran_.push_back(d.behavior.name);
      ++index_;
      state_ = State::kRecovering;
      return d;
    }
    d.action = RecoveryDecision::Action::kAbort;
    switch (trigger_) {
      case RecoveryTrigger::kControlling:
        d.reason = "Failed to find a valid control.";
        break;
      case RecoveryTrigger::kOscillation:
        d.reason = "Robot is oscillating.";
        break;
      default:
        d.reason = "Failed to find a valid plan.";
        break;
    }
    d.reason += options_.enabled && !options_.behaviors.empty()
                    ? " Even after executing recovery behaviors."
                    : " Recovery behaviors are off.";
    if (!ran_.empty()) {
      d.reason += " Ran:";
      for (std::size_t i = 0; i < ran_.size(); ++i) d.reason += (i ? ", " : " ") + ran_[i];
      d.reason += ".";
    }
    if (!why_.empty()) d.reason += " Last failure: " + why_;
    state_ = State::kIdle;
    return d;
  }
  /// The recovery behaviour returned by next() has run (at t): back to planning, with the
  /// planner's patience and the oscillation timer started again (as move_base).
  void recovered(double t) {
    if (state_ != State::kRecovering) return;
    last_osc_ = t;
    last_plan_ = t;
    retries_ = 0;
    state_ = State::kPlanning;
  }

  /// The behaviours run for this goal so far, in order.
  const std::vector<std::string>& ran() const { return ran_; }
  RecoveryTrigger trigger() const { return trigger_; }
  bool recovering() const { return state_ == State::kRecovering; }

 private:
  enum class State { kIdle, kPlanning, kControlling, kClearing, kRecovering };
  void due(RecoveryTrigger trigger, const std::string& why) {
    state_ = State::kClearing;
    trigger_ = trigger;
    why_ = why;
  }

  RecoveryOptions options_;
  State state_ = State::kIdle;
  RecoveryTrigger trigger_ = RecoveryTrigger::kNone;
  std::size_t index_ = 0;
  int retries_ = 0;
  double last_plan_ = 0.0, last_control_ = 0.0, last_osc_ = 0.0;
  double osc_x_ = 0.0, osc_y_ = 0.0;
  std::string why_;
  std::vector<std::string> ran_;
};

}  // namespace navigation
}  // namespace harmonic_nav
