// The local window's hit layer (core/navigation/hit_layer.hpp) on the real lse_arena map: hits
// are grown by the hit radius (known obstacles' returns ignored), expire after hit_lifetime when
// not seen again, and beams free the hit cells they pass through but not those near this scan's
// returns nor the cell a beam ends in; scan_clearing off frees nothing; the ray traversal
// against a brute-force oracle; the global planner on the layer's mask (global_planner's
// obstacle layer) goes around hits and back to the static plan once beams clear them.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "harmonic_nav/core/cspace.hpp"
#include "harmonic_nav/core/navigation/global_plan.hpp"
#include "harmonic_nav/core/navigation/hit_layer.hpp"
#include "local_window_test_maps.hpp"

using namespace harmonic_nav;
using harmonic_nav_test::cspaceOf;
using harmonic_nav_test::fan;
using navigation::HitLayer;
using navigation::HitLayerOptions;

namespace {

// What LocalWindow::addScan does with the layer: the returns entered, then the beams traced.
struct Scan {
  std::size_t added = 0, cleared = 0;
};
Scan scan(HitLayer& h, const Pose2D& origin, const std::vector<Pose2D>& returns,
          const std::vector<Pose2D>& ends, double t) {
  Scan s;
  s.added = h.add(returns, t).count;
  s.cleared = h.clearAlongBeams(origin, returns, ends).size();
  return s;
}

std::vector<Cell> hitCellsOf(const HitLayer& h, const CSpace& cs) {
  return harmonic_nav_test::hitCellsOf([&h](const Cell& c) { return h.blocked(c); }, cs);
}

}  // namespace

TEST(HitLayer, AHitIsGrownByTheHitRadiusAndKnownObstaclesReturnsAreIgnored) {
  const CSpace cs = cspaceOf(0.15, 0.05);
  const GridInfo& gi = cs.cls.info();
  for (const double radius : {0.0, 0.1}) {
    HitLayerOptions o;
    o.hit_radius = radius;
    HitLayer h(cs, o);
    const double hr = radius > 0.0 ? radius : cs.grow_radius;
    EXPECT_DOUBLE_EQ(h.hitRadius(), hr);
    const HitLayer::Added a = h.add({Pose2D{1.4, 0.8, 0.0}}, 0.0);
    Cell c0;
    ASSERT_TRUE(gi.worldToCell(1.4, 0.8, c0));
    // Oracle: the cells within hr of the hit's cell (all free there: open floor).
    std::size_t disc = 0;
    for (int y = 0; y < gi.height; ++y)
      for (int x = 0; x < gi.width; ++x) {
        const Cell c{x, y};
        const bool in = std::hypot(x - c0.x, y - c0.y) * gi.resolution <= hr;
        disc += in;
        EXPECT_EQ(h.isHit(c), in) << x << "," << y;
        EXPECT_EQ(h.blocked(c), in || cs.cls[c] != cspace::kFree) << x << "," << y;
      }
    EXPECT_EQ(a.count, disc);
    EXPECT_EQ(a.cells.size(), disc);
    EXPECT_EQ(h.count(), disc);
    const Grid<std::uint8_t> m = h.mask(), sm = h.staticMask();
    EXPECT_EQ(m[c0], 0);
    EXPECT_EQ(sm[c0], 1);
    // Seen again: nothing new. A return on a wall (lse_arena: a wall at (0.5, 1.475)): ignored.
    EXPECT_EQ(h.add({Pose2D{1.4, 0.8, 0.0}}, 0.5).count, 0u);
    EXPECT_EQ(h.add({Pose2D{0.5, 1.475, 0.0}, Pose2D{-5.0, 0.0, 0.0}}, 0.5).count, 0u);
    EXPECT_EQ(h.count(), disc);
    h.clear();
    EXPECT_EQ(h.count(), 0u);
    EXPECT_FALSE(h.blocked(c0));
  }
  EXPECT_TRUE(HitLayer(cs).blockedAt(-1.0, 0.5)) << "outside the map is blocked";
}

TEST(HitLayer, HitsNotSeenForTheLifetimeExpire) {
  const CSpace cs = cspaceOf(0.15, 0.05);
  HitLayerOptions o;
  o.hit_lifetime = 1.0;
  HitLayer h(cs, o);
  const std::size_t added = h.add({Pose2D{1.4, 0.8, 0.0}}, 0.0).count;
  ASSERT_GT(added, 0u);
  EXPECT_TRUE(h.expireDue(0.5).empty());  // seen 0.5 s ago: kept
  EXPECT_FALSE(h.expiryDue(0.6)) << "looked 0.1 s ago";
  EXPECT_TRUE(h.expireDue(0.6).empty());
  h.add({Pose2D{1.4, 0.8, 0.0}}, 0.9);    // seen again: refreshed
  EXPECT_TRUE(h.expireDue(1.5).empty());  // 0.6 s since: kept
  EXPECT_EQ(h.count(), added);
  const std::vector<Cell> freed = h.expireDue(2.0);  // 1.1 s since: freed
  EXPECT_EQ(freed.size(), added);
  EXPECT_EQ(h.count(), 0u);
  // Without a lifetime, hits stay.
  HitLayer forever(cs);
  forever.add({Pose2D{1.4, 0.8, 0.0}}, 0.0);
  EXPECT_FALSE(forever.expiryDue(100.0));
  EXPECT_TRUE(forever.expireDue(100.0).empty());
  EXPECT_EQ(forever.count(), added);
}

TEST(HitLayer, ABeamEndingInAHitCellOrNearThisScansReturnsKeepsIt) {
  const CSpace cs = cspaceOf(0.15, 0.05);
  HitLayer w(cs);
  const Pose2D robot{1.0, 0.8, 0.0};
  const std::size_t added = w.add({Pose2D{1.4, 0.8, 0.0}}, 0.0).count;
  ASSERT_GT(added, 0u);
  // The obstacle is still there: beams over the disc all end on it (the same return again,
  // and returns on its near side). Nothing is freed.
  std::vector<Pose2D> returns{Pose2D{1.4, 0.8, 0.0}};
  for (double y = 0.7; y <= 0.9 + 1e-9; y += 0.02) returns.push_back(Pose2D{1.35, y, 0.0});
  Scan u = scan(w, robot, returns, {}, 0.1);
  EXPECT_EQ(u.cleared, 0u);
  EXPECT_EQ(w.count(), added + u.added);
  // A beam that ends in a hit cell at the disc's far edge, (1.6, 0.8), 0.2 m from the first
  // return: it passes through the disc, but every cell it passes is within the hit radius of
  // its own return or of (1.4, 0.8) seen in the same scan, so nothing is freed either.
  const std::size_t n = w.count();
  u = scan(w, robot, {Pose2D{1.4, 0.8, 0.0}, Pose2D{1.6, 0.8, 0.0}}, {}, 0.2);
  EXPECT_EQ(u.cleared, 0u);
  EXPECT_EQ(w.count(), n + u.added);
  // The obstacle moved 0.15 m on (a return at 1.55): cells of the old disc within the hit radius
  // of the new return stay, those the beam passes beyond it (x < 1.35) are freed.
  const GridInfo& gi = w.info();
  const std::vector<Cell> before = hitCellsOf(w, cs);
  Cell rc;
  ASSERT_TRUE(gi.worldToCell(robot.x, robot.y, rc));
  u = scan(w, robot, {Pose2D{1.55, 0.8, 0.0}}, {}, 0.3);
  std::size_t freed = 0;
  for (const Cell& c : before) {
    const Pose2D p = gi.cellCentre(c);
    Cell h;
    ASSERT_TRUE(gi.worldToCell(1.55, 0.8, h));
    const bool near_return = std::hypot(c.x - h.x, c.y - h.y) * gi.resolution <= cs.grow_radius;
    const bool on_beam = c.y == rc.y && p.x > robot.x && p.x < 1.55;
    if (on_beam && !near_return) {
      EXPECT_FALSE(w.blocked(c)) << "cell (" << c.x << ", " << c.y << ") on the beam";
      ++freed;
    } else {
      EXPECT_TRUE(w.blocked(c)) << "cell (" << c.x << ", " << c.y << ")";
    }
  }
  EXPECT_GT(freed, 0u);
  EXPECT_EQ(u.cleared, freed);
  // With scan_clearing off, beams free nothing.
  HitLayerOptions off;
  off.scan_clearing = false;
  HitLayer w2(cs, off);
  const std::size_t a2 = w2.add({Pose2D{1.4, 0.8, 0.0}}, 0.0).count;
  EXPECT_EQ(scan(w2, robot, {}, fan(robot, -0.6, 0.6, 400, 0.75), 0.1).cleared, 0u);
  EXPECT_EQ(w2.count(), a2);
}

TEST(HitLayer, RayTraversalVisitsTheSegmentsCellsInOrderWithoutTheEndCell) {
  // The ray traversal itself, against a brute-force oracle: the cells a densely sampled segment
  // visits, in order, the end cell excluded.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-3.0, 23.0);
  for (int trial = 0; trial < 300; ++trial) {
    const double x0 = U(rng), y0 = U(rng), x1 = U(rng), y1 = U(rng);
    std::vector<Cell> got;
    navigation::forEachCellOnRay(x0, y0, x1, y1, 20, 20, [&](const Cell& c) {
      got.push_back(c);
      return true;
    });
    std::vector<Cell> want;
    const Cell end{static_cast<int>(std::floor(x1)), static_cast<int>(std::floor(y1))};
    const int m = 20000;
    for (int i = 0; i <= m; ++i) {
      const double t = static_cast<double>(i) / m;
      const double x = x0 + t * (x1 - x0), y = y0 + t * (y1 - y0);
      const Cell c{static_cast<int>(std::floor(x)), static_cast<int>(std::floor(y))};
      if (c == end) break;
      if (c.x < 0 || c.y < 0 || c.x >= 20 || c.y >= 20) continue;
      if (want.empty() || !(want.back() == c)) want.push_back(c);
    }
    // Corner grazes the sampling may miss: compare as sets of the sampled cells being visited.
    std::size_t j = 0;
    for (const Cell& c : want) {
      while (j < got.size() && !(got[j] == c)) ++j;
      ASSERT_LT(j, got.size()) << "trial " << trial << ": cell (" << c.x << ", " << c.y
                               << ") not visited in order";
    }
    EXPECT_LE(got.size(), want.size() + 2) << "trial " << trial;
    for (const Cell& c : got) {
      EXPECT_TRUE(c.x >= 0 && c.y >= 0 && c.x < 20 && c.y < 20);
      EXPECT_FALSE(c == end) << "trial " << trial;
    }
  }
}

TEST(HitLayer, ABeamStopsAtAWallAndStopsWhenToldTo) {
  const CSpace cs = cspaceOf(0.15, 0.05);
  HitLayer h(cs);
  // A disc behind the wall at y 1.45..1.5 (x < 0.8), beams from south of it: kept.
  const std::size_t a = h.add({Pose2D{0.5, 1.75, 0.0}}, 0.0).count;
  ASSERT_GT(a, 0u);
  EXPECT_TRUE(
      h.clearAlongBeams(Pose2D{0.5, 1.2, 0.0}, {}, fan(Pose2D{0.5, 1.2, 0.0}, 1.2, 1.9, 200, 1.0))
          .empty());
  EXPECT_EQ(h.count(), a);
  // The traversal stops where f says so: the first cell only.
  int visits = 0;
  navigation::forEachCellOnRay(0.5, 0.5, 10.5, 0.5, 20, 20,
                               [&](const Cell&) { return ++visits < 1; });
  EXPECT_EQ(visits, 1);
}

TEST(HitLayer, ClearOutsideKeepsTheSquareAroundTheRobot) {
  // ClearCostmapRecovery's rule: hits whose cell centre is outside the square of side
  // reset_distance centred on the robot are freed, the others kept (oracle: every cell by hand).
  const CSpace cs = cspaceOf(0.15, 0.05);
  const GridInfo& gi = cs.cls.info();
  HitLayerOptions o;
  o.hit_radius = 0.1;
  HitLayer h(cs, o);
  h.add({Pose2D{1.0, 0.8, 0.0}, Pose2D{1.5, 0.8, 0.0}, Pose2D{2.6, 0.8, 0.0}}, 0.0);
  const Grid<std::uint8_t> before = [&] {
    Grid<std::uint8_t> g(gi, 0);
    for (std::size_t i = 0; i < g.size(); ++i) g[i] = h.isHit(gi.cellOf(i));
    return g;
  }();
  const std::size_t n = h.count();
  ASSERT_GT(n, 10u);
  const double rx = 1.2, ry = 0.8, side = 1.0;  // keeps x in [0.7, 1.7]
  const std::uint64_t v0 = h.version();
  const std::vector<Cell> freed = h.clearOutside(rx, ry, side);
  EXPECT_GT(h.version(), v0);  // something changed
  std::size_t kept = 0, expect_freed = 0;
  for (std::size_t i = 0; i < before.size(); ++i) {
    if (!before[i]) continue;
    const Pose2D c = gi.cellCentre(gi.cellOf(i));
    const bool inside = std::fabs(c.x - rx) <= 0.5 * side && std::fabs(c.y - ry) <= 0.5 * side;
    EXPECT_EQ(h.isHit(gi.cellOf(i)), inside) << c.x << "," << c.y;
    kept += inside;
    expect_freed += !inside;
  }
  EXPECT_EQ(freed.size(), expect_freed);
  EXPECT_GT(expect_freed, 0u);  // the hit at x 2.6
  EXPECT_GT(kept, 0u);          // those at 1.0 and 1.5
  EXPECT_EQ(h.count(), kept);
  const std::uint64_t v1 = h.version();
  EXPECT_EQ(h.clearOutside(rx, ry, side).size(), 0u);
  EXPECT_EQ(h.version(), v1);  // nothing changed
  h.add({Pose2D{1.0, 0.8, 0.0}}, 1.0);  // cells seen again only: no new block, no change
  EXPECT_EQ(h.version(), v1);
  h.clear();
  EXPECT_GT(h.version(), v1);
}

TEST(HitLayer, OptionsRefuseNegativeOrNonFiniteValuesNamingTheField) {
  HitLayerOptions o;
  EXPECT_NO_THROW(o.validate());
  o.hit_lifetime = -1.0;
  try {
    o.validate();
    FAIL() << "hit_lifetime -1 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("hit_lifetime"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("-1"), std::string::npos) << e.what();
  }
  o.hit_lifetime = 3.0;
  o.hit_radius = std::nan("");
  try {
    o.validate();
    FAIL() << "hit_radius NaN accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("hit_radius"), std::string::npos) << e.what();
  }
  o.hit_radius = 0.16;
  EXPECT_NO_THROW(o.validate());
}

// What the global_planner node does with its obstacle layer: plans on the C-space with the hits.
TEST(HitLayer, TheGlobalPlannerOnTheMaskGoesAroundHitsAndBackOnceBeamsClearThem) {
  const CSpace cs = cspaceOf(0.15, 0.05);
  HitLayerOptions o;
  o.hit_radius = 0.16;
  HitLayer h(cs, o);
  navigation::GlobalPlanner gp(cs);
  const Pose2D start{0.5, 0.5, 0.0}, goal{3.5, 0.5, 0.0};
  const navigation::GlobalPlanResult free_run = gp.plan(start, goal);
  ASSERT_TRUE(free_run.found()) << free_run.summary();
  // The west face of a disc of 0.2 m at (2.2, 0.5) across the straight way.
  std::vector<Pose2D> face;
  for (int k = -6; k <= 6; ++k) {
    const double a = kPi + k * 0.12;
    face.push_back(Pose2D{2.2 + 0.2 * std::cos(a), 0.5 + 0.2 * std::sin(a), 0.0});
  }
  ASSERT_GT(h.add(face, 0.0).cells.size(), 0u);
  gp.setMask(h.mask());
  const navigation::GlobalPlanResult around = gp.plan(start, goal);
  ASSERT_TRUE(around.found()) << around.summary();
  const GridInfo& gi = cs.cls.info();
  for (const Cell& c : around.plan.cells) {
    EXPECT_FALSE(h.blocked(c)) << c.x << "," << c.y;
    const Pose2D w = gi.cellCentre(c);
    for (const Pose2D& p : face)  // no cell centre within the hit radius of a return
      EXPECT_GT(std::hypot(w.x - p.x, w.y - p.y), 0.16 - gi.resolution) << c.x << "," << c.y;
  }
  EXPECT_GT(around.plan.length, free_run.plan.length + 0.05);
  // The disc left: a scan from (1.0, 0.5) with no returns, its beams through the hits.
  std::vector<Pose2D> ends;
  for (int k = -20; k <= 20; ++k) ends.push_back(Pose2D{3.0, 0.5 + k * 0.04, 0.0});
  EXPECT_GT(h.clearAlongBeams(Pose2D{1.0, 0.5, 0.0}, {}, ends).size(), 0u);
  EXPECT_EQ(h.count(), 0u);
  gp.setMask(h.mask());
  const navigation::GlobalPlanResult back = gp.plan(start, goal);
  ASSERT_TRUE(back.found());
  EXPECT_NEAR(back.plan.length, free_run.plan.length, 1e-9);
}
