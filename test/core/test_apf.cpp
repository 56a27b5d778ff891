// Classical artificial potential fields: the U-shaped trap, the goal beside a wall (GNRON) and a
// cluttered room, with and without the escapes.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "harmonic_nav/core/fields/apf.hpp"
#include "harmonic_nav/core/steering/escapes.hpp"

using namespace harmonic_nav;
using namespace harmonic_nav::fields;
using namespace harmonic_nav::steering;

namespace {

ApfOptions defaultApf(bool gnron) { return ApfOptions::seed001(gnron); }

EscapeOptions escapeOptions(Escape e) {
  EscapeOptions o;
  o.escape = e;
  o.rollout.law = Law::kSteepestDescent;
  o.rollout.step = 0.05;
  o.rollout.goal_tolerance = 0.1;
  o.rollout.max_steps = 20000;
  return o;
}

NavigationResult run(const ApfField& f, const Vec2& start, Escape e) {
  return navigate(f.attractive(), f.repulsive(), start, f.goal(), escapeOptions(e),
                  [&](const Vec2& q) { return f.clearance(q) > 0.0; });
}

// The U: bottom bar at x in [2, 2.3], arms along y = +-1.35, opening toward the start.
std::vector<ConvexObstacle> uTrap() {
  return {ConvexObstacle::box(2, -1.5, 2.3, 1.5), ConvexObstacle::box(0.5, 1.2, 2.0, 1.5),
          ConvexObstacle::box(0.5, -1.5, 2.0, -1.2)};
}

// Brute-force minimum of the field over free points of a grid of spacing h inside a box.
Vec2 bruteForceMinimum(const ApfField& f, double x0, double y0, double x1, double y1, double h) {
  double best = std::numeric_limits<double>::infinity();
  Vec2 arg(0, 0);
  for (double x = x0; x <= x1; x += h)
    for (double y = y0; y <= y1; y += h) {
      const Vec2 q(x, y);
      if (f.clearance(q) <= 0.05) continue;
      const double v = f.value(q);
      if (v < best) {
        best = v;
        arg = q;
      }
    }
  return arg;
}

}  // namespace

TEST(LocalMinimumDetector, FlagsDitheringButNotProgress) {
  LocalMinimumDetector d(LocalMinimumOptions{}, 0.05);
  bool flagged = false;
  for (int i = 0; i < 200; ++i) flagged = flagged || d.update(Vec2(0.05 * i, 0));
  EXPECT_FALSE(flagged);  // straight progress
  d.reset();
  for (int i = 0; i < 200 && !flagged; ++i) flagged = d.update(Vec2((i % 2) * 0.05, 0));
  EXPECT_TRUE(flagged);  // back and forth
  EXPECT_THROW(LocalMinimumDetector(LocalMinimumOptions{1, 0.1}, 0.05), std::invalid_argument);
}

TEST(Apf, UTrapCatchesPlainDescentAndTheEscapesGetOut) {
  const ApfField f(Vec2(4, 0), uTrap(), defaultApf(false));
  const Vec2 start(-1, 0.05);
  const NavigationResult plain = run(f, start, Escape::kNone);
  EXPECT_EQ(plain.status, NavigationStatus::kStuck) << plain.summary();
  ASSERT_EQ(plain.minima.size(), 1u);
  // The trap: inside the U, between the arms, short of the bottom bar.
  EXPECT_GT(plain.minima[0].x(), 0.5);
  EXPECT_LT(plain.minima[0].x(), 2.0);
  EXPECT_LT(std::abs(plain.minima[0].y()), 1.2);
  // Oracle: the brute-force minimum of the potential inside the U, within a few steps of where
  // the robot was caught, and higher than the goal's value (a local, not the global, minimum).
  const Vec2 m = bruteForceMinimum(f, 0.5, -1.2, 2.0, 1.2, 0.01);
  EXPECT_LT((plain.minima[0] - m).norm(), 0.15) << m.transpose();
  EXPECT_GT(f.value(m), f.value(f.goal()) + 1.0);

  for (Escape e : {Escape::kVortex, Escape::kBacktrack}) {
    const NavigationResult r = run(f, start, e);
    EXPECT_EQ(r.status, NavigationStatus::kReached) << toString(e) << ": " << r.summary();
    EXPECT_GE(r.escapes, 1);
    for (const Vec2& q : r.path) EXPECT_GT(f.clearance(q), 0.0);
  }
  // Random walks get out once they grow long enough to leave the U's basin.
  EscapeOptions o = escapeOptions(Escape::kRandomWalk);
  o.max_escapes = 60;
  const NavigationResult rw = navigate(f.attractive(), f.repulsive(), start, f.goal(), o,
                                       [&](const Vec2& q) { return f.clearance(q) > 0.0; });
  EXPECT_EQ(rw.status, NavigationStatus::kReached) << rw.summary();
  // Deterministic for a seed.
  const NavigationResult rw2 = navigate(f.attractive(), f.repulsive(), start, f.goal(), o,
                                        [&](const Vec2& q) { return f.clearance(q) > 0.0; });
  EXPECT_EQ(rw.path.size(), rw2.path.size());
}

TEST(Apf, GoalBesideAWallIsNotTheMinimumWithoutTheGnronFix) {
  const Vec2 goal(2.75, 0.0);  // 0.25 m from the wall, inside rho0 = 0.8
  const std::vector<ConvexObstacle> wall = {ConvexObstacle::box(3, -2, 3.3, 2)};
  const ApfField plain(goal, wall, defaultApf(false)), fixed(goal, wall, defaultApf(true));
  // Oracle: brute-force search of the potential over the free space in front of the wall.
  const Vec2 m_plain = bruteForceMinimum(plain, -1, -2, 2.95, 2, 0.01);
  const Vec2 m_fixed = bruteForceMinimum(fixed, -1, -2, 2.95, 2, 0.01);
  EXPECT_GT((m_plain - goal).norm(), 0.15) << m_plain.transpose();
  EXPECT_LE((m_fixed - goal).norm(), 0.011) << m_fixed.transpose();

  const Vec2 start(-1, 0.5);
  const NavigationResult a = run(plain, start, Escape::kNone);
  const NavigationResult b = run(fixed, start, Escape::kNone);
  EXPECT_EQ(a.status, NavigationStatus::kStuck) << a.summary();
  EXPECT_GT((a.path.back() - goal).norm(), 0.15);
  EXPECT_EQ(b.status, NavigationStatus::kReached) << b.summary();
  EXPECT_EQ(b.local_minima, 0);
}

TEST(Apf, ClutteredRoomEscapesNeverLoseAPlainSuccess) {
  std::vector<ConvexObstacle> obs = {
      ConvexObstacle::box(-0.2, -0.2, 10.2, 0),
      ConvexObstacle::box(-0.2, 8, 10.2, 8.2),
      ConvexObstacle::box(-0.2, 0, 0, 8),
      ConvexObstacle::box(10, 0, 10.2, 8),
      ConvexObstacle::box(2, 2, 3, 3),
      ConvexObstacle::box(5, 1, 5.4, 4),
      ConvexObstacle::disc(Vec2(7.5, 6), 0.7),
      ConvexObstacle::disc(Vec2(3, 6), 0.5),
      ConvexObstacle::polygon({Vec2(6.5, 2), Vec2(8.5, 2.5), Vec2(7.2, 3.6)}),
      ConvexObstacle::box(1, 4.5, 2.5, 4.8)};
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(0.3, 9.7), uy(0.3, 7.7);
  int plain_ok = 0, vortex_ok = 0, back_ok = 0, pairs = 0;
  while (pairs < 12) {
    const Vec2 s(ux(rng), uy(rng)), g(ux(rng), uy(rng));
    const ApfField f(g, obs, defaultApf(true));
    if (f.clearance(s) < 0.3 || f.clearance(g) < 0.3 || (s - g).norm() < 3.0) continue;
    ++pairs;
    const NavigationResult p = run(f, s, Escape::kNone);
    const NavigationResult v = run(f, s, Escape::kVortex);
    const NavigationResult b = run(f, s, Escape::kBacktrack);
    plain_ok += p.status == NavigationStatus::kReached;
    vortex_ok += v.status == NavigationStatus::kReached;
    back_ok += b.status == NavigationStatus::kReached;
    // An escape starts only at a detected minimum, so until then the path is the plain one:
    // every plain success is also an escape success, along the same path.
    if (p.status == NavigationStatus::kReached) {
      EXPECT_EQ(v.path.size(), p.path.size());
      EXPECT_EQ(b.path.size(), p.path.size());
    }
  }
  EXPECT_GE(vortex_ok, plain_ok);
  EXPECT_GE(back_ok, plain_ok);
  EXPECT_GT(plain_ok, 0);
}
