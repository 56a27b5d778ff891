// The descending cone, trajectory prepositions, the approach filter and the task command parser.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "harmonic_nav/core/fields/apf.hpp"
#include "harmonic_nav/core/cspace.hpp"
#include "harmonic_nav/core/fields/field.hpp"
#include "harmonic_nav/core/fields/grid_field.hpp"
#include "harmonic_nav/core/harmonic/solver.hpp"
#include "harmonic_nav/core/steering/approach.hpp"
#include "harmonic_nav/core/steering/rollout.hpp"

using namespace harmonic_nav;
using namespace harmonic_nav::steering;
using harmonic_nav::fields::FieldSample;
using harmonic_nav::fields::LambdaField;

namespace {

// The harmonic potential of a point goal in the plane, log |q - goal| (its level sets are circles:
// the open-space situation of seed 000's Fig. 5 and 6).
LambdaField pointGoalField(const Vec2& goal) {
  return LambdaField([goal](const Vec2& q) { return 0.5 * std::log((q - goal).squaredNorm()); },
                     [goal](const Vec2& q) { return Vec2((q - goal) / (q - goal).squaredNorm()); });
}

double finalHeading(const std::vector<Vec2>& path) {
  return headingOf(path.back() - path[path.size() - 2]);
}

}  // namespace

TEST(DescendingCone, EveryReturnedDirectionDescends) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1), a(-kPi, kPi);
  for (int i = 0; i < 5000; ++i) {
    const Vec2 g(u(rng), u(rng));
    const double margin = rad(1.0 + 40.0 * (i % 7) / 6.0);
    const DescendingCone c = descendingCone(g, margin);
    ASSERT_TRUE(c.valid);
    const double h = c.project(a(rng));
    EXPECT_TRUE(c.contains(h));
    // Directional derivative: at most -|g| sin(margin).
    EXPECT_LE(unitAt(h).dot(g), -g.norm() * std::sin(margin) + 1e-12);
    for (Preposition p : {Preposition::kN, Preposition::kSW, Preposition::kLeft,
                          Preposition::kRight, Preposition::kNone}) {
      BiasOptions bo;
      bo.cone_margin = margin;
      EXPECT_LT(biasedDirection(g, p, bo).dot(g), 0.0);
    }
  }
  // A direction already inside is returned unchanged; the edges lie half_angle either side.
  const DescendingCone c = descendingCone(Vec2(-1, 0), rad(10));  // steepest = East
  EXPECT_NEAR(c.project(rad(30)), rad(30), 1e-15);
  EXPECT_NEAR(c.project(rad(170)), rad(80), 1e-12);
  EXPECT_NEAR(c.project(rad(-120)), rad(-80), 1e-12);
  EXPECT_FALSE(descendingCone(Vec2::Zero(), 0.1).valid);
  EXPECT_THROW(descendingCone(Vec2(1, 0), rad(90)), std::invalid_argument);
}

TEST(Prepositions, HeadingsNamesAndNearest) {
  EXPECT_DOUBLE_EQ(compassHeading(Preposition::kE), 0.0);
  EXPECT_DOUBLE_EQ(compassHeading(Preposition::kN), kPi / 2);
  EXPECT_DOUBLE_EQ(compassHeading(Preposition::kSW), -3 * kPi / 4);
  EXPECT_THROW(compassHeading(Preposition::kLeft), std::invalid_argument);
  const auto all = compassPrepositions();
  ASSERT_EQ(all.size(), 8u);
  for (std::size_t i = 0; i < all.size(); ++i) {
    // Counter-clockwise, 45 degrees apart, and nearestCompass inverts compassHeading.
    EXPECT_NEAR(wrapAngle(compassHeading(all[i]) - i * kPi / 4), 0.0, 1e-12);
    EXPECT_EQ(nearestCompass(compassHeading(all[i]) + rad(20)), all[i]);
    EXPECT_EQ(parsePreposition(toString(all[i])), all[i]);
  }
  EXPECT_EQ(parsePreposition("north-east"), Preposition::kNE);
  EXPECT_EQ(parsePreposition("SouthWest"), Preposition::kSW);
  EXPECT_EQ(parsePreposition("left"), Preposition::kLeft);
  EXPECT_EQ(parsePreposition("steepest"), Preposition::kNone);
  try {
    parsePreposition("NNE");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'NNE'"), std::string::npos);
  }
  // Whole-path bias: the cone direction closest to the compass heading; LEFT is counter-clockwise.
  const Vec2 g(-1, 0);  // steepest East
  EXPECT_NEAR(headingOf(biasedDirection(g, Preposition::kNE)), kPi / 4, 1e-12);
  EXPECT_NEAR(headingOf(biasedDirection(g, Preposition::kW)), rad(80),
              1e-12);  // edge, default margin 10 deg
  EXPECT_NEAR(headingOf(biasedDirection(g, Preposition::kLeft)), rad(45), 1e-12);
  EXPECT_NEAR(headingOf(biasedDirection(g, Preposition::kRight)), rad(-45), 1e-12);
}

TEST(ApproachFilter, ReachesEveryCompassApproachWithinTenDegreesAndStaysInTheCone) {
  const Vec2 goal(0, 0);
  const LambdaField f = pointGoalField(goal);
  RolloutOptions o;
  o.step = 0.02;
  o.goal_tolerance = 0.08;
  o.max_steps = 5000;
  for (const Vec2& start : {Vec2(-3, 0.7), Vec2(0.5, -2.5), Vec2(2.2, 2.0)}) {
    double worst_plain = 0.0;
    for (Preposition p : compassPrepositions()) {
      const double theta = compassHeading(p);
      ApproachFilter af(goal, theta);
      int outside = 0;
      const RolloutResult r = rollout(f, start, goal, o, [&](const Vec2& q, const FieldSample& s) {
        const Vec2 d = af.direction(q, s.gradient, o.step);
        if (!(d.dot(s.gradient) < 0.0)) ++outside;
        return d;
      });
      ASSERT_EQ(r.status, RolloutStatus::kReached)
          << toString(p) << " from " << start.transpose() << ": " << r.summary();
      EXPECT_EQ(outside, 0);
      const double err = deg(wrapAngle(finalHeading(r.path) - theta));
      EXPECT_LE(std::abs(err), 10.0) << toString(p) << " from " << start.transpose();
      // Plain steepest descent arrives along the straight line from the start.
      const RolloutResult plain = rollout(f, start, goal, o);
      worst_plain =
          std::max(worst_plain, std::abs(deg(wrapAngle(finalHeading(plain.path) - theta))));
    }
    EXPECT_GT(worst_plain, 135.0);  // so the filter, not the field, sets the approach
  }
}

TEST(ApproachFilter, NoBiasOutsideOpenSpace) {
  const Vec2 goal(0, 0);
  const LambdaField f = pointGoalField(goal);
  // Open space only within 1.5 m of the goal (a sensor range, no occluders).
  ApproachFilter af(goal, compassHeading(Preposition::kN), ApproachOptions{},
                    lineOfSightOpenSpace(goal, 1.5, {}));
  RolloutOptions o;
  o.step = 0.02;
  o.goal_tolerance = 0.08;
  bool saw_bias = false;
  const RolloutResult r =
      rollout(f, Vec2(-4, 0), goal, o, [&](const Vec2& q, const FieldSample& s) {
        const Vec2 d = af.direction(q, s.gradient, o.step);
        if ((q - goal).norm() > 1.5 + 1e-9) {
          EXPECT_EQ(af.phase(), ApproachPhase::kNoBias);
          EXPECT_LE((d - steepestDescentDirection(s.gradient)).norm(), 1e-12);
        } else if (af.phase() != ApproachPhase::kNoBias) {
          saw_bias = true;
        }
        return d;
      });
  EXPECT_EQ(r.status, RolloutStatus::kReached);
  EXPECT_TRUE(saw_bias);
  EXPECT_LE(std::abs(deg(wrapAngle(finalHeading(r.path) - kPi / 2))), 10.0);
  // An occluder between robot and goal also means "not open space".
  const auto open = lineOfSightOpenSpace(
      goal, 10.0, [](const Vec2& q) { return !(q.x() > -1.1 && q.x() < -0.9); });
  EXPECT_FALSE(open(Vec2(-2, 0)));
  EXPECT_TRUE(open(Vec2(-0.5, 0.2)));
}

TEST(ApproachFilter, TurningRateIsLimitedByTheTurningRadius) {
  const Vec2 goal(0, 0);
  const LambdaField f = pointGoalField(goal);
  ApproachOptions ao;
  ao.turning_radius = 0.6;
  ApproachFilter af(goal, compassHeading(Preposition::kW), ao);
  const double step = 0.02;
  Vec2 q(-3, 0.4);
  double prev_bias = 0.0;
  bool have = false;
  for (int i = 0; i < 2000 && q.norm() > 0.08; ++i) {
    const ApproachPhase before = af.phase();
    const Vec2 d = af.direction(q, f.gradient(q), step);
    if (have && before != ApproachPhase::kOpposite && af.phase() != ApproachPhase::kOpposite &&
        before != ApproachPhase::kNoBias) {
      EXPECT_LE(std::abs(wrapAngle(af.bias() - prev_bias)), step / ao.turning_radius + 1e-12);
    }
    prev_bias = af.bias();
    have = true;
    q += step * d;
  }
  EXPECT_LE(q.norm(), 0.08);
  EXPECT_GT(af.phaseSteps()[static_cast<int>(ApproachPhase::kTurning)], 0);
  ApproachOptions bad;
  bad.turning_radius = 0;
  try {
    bad.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("turning_radius"), std::string::npos);
  }
}

TEST(ApproachFilter, WorksOnAnApfFieldToo) {
  // The filter takes any gradient: a conic APF well with a disc obstacle off to the side.
  fields::ApfOptions ao;
  ao.well = fields::WellKind::kConic;
  ao.repulsion.rho0 = 0.5;
  ao.repulsion.zeta = 0.05;
  const Vec2 goal(0, 0);
  const fields::ApfField f(goal, {fields::ConvexObstacle::disc(Vec2(0, 2.5), 0.3)}, ao);
  RolloutOptions o;
  o.step = 0.02;
  o.goal_tolerance = 0.08;
  ApproachFilter af(goal, compassHeading(Preposition::kS));
  const RolloutResult r = rollout(
      f, Vec2(-2.5, -0.5), goal, o,
      [&](const Vec2& q, const FieldSample& s) { return af.direction(q, s.gradient, o.step); },
      [&](const Vec2& q) { return f.clearance(q) > 0; });
  ASSERT_EQ(r.status, RolloutStatus::kReached) << r.summary();
  EXPECT_LE(std::abs(deg(wrapAngle(finalHeading(r.path) + kPi / 2))), 10.0);
}

TEST(TaskCommand, ParsesTheGrammar) {
  TaskCommand c = parseTaskCommand("goto 1.5,-2 NE 0.4");
  EXPECT_EQ(c.verb, "goto");
  EXPECT_DOUBLE_EQ(c.destination.x, 1.5);
  EXPECT_DOUBLE_EQ(c.destination.y, -2.0);
  EXPECT_TRUE(c.has_approach);
  EXPECT_EQ(c.direction, Preposition::kNE);
  EXPECT_DOUBLE_EQ(c.destination.yaw, kPi / 4);
  EXPECT_DOUBLE_EQ(c.speed, 0.4);

  c = parseTaskCommand("  GOTO 3,4  ");
  EXPECT_FALSE(c.has_approach);
  EXPECT_EQ(c.direction, Preposition::kNone);
  EXPECT_DOUBLE_EQ(c.speed, 0.0);

  c = parseTaskCommand("goto 3,4,90 fast");  // the yaw sets the approach
  EXPECT_TRUE(c.has_approach);
  EXPECT_NEAR(c.destination.yaw, kPi / 2, 1e-15);
  EXPECT_DOUBLE_EQ(c.speed, TaskSpeeds{}.fast);

  c = parseTaskCommand("goto 0,0 heading=-135 0.25m/s");
  EXPECT_NEAR(c.destination.yaw, -3 * kPi / 4, 1e-15);
  EXPECT_DOUBLE_EQ(c.speed, 0.25);

  c = parseTaskCommand("goto 0,0 left slow");
  EXPECT_EQ(c.direction, Preposition::kLeft);
  EXPECT_FALSE(c.has_approach);
  c = parseTaskCommand("goto 0,0,180 west");  // consistent yaw and direction
  EXPECT_NEAR(c.destination.yaw, kPi, 1e-15);
}

TEST(TaskCommand, TheGoalRuleOfTheCliAndTheLocalPlanner) {
  // A heading: the approach, no bias, the speed as a cap.
  TaskGoal g = taskGoal(parseTaskCommand("goto 1,2 NE 0.3"));
  EXPECT_TRUE(g.approach);
  EXPECT_FALSE(g.position_only);
  EXPECT_TRUE(g.clear_bias);
  EXPECT_EQ(g.bias, Preposition::kNone);
  EXPECT_DOUBLE_EQ(g.speed_cap, 0.3);
  g = taskGoal(parseTaskCommand("goto 1,2,90"));  // a yaw is a heading too
  EXPECT_TRUE(g.approach);
  EXPECT_DOUBLE_EQ(g.speed_cap, 0.0);
  // No heading: position only; LEFT/RIGHT bias; NONE keeps the caller's bias.
  g = taskGoal(parseTaskCommand("goto 1,2 left slow"));
  EXPECT_FALSE(g.approach);
  EXPECT_TRUE(g.position_only);
  EXPECT_FALSE(g.clear_bias);
  EXPECT_EQ(g.bias, Preposition::kLeft);
  EXPECT_DOUBLE_EQ(g.speed_cap, TaskSpeeds{}.slow);
  g = taskGoal(parseTaskCommand("goto 1,2 right"));
  EXPECT_EQ(g.bias, Preposition::kRight);
  g = taskGoal(parseTaskCommand("goto 1,2"));
  EXPECT_TRUE(g.position_only);
  EXPECT_FALSE(g.clear_bias);
  EXPECT_EQ(g.bias, Preposition::kNone);
}

TEST(TaskCommand, ErrorsNameTheBadToken) {
  auto expectError = [](const std::string& text, const std::string& where) {
    try {
      parseTaskCommand(text);
      ADD_FAILURE() << "no error for '" << text << "'";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "task command");
      EXPECT_EQ(e.where(), where) << text << ": " << e.what();
    }
  };
  expectError("fly 1,2", "token 1 'fly'");
  expectError("goto", "token 1 'goto'");
  expectError("goto 1;2", "token 2 '1;2'");
  expectError("goto 1,2,3,4", "token 2 '1,2,3,4'");
  expectError("goto 1,nan", "token 2 '1,nan'");
  expectError("goto 1,2 NNE", "token 3 'NNE'");
  expectError("goto 1,2 N -0.5", "token 4 '-0.5'");
  expectError("goto 1,2 N 0.5 fast", "token 5 'fast'");
  expectError("goto 1,2,0 N", "token 3 'N'");  // yaw 0 (East) disagrees with North
  expectError("goto 1,2 heading=abc", "token 3 'heading=abc'");
  try {
    parseTaskCommand("");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("empty"), std::string::npos);
  }
}

TEST(TaskCommand, RandomInputOnlyEverThrowsInputError) {
  // Token soup from the grammar's own pieces and junk: the parser either accepts or throws
  // InputError (never another exception), and what it accepts re-parses to the same command.
  const std::vector<std::string> pieces = {
      "goto", "GoTo",       "go",   "1,2",        "1,2,45",   "-3.5,1e2", "1,",     ",2",
      "NE",   "north-west", "left", "heading=30", "heading=", "0.5",      "0.5m/s", "m/s",
      "fast", "nan",        "inf",  "1e999",      "x",        "",         "NNE",    "steepest"};
  std::mt19937 rng(123);
  std::uniform_int_distribution<std::size_t> pick(0, pieces.size() - 1), count(0, 5);
  int accepted = 0;
  for (int i = 0; i < 20000; ++i) {
    std::string text = i % 2 == 0 ? "goto" : "";  // half of them with a good verb
    for (std::size_t k = 0, n = count(rng); k < n; ++k)
      text += (text.empty() ? "" : " ") + pieces[pick(rng)];
    try {
      const TaskCommand c = parseTaskCommand(text);
      ++accepted;
      EXPECT_TRUE(std::isfinite(c.destination.x) && std::isfinite(c.destination.y));
      EXPECT_GE(c.speed, 0.0);
      const TaskCommand again = parseTaskCommand(text);
      EXPECT_EQ(again.destination.yaw, c.destination.yaw);
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "task command");
    } catch (const std::exception& e) {
      ADD_FAILURE() << "'" << text << "' threw " << e.what();
    }
  }
  EXPECT_GT(accepted, 200);
}

TEST(ApproachFilter, WorksOnAHarmonicGridField) {
  // A 6 x 6 m empty room at 5 cm, goal cell in the middle: the harmonic potential from the
  // project's solver, phi = -log u, read through GridField -- the way the planner will use it.
  GridInfo info;
  info.width = info.height = 120;
  info.resolution = 0.05;
  Grid<std::uint8_t> cls(info, cspace::kFree);
  for (int i = 0; i < 120; ++i)
    cls(i, 0) = cls(i, 119) = cls(0, i) = cls(119, i) = cspace::kObstacle;
  const Cell gc{60, 60};
  harmonic::HarmonicSolver solver(cls, gc);
  const harmonic::SolveResult sr = solver.solve();
  ASSERT_TRUE(solver.connected(Cell{20, 70})) << sr.summary();
  Grid<double> phi = solver.logField();
  for (double& v : phi) v = std::isfinite(v) ? -v : std::numeric_limits<double>::infinity();
  const fields::GridField f(phi);
  double gx, gy;
  info.cellToWorld(gc, gx, gy);
  const Vec2 goal(gx, gy), start(1.0, 3.5);
  auto free = [&](const Vec2& q) {
    Cell c;
    return info.worldToCell(q.x(), q.y(), c) && cls[c] == cspace::kFree;
  };
  RolloutOptions o;
  o.law = Law::kSteepestDescent;
  o.step = 0.025;
  o.goal_tolerance = 0.1;
  o.max_steps = 5000;
  ApproachOptions ao;
  ao.turning_radius = 0.3;
  ao.lookahead = 0.3;
  for (Preposition p : compassPrepositions()) {
    ApproachFilter af(goal, compassHeading(p), ao, lineOfSightOpenSpace(goal, 2.5, free));
    const RolloutResult r = rollout(f, start, goal, o, [&](const Vec2& q, const FieldSample& s) {
      return af.direction(q, s.gradient, o.step);
    }, free);
    ASSERT_EQ(r.status, RolloutStatus::kReached) << toString(p) << ": " << r.summary();
    EXPECT_LE(std::abs(deg(wrapAngle(finalHeading(r.path) - compassHeading(p)))), 10.0)
        << toString(p);
  }
}
