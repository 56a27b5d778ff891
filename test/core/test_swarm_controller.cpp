// The swarm controller (core/swarm/controller.hpp) as a pure function of one robot's senses:
// option checks, the local triangle, frame invariance (rotating everything the robot senses
// rotates its twist), purity, the trap rule.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "harmonic_nav/core/error.hpp"
#include "harmonic_nav/core/geometry.hpp"
#include "harmonic_nav/core/swarm/controller.hpp"

namespace hn = harmonic_nav;
namespace sw = harmonic_nav::swarm;

namespace {

sw::Vec2 rot(const sw::Vec2& v, double a) {
  return sw::Vec2(std::cos(a) * v.x() - std::sin(a) * v.y(),
                  std::sin(a) * v.x() + std::cos(a) * v.y());
}

/// Ranges of an n-beam scan from the origin to the line through `p` with normal `nrm` (unit),
/// cut at sb: the oracle is the ray-line intersection.
std::vector<double> wallScan(int n, const sw::Vec2& p, const sw::Vec2& nrm, double sb) {
  std::vector<double> r(static_cast<std::size_t>(n), std::numeric_limits<double>::infinity());
  for (int k = 0; k < n; ++k) {
    const double a =
        sw::Perception::beamAngle(static_cast<std::size_t>(k), static_cast<std::size_t>(n));
    const sw::Vec2 d(std::cos(a), std::sin(a));
    const double den = d.dot(nrm);
    if (std::abs(den) < 1e-12) continue;
    const double t = p.dot(nrm) / den;
    if (t > 0.0 && t < sb) r[static_cast<std::size_t>(k)] = t;
  }
  return r;
}

sw::Perception randomPerception(std::mt19937& rng, int beams, double sb) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  sw::Perception s;
  const int n = 2 + static_cast<int>(rng() % 5);
  for (int j = 0; j < n; ++j) {
    sw::SensedNeighbour nb;
    do nb.position = sw::Vec2(sb * u(rng), sb * u(rng));
    while (nb.position.norm() > sb || nb.position.norm() < 0.5);
    nb.velocity = sw::Vec2(0.4 * u(rng), 0.4 * u(rng));
    s.neighbours.push_back(nb);
  }
  const double wall_angle = hn::kPi * u(rng);
  const sw::Vec2 nrm(std::cos(wall_angle), std::sin(wall_angle));
  s.ranges = wallScan(beams, (0.8 + 0.6 * (u(rng) + 1.0)) * nrm, nrm, sb);
  if (rng() % 2) {
    s.goal_sensed = true;
    s.goal = sw::Vec2(20.0 * u(rng), 20.0 * u(rng));
  }
  s.odometry = sw::Vec2(0.3 * u(rng), 0.3 * u(rng));
  return s;
}

}  // namespace

TEST(SwarmOptions, ValidateNamesTheKeyAndValue) {
  sw::SwarmOptions o;
  EXPECT_NO_THROW(o.validate());
  o.spacing = -1.0;
  try {
    o.validate();
    FAIL() << "no error for spacing -1";
  } catch (const hn::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("spacing"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("-1"), std::string::npos) << e.what();
  }
  o = sw::SwarmOptions();
  o.robot_radius = 0.6;  // wider than half the spacing
  EXPECT_THROW(o.validate(), hn::InputError);
  o = sw::SwarmOptions();
  o.max_speed = 0.1;  // below travel_speed
  EXPECT_THROW(o.validate(), hn::InputError);
}

TEST(SwarmController, TrianglePointIsAtTheSpacingFromBothNeighbours) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int i = 0; i < 200; ++i) {
    const sw::Vec2 a(u(rng), u(rng)), b(u(rng), u(rng));
    if ((a - b).norm() > 1.9 || (a - b).norm() < 0.05) continue;
    const sw::Vec2 p = sw::trianglePoint(a, b, 1.0, sw::Vec2::Zero());
    EXPECT_NEAR((p - a).norm(), 1.0, 1e-9);
    EXPECT_NEAR((p - b).norm(), 1.0, 1e-9);
    // The nearer of the two candidates: the mirror image across ab is not closer to the origin.
    const sw::Vec2 ab = (b - a).normalized();
    const sw::Vec2 m = a + ab * (p - a).dot(ab);
    EXPECT_LE(p.norm(), (2.0 * m - p).norm() + 1e-9);
  }
  // Too far apart for a triangle: d_u from the first toward the robot.
  const sw::Vec2 p = sw::trianglePoint(sw::Vec2(3, 0), sw::Vec2(-3, 0), 1.0, sw::Vec2(3, -2));
  EXPECT_NEAR((p - sw::Vec2(3, 0)).norm(), 1.0, 1e-12);
}

TEST(SwarmController, RotatingWhatTheRobotSensesRotatesItsTwist) {
  const sw::SwarmOptions o;
  const int beams = 90;
  const double inc = 2.0 * hn::kPi / beams;
  std::mt19937 rng(11);
  int moving = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const sw::Perception s = randomPerception(rng, beams, o.sensingBoundary());
    sw::RobotMemory mem;
    mem.travel = sw::Vec2(1.0, 0.0);
    mem.dead_ends = {sw::Vec2(-3.0, 1.0)};
    const sw::ControlOutput a = sw::control(o, s, mem);
    const int shift = 1 + static_cast<int>(rng() % (beams - 1));
    const double ang = shift * inc;
    sw::Perception r = s;
    for (auto& nb : r.neighbours)
      nb.position = rot(nb.position, ang), nb.velocity = rot(nb.velocity, ang);
    for (int k = 0; k < beams; ++k)
      r.ranges[static_cast<std::size_t>((k + shift) % beams)] =
          s.ranges[static_cast<std::size_t>(k)];
    r.goal = rot(s.goal, ang);
    r.odometry = rot(s.odometry, ang);
    sw::RobotMemory rm = mem;
    rm.travel = rot(mem.travel, ang);
    rm.dead_ends = {rot(mem.dead_ends[0], ang)};
    const sw::ControlOutput b = sw::control(o, r, rm);
    const sw::Vec2 va(a.twist.vx, a.twist.vy), vb(b.twist.vx, b.twist.vy);
    EXPECT_LT((rot(va, ang) - vb).norm(), 1e-6) << "trial " << trial << " shift " << shift;
    EXPECT_EQ(a.mode, b.mode) << "trial " << trial;
    EXPECT_EQ(a.n1, b.n1);
    EXPECT_EQ(a.n2, b.n2);
    EXPECT_DOUBLE_EQ(a.twist.wz, 0.0);
    if (va.norm() > 0.05) ++moving;
  }
  EXPECT_GT(moving, 30);  // the comparisons were not all of zero twists
}

TEST(SwarmController, PureAndWithinTheSpeedLimit) {
  const sw::SwarmOptions o;
  std::mt19937 rng(5);
  for (int trial = 0; trial < 50; ++trial) {
    const sw::Perception s = randomPerception(rng, 90, o.sensingBoundary());
    const sw::ControlOutput a = sw::control(o, s, sw::RobotMemory());
    const sw::ControlOutput b = sw::control(o, s, sw::RobotMemory());
    EXPECT_EQ(a.twist.vx, b.twist.vx);
    EXPECT_EQ(a.twist.vy, b.twist.vy);
    EXPECT_LE(std::hypot(a.twist.vx, a.twist.vy), o.max_speed + 1e-9);
  }
}

TEST(SwarmController, NeverClosesOnAWallOrANeighbourFasterThanTheGapAllows) {
  sw::SwarmOptions o;
  // A wall 0.3 m ahead (+x) and a neighbour 0.45 m to the left; the goal straight through both.
  sw::Perception s;
  s.ranges = wallScan(90, sw::Vec2(0.3, 0.0), sw::Vec2(1.0, 0.0), o.sensingBoundary());
  s.neighbours.push_back({sw::Vec2(0.0, 0.45), sw::Vec2::Zero()});
  s.goal_sensed = true;
  s.goal = sw::Vec2(10.0, 3.0);
  const sw::ControlOutput c = sw::control(o, s, sw::RobotMemory());
  const double dt = o.dt;
  EXPECT_LE(c.twist.vx * dt, 0.3 - o.robot_radius - o.safety_margin + 1e-9);
  EXPECT_LE(c.twist.vy * dt, 0.5 * (0.45 - 2.0 * o.robot_radius - o.safety_margin) + 1e-9);
}

// A lost follower (no goal, nobody moving with purpose, idle for lost_time) keeps its course at
// the travel speed, turned back toward its course line; one not yet lost holds; the course
// memory rotates with the robot's frame.
TEST(SwarmController, ALostFollowerKeepsItsCourseBackTowardItsLine) {
  const sw::SwarmOptions o;
  sw::Perception s;
  s.ranges.assign(90, std::numeric_limits<double>::infinity());
  sw::SensedNeighbour nb;  // a resting neighbour behind, 1 m away
  nb.position = sw::Vec2(-1.0, 0.0);
  s.neighbours.push_back(nb);
  sw::RobotMemory mem;
  mem.heading = sw::Vec2(0.9, 0.0);
  mem.course_fixed = true;
  mem.course = sw::Vec2(3.0, 2.0);  // the line y = 2 (robot frame), 2 m to its left
  mem.travel = sw::Vec2(1.0, 0.0);
  // Not yet lost: it waits for its group.
  const sw::ControlOutput wait = sw::control(o, s, mem);
  EXPECT_EQ(wait.mode, sw::Mode::kHold);
  EXPECT_NEAR(wait.travel.norm(), 0.0, 1e-12);
  // Lost: along the heading and toward the line, 45 degrees at 2 d_u off it.
  mem.idle = o.lost_time;
  const sw::ControlOutput go = sw::control(o, s, mem);
  ASSERT_GT(go.travel.norm(), 0.5);
  EXPECT_NEAR(std::atan2(go.travel.y(), go.travel.x()), 0.25 * hn::kPi, 1e-9);
  EXPECT_GT(go.twist.vx, 0.2);
  EXPECT_GT(go.twist.vy, 0.2);
  EXPECT_EQ(go.memory.idle, o.lost_time + o.dt);  // the resting neighbour gives no headway
  // On its line: straight along the heading.
  mem.course = sw::Vec2(3.0, 0.0);
  EXPECT_NEAR(sw::control(o, s, mem).travel.y(), 0.0, 1e-12);
  // Rotating the senses and the memory rotates the twist.
  mem.course = sw::Vec2(3.0, 2.0);
  for (double ang : {0.7, 2.1, -2.9}) {
    sw::Perception r = s;
    r.neighbours[0].position = rot(nb.position, ang);
    sw::RobotMemory rm = mem;
    rm.heading = rot(mem.heading, ang);
    rm.course = rot(mem.course, ang);
    rm.travel = rot(mem.travel, ang);
    const sw::ControlOutput b = sw::control(o, r, rm);
    const sw::Vec2 va(go.twist.vx, go.twist.vy), vb(b.twist.vx, b.twist.vy);
    EXPECT_LT((rot(va, ang) - vb).norm(), 1e-6) << ang;
  }
}

// The search: a lost follower that has gone search_distance * SB along its course and meets a
// wall across it with no way round within 60 degrees turns back along a line search_offset * SB
// aside, toward the course line through where it started; short of that distance it does not;
// the turn rotates with the robot's frame.
TEST(SwarmController, ALostFollowerPastItsGoalSweepsBackAside) {
  const sw::SwarmOptions o;
  const double sb = o.sensingBoundary();
  const int beams = 90;
  sw::Perception s;  // alone (so lost), a wall across its way 1 m ahead
  s.ranges = wallScan(beams, sw::Vec2(1.0, 0.0), sw::Vec2(-1.0, 0.0), sb);
  sw::RobotMemory mem;
  mem.heading = sw::Vec2(0.9, 0.0);
  mem.course_fixed = true;
  mem.travel = sw::Vec2(1.0, 0.0);
  mem.home = sw::Vec2(-30.0, -8.0);  // its start: 8 m to the right of its course line
  // Not far enough along its course: partition, no search.
  mem.progress = o.search_distance * sb - 1.0;
  const sw::ControlOutput near = sw::control(o, s, mem);
  EXPECT_EQ(near.memory.sweeps, 0);
  EXPECT_GT(near.memory.heading.x(), 0.5);
  // Far enough: turned back along the line search_offset * SB to the right (toward the start's
  // line), heading for it at 60 degrees.
  mem.progress = o.search_distance * sb;
  const sw::ControlOutput turn = sw::control(o, s, mem);
  EXPECT_EQ(turn.memory.sweeps, 1);
  EXPECT_NEAR(turn.memory.heading.x(), -0.9, 1e-9);
  EXPECT_NEAR(turn.memory.sweep_side.y(), -1.0, 1e-9);
  EXPECT_NEAR(turn.memory.course.y(), -o.search_offset * sb, 1e-9);
  EXPECT_NEAR(turn.memory.progress, 0.0, 1e-12);
  EXPECT_NEAR(std::atan2(turn.travel.y(), turn.travel.x()), -2.0 * hn::kPi / 3.0, 1e-9);
  EXPECT_LT(turn.twist.vx, -0.1);
  EXPECT_LT(turn.twist.vy, -0.1);
  // Start on the course line: the freer side, here a tie, goes to the left.
  mem.home = sw::Vec2(-30.0, 0.0);
  EXPECT_NEAR(sw::control(o, s, mem).memory.sweep_side.y(), 1.0, 1e-9);
  // A wall on that side too (a passageway's closed end): no search, escape's business.
  sw::Perception p = s;
  const auto side = wallScan(beams, sw::Vec2(0.0, 1.0), sw::Vec2(0.0, -1.0), sb);
  const auto other = wallScan(beams, sw::Vec2(0.0, -1.0), sw::Vec2(0.0, 1.0), sb);
  for (int k = 0; k < beams; ++k) p.ranges[k] = std::min({p.ranges[k], side[k], other[k]});
  EXPECT_EQ(sw::control(o, p, mem).memory.sweeps, 0);
  // Rotated by whole beams, everything rotates with it.
  mem.home = sw::Vec2(-30.0, -8.0);
  const double inc = 2.0 * hn::kPi / beams;
  for (int shift : {7, 30, 61}) {
    const double ang = shift * inc;
    sw::Perception r = s;
    for (int k = 0; k < beams; ++k) r.ranges[(k + shift) % beams] = s.ranges[k];
    sw::RobotMemory rm = mem;
    rm.heading = rot(mem.heading, ang);
    rm.travel = rot(mem.travel, ang);
    rm.home = rot(mem.home, ang);
    const sw::ControlOutput b = sw::control(o, r, rm);
    EXPECT_EQ(b.memory.sweeps, 1) << shift;
    EXPECT_LT((rot(turn.memory.course, ang) - b.memory.course).norm(), 1e-6) << shift;
    const sw::Vec2 va(turn.twist.vx, turn.twist.vy), vb(b.twist.vx, b.twist.vy);
    EXPECT_LT((rot(va, ang) - vb).norm(), 1e-6) << shift;
  }
}

// The search's line back toward where the robot started (the swarm set off from there toward
// the goal) ends after search_distance * SB without a wall: the robot turns again, a line
// further aside, and so stays in the far part of the room. Going away from its start, in the
// open, it keeps on; before its first sweep (its course, not a line back) it keeps on too.
TEST(SwarmController, ASweepBackTowardTheStartEndsWithoutAWall) {
  const sw::SwarmOptions o;
  const double sb = o.sensingBoundary();
  sw::Perception s;  // alone (so lost), nothing within SB
  s.ranges.assign(90, std::numeric_limits<double>::infinity());
  sw::RobotMemory mem;
  mem.heading = sw::Vec2(-0.9, 0.0);  // back west, toward its start
  mem.course_fixed = true;
  mem.travel = sw::Vec2(-1.0, 0.0);
  mem.home = sw::Vec2(-25.0, 3.0);
  mem.sweeps = 1;
  mem.sweep_side = sw::Vec2(0.0, 1.0);
  mem.course = sw::Vec2(0.0, 0.0);
  mem.progress = o.search_distance * sb - 1.0;
  EXPECT_EQ(sw::control(o, s, mem).memory.sweeps, 1);  // short of the distance: on
  mem.progress = o.search_distance * sb;
  const sw::ControlOutput turn = sw::control(o, s, mem);
  EXPECT_EQ(turn.memory.sweeps, 2);
  EXPECT_NEAR(turn.memory.heading.x(), 0.9, 1e-9);     // east again
  EXPECT_NEAR(turn.memory.sweep_side.y(), 1.0, 1e-9);  // the same side: the sweep moves on
  EXPECT_NEAR(turn.memory.course.y(), o.search_offset * sb, 1e-9);
  EXPECT_GT(turn.twist.vx, 0.1);
  // Away from its start: no wall across, no turn.
  mem.home = sw::Vec2(25.0, 3.0);
  EXPECT_EQ(sw::control(o, s, mem).memory.sweeps, 1);
  // Before any sweep (its course toward the goal) it does not turn in the open either.
  mem.home = sw::Vec2(-25.0, 3.0);
  mem.sweeps = 0;
  mem.sweep_side = sw::Vec2::Zero();
  EXPECT_EQ(sw::control(o, s, mem).memory.sweeps, 0);
}

// The seed's trap rule (section 5.4): an arena border within SB and the robot unchanged for
// several steps. A robot held still in a passageway by the robot in front of it (the walls on
// both sides, nothing across its way within SB) finds itself trapped after stall_steps steps;
// the same robot in the open, or moving, does not, unless a dead end it knows lies on its way.
TEST(SwarmController, HeldStillInAPassagewayIsTrappedInTheOpenIsNot) {
  sw::SwarmOptions o;
  const double sb = o.sensingBoundary();
  auto run = [&](const std::vector<double>& ranges, const sw::Vec2& odometry,
                 const std::vector<sw::Vec2>& dead_ends = {}) {
    sw::Perception s;
    s.ranges = ranges;
    s.goal_sensed = true;
    s.goal = sw::Vec2(12.0, 0.0);  // along the passageway, far beyond SB
    sw::SensedNeighbour ahead;
    ahead.position = sw::Vec2(0.45, 0.0);  // the robot in front, at rest
    s.neighbours.push_back(ahead);
    s.odometry = odometry;
    sw::RobotMemory m;
    m.smoothed_velocity = odometry;
    m.dead_ends = dead_ends;
    for (int step = 1; step <= 3 * o.stall_steps; ++step) {
      const sw::ControlOutput out = sw::control(o, s, m);
      if (out.trapped_now) return step;
      m = out.memory;
    }
    return -1;
  };
  const int n = 90;
  std::vector<double> passage = wallScan(n, sw::Vec2(0.0, 1.5), sw::Vec2(0.0, 1.0), sb);
  const std::vector<double> other = wallScan(n, sw::Vec2(0.0, -1.5), sw::Vec2(0.0, -1.0), sb);
  for (std::size_t k = 0; k < passage.size(); ++k) passage[k] = std::min(passage[k], other[k]);
  // Nothing across the way within SB: the corridor along the wish is free.
  for (std::size_t k = 0; k < passage.size(); ++k) {
    const double a = sw::Perception::beamAngle(k, passage.size());
    if (std::abs(a) < 0.3) {
      EXPECT_FALSE(passage[k] < sb) << "beam " << k;
    }
  }
  EXPECT_EQ(run(passage, sw::Vec2::Zero()), o.stall_steps);
  const std::vector<double> open(n, std::numeric_limits<double>::infinity());
  EXPECT_EQ(run(open, sw::Vec2::Zero()), -1);
  EXPECT_EQ(run(passage, sw::Vec2(0.3, 0.0)), -1);  // moving: not stalled
  // In the open, a known dead end along the way is a border the robot remembers.
  EXPECT_EQ(run(open, sw::Vec2::Zero(), {sw::Vec2(3.0, 0.0)}), o.stall_steps);
  EXPECT_EQ(run(open, sw::Vec2::Zero(), {sw::Vec2(0.0, 3.0)}), -1);  // beside the way: not
}

namespace {

/// Three lost followers (out of a dead end) in the open, no goal sensed, their courses pointing
/// apart (outward, 120 degrees between them), started on a triangle of side d_u: each robot's
/// control() on what it senses (the others' positions and velocities, an empty scan), its
/// twist integrated by the test. Returns the smallest pairwise distance after `seconds`, and
/// the largest speed in the last second.
std::pair<double, double> threeLostApart(const sw::SwarmOptions& o, double seconds) {
  std::vector<sw::Vec2> p, v(3, sw::Vec2::Zero());
  std::vector<sw::RobotMemory> mem(3);
  for (int i = 0; i < 3; ++i) {
    const sw::Vec2 out = rot(sw::Vec2(1.0, 0.0), 2.0 * hn::kPi * i / 3.0);
    p.push_back(o.spacing / std::sqrt(3.0) * out);
    mem[static_cast<std::size_t>(i)].heading = 0.9 * out;
    mem[static_cast<std::size_t>(i)].course_fixed = true;
    mem[static_cast<std::size_t>(i)].travel = out;
    mem[static_cast<std::size_t>(i)].traps = 1;
  }
  double fastest = 0.0;
  const int steps = static_cast<int>(std::lround(seconds / o.dt));
  for (int k = 0; k < steps; ++k) {
    std::vector<sw::Vec2> next(3);
    for (std::size_t i = 0; i < 3; ++i) {
      sw::Perception s;
      s.ranges.assign(90, std::numeric_limits<double>::infinity());
      s.odometry = v[i];
      for (std::size_t j = 0; j < 3; ++j)
        if (j != i && (p[j] - p[i]).norm() <= o.sensingBoundary())
          s.neighbours.push_back({p[j] - p[i], v[j]});
      const sw::ControlOutput c = sw::control(o, s, mem[i]);
      mem[i] = c.memory;
      next[i] = sw::Vec2(c.twist.vx, c.twist.vy);
    }
    for (std::size_t i = 0; i < 3; ++i) {
      v[i] = next[i];
      p[i] += o.dt * v[i];
      if (k >= steps - static_cast<int>(1.0 / o.dt)) fastest = std::max(fastest, v[i].norm());
    }
  }
  double closest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = i + 1; j < 3; ++j) closest = std::min(closest, (p[i] - p[j]).norm());
  return {closest, fastest};
}

}  // namespace

// Seed 18 of fig11 (docs/swarm.md): three lost followers whose courses point apart, each held by
// the others' triangle pull, come to rest in the open (no wall within SB: not trapped). Without
// the stray rule they stay together at rest for good; with it each leaves along its own course
// within stray_time + stray_duration and they are out of each other's sensing boundary.
TEST(SwarmController, ThreeLostFollowersAtRestInTheOpenStrayApart) {
  sw::SwarmOptions off;
  off.stray_time = 0.0;  // the rule off
  const auto held = threeLostApart(off, 60.0);
  EXPECT_LT(held.first, off.sensingBoundary());  // still each other's neighbours
  EXPECT_LT(held.second, off.stall_speed);       // and at rest
  const sw::SwarmOptions on;
  const auto gone = threeLostApart(on, on.stray_time + on.stray_duration + 5.0);
  EXPECT_GT(gone.first, on.sensingBoundary());
  EXPECT_GT(gone.second, 0.8 * on.travel_speed);  // each on its course
}
