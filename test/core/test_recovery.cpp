// move_base's recovery logic (core/navigation/recovery.hpp) against move_base's documented
// behaviour (move_base's wiki page and its executeCycle): the default list and its order, the
// planner's patience and retries, the controller's patience, oscillation, the list starting
// again after a valid plan / command / movement, the abort reasons, and the options' checks.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "harmonic_nav/core/navigation/recovery.hpp"

using namespace harmonic_nav::navigation;
using Action = RecoveryDecision::Action;

namespace {
std::vector<std::string> names(const std::vector<RecoveryBehavior>& b) {
  std::vector<std::string> n;
  for (const auto& x : b) n.push_back(x.name);
  return n;
}
// Feeds planner failures every 0.1 s from t until the machine asks for something; returns it
// and the time it came.
RecoveryDecision failPlanningUntilDecision(RecoveryMachine& m, double& t) {
  for (int i = 0; i < 100000; ++i, t += 0.1) {
    m.planFailed(t, "no path");
    const RecoveryDecision d = m.next(t);
    if (d.action != Action::kContinue) return d;
  }
  return RecoveryDecision{};
}
}  // namespace

TEST(Recovery, DefaultListIsMoveBasesOrder) {
  // move_base: conservative_reset, rotate_recovery, aggressive_reset, rotate_recovery.
  const auto b = defaultRecoveryBehaviors(3.0, 0.8, true);
  EXPECT_EQ(names(b), (std::vector<std::string>{"conservative_reset", "rotate_recovery",
                                                "aggressive_reset", "rotate_recovery"}));
  EXPECT_EQ(b[0].kind, RecoveryKind::kClearCostmap);
  EXPECT_DOUBLE_EQ(b[0].reset_distance, 3.0);
  EXPECT_EQ(b[1].kind, RecoveryKind::kRotate);
  EXPECT_DOUBLE_EQ(b[2].reset_distance, 0.8);
  // clearing_rotation_allowed false: the two resets only.
  EXPECT_EQ(names(defaultRecoveryBehaviors(3.0, 0.8, false)),
            (std::vector<std::string>{"conservative_reset", "aggressive_reset"}));
  EXPECT_EQ(names(RecoveryOptions{}.behaviors), names(b));
}

TEST(Recovery, PlannerFailuresRunTheListInOrderThenAbort) {
  RecoveryOptions o;
  o.planner_patience = 5.0;
  RecoveryMachine m(o);
  double t = 0.0;
  m.start(t, 0.0, 0.0);
  std::vector<std::string> ran;
  std::vector<double> when;
  for (int k = 0; k < 4; ++k) {
    const RecoveryDecision d = failPlanningUntilDecision(m, t);
    ASSERT_EQ(d.action, Action::kRecover) << k;
    EXPECT_EQ(d.trigger, RecoveryTrigger::kPlanning);
    EXPECT_EQ(d.number, k + 1);
    EXPECT_EQ(d.total, 4);
    EXPECT_EQ(d.reason, "no path");
    ran.push_back(d.behavior.name);
    when.push_back(t);
    // Nothing more is asked while the behaviour runs; then the patience starts again.
    m.planFailed(t + 1.0, "no path");
    EXPECT_EQ(m.next(t + 1.0).action, Action::kContinue);
    t += 2.0;  // the behaviour took 2 s
    m.recovered(t);
  }
  EXPECT_EQ(ran, names(o.behaviors));
  // Each recovery after the planner's patience: the first past 5 s, the next 5 s after the
  // previous one ended.
  EXPECT_NEAR(when[0], 5.05, 0.06);
  for (int k = 1; k < 4; ++k) EXPECT_NEAR(when[k] - (when[k - 1] + 2.0), 5.1, 0.15) << k;
  const RecoveryDecision d = failPlanningUntilDecision(m, t);
  ASSERT_EQ(d.action, Action::kAbort);
  EXPECT_NE(d.reason.find("Failed to find a valid plan. Even after executing recovery behaviors."),
            std::string::npos)
      << d.reason;
  EXPECT_NE(d.reason.find("conservative_reset, rotate_recovery, aggressive_reset, rotate_recovery"),
            std::string::npos)
      << d.reason;
  EXPECT_NE(d.reason.find("no path"), std::string::npos);
  EXPECT_EQ(m.ran().size(), 4u);
  // Aborted: nothing more until a new goal.
  m.planFailed(t + 100.0, "no path");
  EXPECT_EQ(m.next(t + 100.0).action, Action::kContinue);
  m.start(t + 101.0, 0.0, 0.0);
  EXPECT_TRUE(m.ran().empty());
}

TEST(Recovery, AValidPlanStartsThePlanningListAgain) {
  RecoveryMachine m;
  double t = 0.0;
  m.start(t, 0.0, 0.0);
  RecoveryDecision d = failPlanningUntilDecision(m, t);
  ASSERT_EQ(d.behavior.name, "conservative_reset");
  m.recovered(t);
  m.planFound(t + 0.5);  // it worked
  t += 1.0;
  d = failPlanningUntilDecision(m, t);
  EXPECT_EQ(d.behavior.name, "conservative_reset");  // from the first again
  EXPECT_NEAR(t, 0.5 + 5.1 + 5.0, 0.15);             // patience from the valid plan at 5.6
}

TEST(Recovery, MaxPlanningRetriesEndsThePatienceEarly) {
  RecoveryOptions o;
  o.planner_patience = 100.0;
  o.max_planning_retries = 2;
  RecoveryMachine m(o);
  m.start(0.0, 0.0, 0.0);
  m.planFailed(0.1, "a");
  m.planFailed(0.2, "b");
  EXPECT_EQ(m.next(0.2).action, Action::kContinue);  // 2 failures: not more than 2
  m.planFailed(0.3, "c");
  const RecoveryDecision d = m.next(0.3);
  EXPECT_EQ(d.action, Action::kRecover);
  EXPECT_EQ(d.reason, "c");
}

TEST(Recovery, ControllerPatienceAndGivingUp) {
  RecoveryOptions o;
  o.controller_patience = 15.0;
  RecoveryMachine m(o);
  m.start(0.0, 0.0, 0.0);
  m.planFound(0.5);
  m.controlFound(1.0);
  m.controlFailed(15.9, "field does not reach");
  EXPECT_EQ(m.next(15.9).action, Action::kContinue);
  m.controlFailed(16.1, "field does not reach");
  RecoveryDecision d = m.next(16.1);
  ASSERT_EQ(d.action, Action::kRecover);
  EXPECT_EQ(d.trigger, RecoveryTrigger::kControlling);
  EXPECT_EQ(d.behavior.name, "conservative_reset");
  m.recovered(17.0);
  // A valid plan does not restart a list the controller started; the controller's patience
  // is not restarted by a recovery either (move_base): the next failure asks for the next one.
  m.planFound(17.5);
  m.controlFailed(17.6, "still nothing");
  d = m.next(17.6);
  ASSERT_EQ(d.action, Action::kRecover);
  EXPECT_EQ(d.behavior.name, "rotate_recovery");
  m.recovered(24.0);
  m.planFound(24.1);
  m.controlFound(24.2);                           // a valid command: the list starts again
  m.controlAbandoned(30.0, "no progress: 15 s");  // the window's own timeout: at once
  d = m.next(30.0);
  ASSERT_EQ(d.action, Action::kRecover);
  EXPECT_EQ(d.behavior.name, "conservative_reset");
  EXPECT_EQ(d.reason, "no progress: 15 s");
}

TEST(Recovery, OscillationWhenTheRobotDoesNotMove) {
  RecoveryOptions o;
  o.oscillation_timeout = 10.0;
  o.oscillation_distance = 0.5;
  o.behaviors = defaultRecoveryBehaviors(3.0, 0.8, false);
  RecoveryMachine m(o);
  m.start(0.0, 0.0, 0.0);
  m.planFound(0.0);
  // Back and forth within 0.3 m for 9.9 s: nothing yet; moving 0.6 m restarts the timer.
  double t = 0.0;
  for (; t < 9.9; t += 0.1) {
    m.controlFound(t);
    m.pose(t, 0.3 * std::sin(t), 0.0);
    ASSERT_EQ(m.next(t).action, Action::kContinue) << t;
  }
  m.pose(t, 0.6, 0.0);  // 0.6 m from (0, 0): reset at t = 9.9
  for (t += 0.1; t < 19.85; t += 0.1) {
    m.pose(t, 0.6 + 0.2 * std::sin(t), 0.0);
    ASSERT_EQ(m.next(t).action, Action::kContinue) << t;
  }
  t = 20.0;
  m.pose(t, 0.6, 0.0);
  RecoveryDecision d = m.next(t);
  ASSERT_EQ(d.action, Action::kRecover);
  EXPECT_EQ(d.trigger, RecoveryTrigger::kOscillation);
  m.recovered(t);
  m.planFound(t);
  m.pose(31.0, 0.6, 0.0);
  d = m.next(31.0);
  ASSERT_EQ(d.action, Action::kRecover);
  EXPECT_EQ(d.behavior.name, "aggressive_reset");
  m.recovered(31.0);
  m.planFound(31.0);
  m.pose(42.0, 0.6, 0.0);
  d = m.next(42.0);
  ASSERT_EQ(d.action, Action::kAbort);
  EXPECT_NE(d.reason.find("Robot is oscillating. Even after executing recovery behaviors."),
            std::string::npos)
      << d.reason;
  // oscillation_timeout 0 (the default): never.
  RecoveryMachine off;
  off.start(0.0, 0.0, 0.0);
  off.planFound(0.0);
  off.controlFound(1000.0);
  off.pose(1000.0, 0.0, 0.0);
  EXPECT_EQ(off.next(1000.0).action, Action::kContinue);
}

TEST(Recovery, DisabledAbortsAfterThePatience) {
  RecoveryOptions o;
  o.enabled = false;
  o.planner_patience = 2.0;
  RecoveryMachine m(o);
  double t = 0.0;
  m.start(t, 0.0, 0.0);
  const RecoveryDecision d = failPlanningUntilDecision(m, t);
  ASSERT_EQ(d.action, Action::kAbort);
  EXPECT_NEAR(t, 2.05, 0.06);
  EXPECT_NE(d.reason.find("Failed to find a valid plan. Recovery behaviors are off."),
            std::string::npos)
      << d.reason;
}

TEST(Recovery, BadOptionsAreNamed) {
  RecoveryOptions o;
  o.planner_patience = -1.0;
  try {
    o.validate();
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("planner_patience"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("-1"), std::string::npos) << e.what();
  }
  RecoveryOptions r;
  r.behaviors[0].reset_distance = -2.0;
  EXPECT_THROW(r.validate(), std::invalid_argument);
  RecoveryOptions q;
  q.max_planning_retries = -2;
  EXPECT_THROW(RecoveryMachine{q}, std::invalid_argument);
  RecoveryOptions z;
  z.oscillation_distance = 0.0;
  EXPECT_THROW(z.validate(), std::invalid_argument);
}
