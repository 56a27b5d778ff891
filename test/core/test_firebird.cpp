// The Fire Bird V of seed 003's second chapter (core/sim/firebird.hpp, firebird_sim.hpp):
// the IR model against the chapter's Table 1, the threshold rules one by one at the printed
// values, the sensor geometry against exact distances, the seeded noise, the closed loop, and
// the 10x10 scenes of Figs. 3-4 (the hybrid DT + GJK planner) for both robot shapes.
#include <gtest/gtest.h>

#include <cmath>
#include <queue>
#include <random>

#include "harmonic_nav/core/collision/gjk_warm.hpp"
#include "harmonic_nav/core/dynamic_planner.hpp"
#include "harmonic_nav/core/planning/distance_transform.hpp"
#include "harmonic_nav/core/sim/firebird.hpp"
#include "harmonic_nav/core/sim/firebird_sim.hpp"

using namespace harmonic_nav;
using namespace harmonic_nav::sim;

namespace {

OccupancyGrid boxedGrid(int w, int h, double res) {
  GridInfo info;
  info.width = w;
  info.height = h;
  info.resolution = res;
  OccupancyGrid g(info, occupancy::kFree);
  for (int x = 0; x < w; ++x) g(x, 0) = g(x, h - 1) = occupancy::kOccupied;
  for (int y = 0; y < h; ++y) g(0, y) = g(w - 1, y) = occupancy::kOccupied;
  return g;
}

IrReadings row(int k) {
  IrReadings r{};
  for (int i = 0; i < kFireBirdIrCount; ++i) r[i] = kTable1[k][i];
  return r;
}

}  // namespace

// ---- Table 1 -------------------------------------------------------------------------------

TEST(FireBirdIr, FitReproducesTable1WithinThreeCounts) {
  const IrFit fit = fitTable1();
  std::printf("%s\n", fit.summary().c_str());
  // The table's own scatter: a sensor facing nothing reads up to 3 counts apart between rows
  // (IR6 249..252 in rows with nothing at its back-right), so 3 counts is the bar.
  EXPECT_LE(fit.max_error, 3.0);
  EXPECT_LE(fit.rms_error, 1.5);
  for (int k = 0; k < kTable1Rows; ++k)
    for (int i = 0; i < kFireBirdIrCount; ++i)
      EXPECT_NEAR(fit.model.expected(i, fit.ranges[k][i]), kTable1[k][i], 3.5)
          << kTable1Situations[k] << " IR" << i + 1;
  // The facing sensor sees its board at exactly d_ref (the scene's construction).
  EXPECT_NEAR(fit.ranges[1][2], 0.10, 1e-9);  // front: IR3
  EXPECT_NEAR(fit.ranges[4][0], 0.10, 1e-9);  // left: IR1
  EXPECT_NEAR(fit.ranges[5][4], 0.10, 1e-9);  // right: IR5
  EXPECT_NEAR(fit.ranges[7][6], 0.10, 1e-9);  // back: IR7
  // Monotone: never a lower reading for a farther return; no return reads the base.
  for (int i = 0; i < kFireBirdIrCount; ++i) {
    EXPECT_GE(fit.model.drop[i], 0.0);
    for (double d = 0.0; d < 0.8; d += 0.005)
      EXPECT_LE(fit.model.expected(i, d), fit.model.expected(i, d + 0.005) + 1e-12);
    EXPECT_NEAR(fit.model.expected(i, std::numeric_limits<double>::infinity()), fit.model.base[i],
                1e-12);
  }
}

TEST(FireBirdIr, ModelledScenesFireTheRulesTheTextAssigns) {
  // Table 1's scenes through rays, the fitted model and the rules (noise-free): an obstacle at
  // front turns, front+left turns right, front+right turns left, back speeds up, one side only
  // or none keeps following.
  const FireBirdOptions o;
  const IrFit fit = fitTable1(o);
  FireBirdOptions clean = o;
  clean.ir_noise = 0.0;
  std::mt19937 rng(1);
  const FireBirdRule expect[kTable1Rows] = {
      FireBirdRule::kNone,           FireBirdRule::kFront, FireBirdRule::kFrontLeft,
      FireBirdRule::kFrontRight,     FireBirdRule::kNone,  FireBirdRule::kNone,
      FireBirdRule::kFrontLeftRight, FireBirdRule::kBack};
  for (int k = 0; k < kTable1Rows; ++k) {
    Pose2D robot;
    const OccupancyGrid g = table1Scene(kTable1Sides[k], o, robot);
    const IrReadings ir = readIr(fit.model, g, robot, clean, rng);
    EXPECT_EQ(decideFireBird(ir, 0, FireBirdThresholds()).rule, expect[k]) << kTable1Situations[k];
  }
}

// ---- The rules, one by one at the printed thresholds
// ---------------------------------------------

TEST(FireBirdRules, PrintedTableRowsDecideAsTheText) {
  const FireBirdThresholds t;
  EXPECT_EQ(decideFireBird(row(0), 0, t).action, FireBirdAction::kFollow);     // no obstacle
  EXPECT_EQ(decideFireBird(row(1), 0, t).rule, FireBirdRule::kFront);          // IR3 = 229
  EXPECT_EQ(decideFireBird(row(2), 0, t).action, FireBirdAction::kTurnRight);  // IR1 228, IR3 229
  EXPECT_EQ(decideFireBird(row(3), 0, t).action, FireBirdAction::kTurnLeft);   // IR5 242, IR3 229
  EXPECT_EQ(decideFireBird(row(4), 0, t).action, FireBirdAction::kFollow);     // left only
  EXPECT_EQ(decideFireBird(row(5), 0, t).action, FireBirdAction::kFollow);     // right only
  EXPECT_EQ(decideFireBird(row(7), 0, t).action, FireBirdAction::kSpeedUp);    // IR7 = 246
  // The printed "front, left and right" row has IR3 = 231, above 229: no front rule fires.
  EXPECT_EQ(decideFireBird(row(6), 0, t).action, FireBirdAction::kFollow);
}

TEST(FireBirdRules, FrontTurnsAtIr3Of229) {
  const FireBirdThresholds t;
  IrReadings ir = row(0);
  ir[2] = 230;
  EXPECT_EQ(decideFireBird(ir, 0, t).action, FireBirdAction::kFollow);
  ir[2] = 229;
  EXPECT_EQ(decideFireBird(ir, 0, t, true).action, FireBirdAction::kTurnLeft);
  EXPECT_EQ(decideFireBird(ir, 0, t, false).action, FireBirdAction::kTurnRight);
  ir[2] = 100;
  EXPECT_EQ(decideFireBird(ir, 0, t).rule, FireBirdRule::kFront);
}

TEST(FireBirdRules, FrontAndLeftTurnsRightAtIr1Of228) {
  const FireBirdThresholds t;
  IrReadings ir = row(0);
  ir[2] = 229;
  ir[0] = 229;
  EXPECT_EQ(decideFireBird(ir, 0, t, true).action,
            FireBirdAction::kTurnLeft);  // IR1 not yet: plain front
  ir[0] = 228;
  EXPECT_EQ(decideFireBird(ir, 0, t, true).action,
            FireBirdAction::kTurnRight);  // even when left is preferred
  EXPECT_EQ(decideFireBird(ir, 0, t, true).rule, FireBirdRule::kFrontLeft);
  ir[2] = 230;  // left alone does not turn
  EXPECT_EQ(decideFireBird(ir, 0, t).action, FireBirdAction::kFollow);
}

TEST(FireBirdRules, FrontAndRightTurnsLeftAtIr5Of242) {
  const FireBirdThresholds t;
  IrReadings ir = row(0);
  ir[2] = 229;
  ir[4] = 243;
  EXPECT_EQ(decideFireBird(ir, 0, t, false).action, FireBirdAction::kTurnRight);
  ir[4] = 242;
  EXPECT_EQ(decideFireBird(ir, 0, t, false).action, FireBirdAction::kTurnLeft);
  EXPECT_EQ(decideFireBird(ir, 0, t, false).rule, FireBirdRule::kFrontRight);
  ir[2] = 230;
  EXPECT_EQ(decideFireBird(ir, 0, t).action, FireBirdAction::kFollow);
}

TEST(FireBirdRules, FrontLeftAndRightTurnsBack) {
  IrReadings ir = row(0);
  ir[2] = 229, ir[0] = 228, ir[4] = 242;
  EXPECT_EQ(decideFireBird(ir, 0, FireBirdThresholds()).action, FireBirdAction::kTurnBack);
}

TEST(FireBirdRules, BackSpeedsUpAtIr7Of246UnlessTheFrontIsBlocked) {
  const FireBirdThresholds t;
  IrReadings ir = row(0);
  ir[6] = 247;
  EXPECT_EQ(decideFireBird(ir, 0, t).action, FireBirdAction::kFollow);
  ir[6] = 246;
  EXPECT_EQ(decideFireBird(ir, 0, t).action, FireBirdAction::kSpeedUp);
  ir[5] = ir[7] = 0;  // IR6 and IR8 have no printed threshold
  ir[6] = 247;
  EXPECT_EQ(decideFireBird(ir, 0, t).action, FireBirdAction::kFollow);
  ir[6] = 246;
  ir[2] = 229;  // an obstacle ahead too: turning comes first
  EXPECT_EQ(decideFireBird(ir, 0, t).rule, FireBirdRule::kFront);
}

TEST(FireBirdRules, WhiteLineStopsBeforeEverything) {
  const FireBirdThresholds t;
  IrReadings ir = row(0);
  ir[2] = 0, ir[0] = 0, ir[4] = 0, ir[6] = 0;
  EXPECT_EQ(decideFireBird(ir, 127, t).action, FireBirdAction::kTurnBack);
  EXPECT_EQ(decideFireBird(ir, 128, t).action, FireBirdAction::kStop);
  EXPECT_EQ(decideFireBird(row(0), 255, t).rule, FireBirdRule::kWhiteLine);
  FireBirdThresholds bad;
  bad.ir3 = 256;
  EXPECT_THROW(bad.validate(), InputError);
}

// ---- Sensors ------------------------------------------------------------------------------------

TEST(FireBirdIr, SensorsSitOnTheRimAndMeasureExactDistances) {
  // 2 m x 2 m box at 1 cm, robot at the centre facing +x: every sensor sees the wall it faces.
  const OccupancyGrid g = boxedGrid(200, 200, 0.01);
  FireBirdOptions o;
  o.ir_max_range = 2.0;
  const Pose2D p{1.0, 1.0, 0.0};
  const auto d = irRanges(g, p, o);
  const double wall = 0.99 - o.radius;  // inner face of the border cells, from the rim
  EXPECT_NEAR(d[2], wall, 1e-9);        // IR3 front
  EXPECT_NEAR(d[0], wall, 1e-9);        // IR1 left
  EXPECT_NEAR(d[4], wall, 1e-9);        // IR5 right
  EXPECT_NEAR(d[6], wall, 1e-9);        // IR7 back
  const double diag = (0.99 - o.radius / std::sqrt(2.0)) * std::sqrt(2.0);
  for (int i : {1, 3, 5, 7}) EXPECT_NEAR(d[i], diag, 1e-9) << "IR" << i + 1;
  // Turned by 90 degrees, IR3 looks along +y: add a board at y = 1.3 and only IR3 sees it.
  OccupancyGrid h = g;
  for (int x = 60; x < 140; ++x) h(x, 130) = occupancy::kOccupied;
  const auto e = irRanges(h, Pose2D{1.0, 1.0, kPi / 2}, o);
  EXPECT_NEAR(e[2], 0.30 - o.radius, 1e-9);
  EXPECT_NEAR(e[0], wall, 1e-9);
  // Beyond the range: no return.
  o.ir_max_range = 0.5;
  EXPECT_FALSE(std::isfinite(irRanges(g, p, o)[2]));
}

TEST(FireBirdIr, NoiseIsSeededAndHasTheGivenSpread) {
  const IrFit fit = fitTable1();
  std::mt19937 a(7), b(7);
  double s = 0, ss = 0;
  const int n = 4000;
  for (int k = 0; k < n; ++k) {
    const int ra = fit.model.reading(2, 0.12, 1.0, a), rb = fit.model.reading(2, 0.12, 1.0, b);
    ASSERT_EQ(ra, rb);
    s += ra, ss += double(ra) * ra;
  }
  const double mean = s / n, sd = std::sqrt(ss / n - mean * mean);
  EXPECT_NEAR(mean, fit.model.expected(2, 0.12), 0.1);
  EXPECT_NEAR(sd, std::sqrt(1.0 + 1.0 / 12.0), 0.1);  // N(0, 1) plus rounding
  EXPECT_EQ(fit.model.reading(2, 0.12, 0.0, a), std::lround(fit.model.expected(2, 0.12)));
  FireBirdOptions bad;
  bad.ir_noise = -1;
  EXPECT_THROW(bad.validate(), InputError);
}

// ---- The closed loop ----------------------------------------------------------------------------

namespace {

// A 4 m x 2 m hall at 2 cm, the DT over the cells a 0.13 m disc fits in, goal at (3.5, 1).
struct Hall {
  OccupancyGrid map = boxedGrid(200, 100, 0.02);
  Pose2D goal{3.5, 1.0, 0.0};
  Grid<double> dist;
  Hall() {
    const dynamic::WallIndex walls(map, dynamic::ShapeMaskOptions());
    const Grid<std::uint8_t> mask = dynamic::shapeFreeMask(walls, collision::Shape::disc(0.13));
    Cell g;
    map.info().worldToCell(goal.x, goal.y, g);
    dist = planning::distanceTransform(mask, {g}).value;
  }
};

MovingObstacle disc(const std::string& id, double x, double y, double vx, double vy,
                    double r = 0.1) {
  MovingObstacle o;
  o.id = id;
  o.shape.radius = r;
  o.pose = Pose2D{x, y, 0.0};
  o.velocity = Twist2D{vx, vy, 0.0};
  return o;
}

}  // namespace

TEST(FireBirdSim, FreeHallReachesTheWhiteLineAlongTheDt) {
  const Hall h;
  const FireBirdSim sim(h.map, h.dist, h.goal);
  ObstacleLayer layer;
  layer.setStatic(h.map);
  const FireBirdRun r = sim.run(Pose2D{0.5, 1.0, 0.0}, layer);
  std::printf("free hall: %s\n", r.summary().c_str());
  EXPECT_EQ(r.status, FireBirdStatus::kReached);
  EXPECT_EQ(r.bumps, 0);
  EXPECT_LE(r.goal_error_m, FireBirdSimOptions().goal_radius + 0.02);
  EXPECT_NEAR(r.path_length_m, 3.0 - FireBirdSimOptions().goal_radius, 0.05);
  // At cruise speed (0.15 m/s) the 2.9 m take about 19 s.
  EXPECT_NEAR(r.time_s, 2.9 / 0.15, 1.0);
  EXPECT_EQ(r.rule_events[static_cast<int>(FireBirdRule::kFront)], 0);
}

TEST(FireBirdSim, ObstacleAheadTurnsAtTheIr3ThresholdAndIsPassed) {
  const Hall h;
  const FireBirdSim sim(h.map, h.dist, h.goal);
  ObstacleLayer layer;
  layer.setStatic(h.map);
  Footprint body;
  body.radius = 0.08;
  // A static board-like obstacle across the path at x = 2: the DT does not know it.
  MovingObstacle o = disc("block", 2.0, 1.0, 0.0, 0.0, 0.12);
  ASSERT_EQ(layer.add(o, body, Pose2D{0.5, 1.0, 0.0}), ObstacleStatus::kAdded);
  const FireBirdRun r = sim.run(Pose2D{0.5, 1.0, 0.0}, layer);
  std::printf("obstacle ahead: %s, min clearance %.3f m\n", r.summary().c_str(),
              r.min_obstacle_clearance_m);
  EXPECT_EQ(r.status, FireBirdStatus::kReached);
  EXPECT_GE(r.rule_events[static_cast<int>(FireBirdRule::kFront)], 1);
  EXPECT_GT(r.min_obstacle_clearance_m, 0.0);
  // The first turn came at IR3 <= 229, i.e. (fitted model) within ~0.10 m of the obstacle's
  // painted cells: find the first pose where the heading left the x axis.
  double x_turn = 0;
  for (const Pose2D& p : r.trail)
    if (std::abs(p.yaw) > 0.05) {
      x_turn = p.x;
      break;
    }
  const double face = 2.0 - 0.12 - 0.02;  // painted cells reach up to one cell beyond the disc
  EXPECT_NEAR(face - (x_turn + 0.08), 0.10, 0.04) << "turned at x = " << x_turn;
}

TEST(FireBirdSim, ObstacleFromBehindMakesItSpeedUp) {
  const Hall h;
  const FireBirdSim sim(h.map, h.dist, h.goal);
  ObstacleLayer layer;
  layer.setStatic(h.map);
  Footprint body;
  body.radius = 0.08;
  // Faster than the robot's cruise, right behind it, same direction.
  ASSERT_EQ(layer.add(disc("chaser", 0.3, 1.0, 0.2, 0.0, 0.08), body, Pose2D{0.6, 1.0, 0.0}),
            ObstacleStatus::kAdded);
  const FireBirdRun r = sim.run(Pose2D{0.6, 1.0, 0.0}, layer);
  std::printf("chased: %s\n", r.summary().c_str());
  EXPECT_EQ(r.status, FireBirdStatus::kReached);
  EXPECT_GT(r.speed_up_steps, 0);
  EXPECT_GE(r.rule_events[static_cast<int>(FireBirdRule::kBack)], 1);
  EXPECT_EQ(r.bumps, 0);
}

TEST(FireBirdSim, CrossingObstaclesSeededRunsReach) {
  const Hall h;
  int reached = 0;
  for (unsigned seed = 1; seed <= 6; ++seed) {
    FireBirdSimOptions so;
    so.seed = seed;
    const FireBirdSim sim(h.map, h.dist, h.goal, FireBirdOptions(), FireBirdThresholds(), so);
    ObstacleMotionOptions mo;
    mo.robot_gap = 0.02;
    mo.seed = seed;
    ObstacleLayer layer(mo);
    layer.setStatic(h.map);
    RandomObstacleOptions ro;
    ro.count = 3;
    ro.radius = 0.1;
    ro.speed = 0.1;
    ro.clearance = 0.4;
    ro.seed = seed;
    Footprint body;
    body.radius = 0.08;
    layer.addRandom(ro, body, Pose2D{0.5, 1.0, 0.0});
    const FireBirdRun r = sim.run(Pose2D{0.5, 1.0, 0.0}, layer);
    std::printf("seed %u: %s, min obstacle clearance %.3f m\n", seed, r.summary().c_str(),
                r.min_obstacle_clearance_m);
    reached += r.status == FireBirdStatus::kReached ? 1 : 0;
    EXPECT_GE(r.min_obstacle_clearance_m, 0.0);
    EXPECT_LE(r.bumps, 5);  // a single IR3 ray misses off-centre obstacles now and then
  }
  EXPECT_EQ(reached, 6);
}

// ---- Figs. 3-4: the 10x10 grid world with the triangular and the square robot
// --------------------

namespace {

std::vector<collision::Vec2> pts(std::initializer_list<std::pair<double, double>> l, double dx,
                                 double dy) {
  std::vector<collision::Vec2> o;
  for (const auto& p : l) o.emplace_back(p.first + dx, p.second + dy);
  return o;
}

}  // namespace

TEST(SeedFigures, TenByTenScenesReachTheGoalWithoutCollisionForBothShapes) {
  // Seed 003, section 6: 10x10 grid, one convex obstacle (the worked example's quadrilateral),
  // goal top right; robot the worked example's triangle, or a unit square, placed by their
  // vertex (2,3); one grid point per iteration for both.
  using collision::ConvexPolygon;
  using collision::Shape;
  GridInfo info;
  info.width = info.height = 10;
  info.resolution = 1.0;
  info.origin.x = info.origin.y = -0.5;
  const OccupancyGrid map(info, occupancy::kFree);
  const Shape triangle =
      Shape::polygon(ConvexPolygon::hullOf(pts({{1, 2}, {0, 3}, {2, 3}}, -2, -3)));
  const Shape square =
      Shape::polygon(ConvexPolygon::hullOf(pts({{1, 2}, {2, 2}, {2, 3}, {1, 3}}, -2, -3)));
  const Shape quad =
      Shape::polygon(ConvexPolygon::hullOf(pts({{3, 2}, {4, 1}, {3, 4}, {5, 3}}, -3, -2)));
  const Cell start{2, 3}, goal{9, 9};
  const dynamic::GoalDistanceFn dt = [](const Grid<std::uint8_t>& m, const Cell& g) {
    return planning::distanceTransform(m, {g}).value;
  };
  for (const Shape* robot : {&triangle, &square}) {
    const dynamic::DynamicPlanner planner(map, *robot, goal, dt);
    int waits = 0;
    for (unsigned seed = 1; seed <= 30; ++seed) {
      std::vector<dynamic::DynamicObstacle> obs = {{quad, Cell{3, 2}}};
      dynamic::ScenarioOptions so;
      so.seed = seed;
      so.max_steps = 200;
      so.obstacles_avoid_robot = true;
      const dynamic::ScenarioResult r = dynamic::runScenario(planner, start, obs, so);
      ASSERT_EQ(r.status, dynamic::ScenarioStatus::kReached) << r.summary;
      EXPECT_EQ(r.collisions, 0) << r.summary;
      EXPECT_EQ(r.robot_path.back(), goal);
      EXPECT_GT(r.min_obstacle_clearance_m, 0.0) << r.summary;
      // At least the 7 diagonal steps of the free path from (2,3) to (9,9) (7 east, 6 north).
      EXPECT_GE(r.moves, 7);
      waits += r.waits;
    }
    std::printf("%s: 30 seeds reached, %d waits in all\n",
                robot == &triangle ? "triangle" : "square", waits);
  }
}

TEST(SeedFigures, WarmStartedGjkAgreesWithTheColdStartAndNeedsFewerSupportCalls) {
  // A pair moving coherently: a square sliding past a triangle in small steps, as two robots
  // do between time steps.
  using collision::PlacedShape;
  using collision::Shape;
  const Shape a = Shape::box(0.3, 0.3);
  const Shape b = Shape::polygon(
      collision::ConvexPolygon::hullOf(pts({{0.2, 0}, {-0.1, 0.15}, {-0.1, -0.15}}, 0, 0)));
  collision::GjkWarmStart warm;
  long cold = 0;
  for (int k = 0; k <= 200; ++k) {
    const double x = -1.0 + 0.01 * k;
    const PlacedShape pa(a, Pose2D{0, 0, 0}),
        pb(b, Pose2D{x, 0.1 + 0.2 * std::sin(0.05 * k), 0.02 * k});
    const collision::GjkTrace c =
        collision::intersectGjkTraced(pa, pb, collision::GjkStart::kDefault);
    const collision::CollisionStatus w = warm.intersect(0, pa, pb);
    ASSERT_EQ(c.status, w) << "step " << k;
    // Against the project's exact GJK distance, away from touching.
    const collision::Separation s = collision::distance(pa, pb);
    if (s.distance > 1e-6 || s.status == collision::CollisionStatus::kIntersecting) {
      EXPECT_EQ(s.status, w) << k;
    }
    cold += c.support_calls;
  }
  std::printf("warm start: %ld support calls, cold %ld\n", warm.supportCalls(), cold);
  EXPECT_LT(warm.supportCalls(), cold);
}
