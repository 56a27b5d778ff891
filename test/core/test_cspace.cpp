// C-space and costmap_2d-compatible costs against an independent brute-force computation of
// the same rules (nearest obstacle by scanning every obstacle cell, costmap_2d's computeCost
// written out here), on random grids and on real maps.
#include "harmonic_nav/core/cspace.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "harmonic_nav/core/map_io.hpp"

using harmonic_nav::Cell;
using harmonic_nav::CSpace;
using harmonic_nav::CSpaceOptions;
using harmonic_nav::CSpaceStatus;
using harmonic_nav::OccupancyGrid;
using harmonic_nav::UnknownPolicy;
namespace cost = harmonic_nav::cost;
namespace cspace = harmonic_nav::cspace;

namespace {

// costmap_2d InflationLayer::computeCost, written out: `distance` in cells.
unsigned char costmapComputeCost(double distance, double resolution, double inscribed_radius,
                                 double weight) {
  unsigned char c = 0;
  if (distance == 0)
    c = 254;
  else if (distance * resolution <= inscribed_radius)
    c = 253;
  else {
    const double euclidean_distance = distance * resolution;
    const double factor = std::exp(-1.0 * weight * (euclidean_distance - inscribed_radius));
    c = static_cast<unsigned char>((253 - 1) * factor);
  }
  return c;
}

struct Expected {
  std::uint8_t cls;
  std::uint8_t cost;
  double d;  // metres
};

// The rules of cspace.hpp, cell by cell, with the nearest obstacle found by brute force.
std::vector<Expected> bruteForce(const OccupancyGrid& map, const CSpaceOptions& o) {
  const auto& info = map.info();
  auto seed = [&](std::size_t i) {
    return map[i] >= o.occupied_threshold || (map[i] < 0 && o.unknown == UnknownPolicy::kObstacle);
  };
  std::vector<Cell> obstacles;
  for (std::size_t i = 0; i < map.size(); ++i)
    if (seed(i)) obstacles.push_back(info.cellOf(i));
  const double r = o.robot_radius + o.tolerance;
  std::vector<Expected> out(map.size());
  for (std::size_t i = 0; i < map.size(); ++i) {
    const Cell c = info.cellOf(i);
    double best = std::numeric_limits<double>::infinity();
    for (const Cell& ob : obstacles)
      best = std::min(best, std::hypot(double(c.x - ob.x), double(c.y - ob.y)));
    const double d = best * info.resolution;
    Expected e;
    e.d = d;
    const bool blocked = best * info.resolution <= r;  // includes d == 0
    unsigned char k =
        std::isinf(best) ? 0 : costmapComputeCost(best, info.resolution, r, o.cost_scaling_factor);
    if (o.costmap_cell_cutoff) {
      // costmap_2d: cells farther than cell_inflation_radius_ = ceil(inflation / res) are not
      // queued.
      if (best > std::max(0.0, std::ceil(o.inflation_radius / info.resolution))) k = 0;
    } else if (d > o.inflation_radius) {
      k = 0;
    }
    if (map[i] < 0 && o.unknown == UnknownPolicy::kUnknown) {
      e.cls = blocked ? cspace::kObstacle : cspace::kUnknown;
      e.cost = blocked ? 253 : 255;
    } else {
      e.cls = blocked ? cspace::kObstacle : cspace::kFree;
      e.cost = k;
    }
    out[i] = e;
  }
  return out;
}

void expectMatches(const OccupancyGrid& map, const CSpaceOptions& o, const std::string& what,
                   const std::vector<std::size_t>* sample = nullptr) {
  const CSpace cs = harmonic_nav::buildCSpace(map, o);
  ASSERT_TRUE(cs.cls.info().sameFrame(map.info()));
  ASSERT_TRUE(cs.cost.info().sameFrame(map.info()));
  ASSERT_TRUE(cs.clearance.info().sameFrame(map.info()));
  EXPECT_DOUBLE_EQ(cs.grow_radius, o.robot_radius + o.tolerance);
  const auto exp = bruteForce(map, o);
  auto check = [&](std::size_t i) {
    const Cell c = map.info().cellOf(i);
    ASSERT_EQ(int(cs.cls[i]), int(exp[i].cls))
        << what << " cls at " << c.x << "," << c.y << " d " << exp[i].d;
    ASSERT_EQ(int(cs.cost[i]), int(exp[i].cost))
        << what << " cost at " << c.x << "," << c.y << " d " << exp[i].d;
    if (std::isinf(exp[i].d))
      ASSERT_TRUE(std::isinf(cs.clearance[i])) << what;
    else
      ASSERT_NEAR(cs.clearance[i], exp[i].d, 1e-6 * (1.0 + exp[i].d)) << what;
  };
  if (sample) {
    for (std::size_t i : *sample) {
      check(i);
      if (::testing::Test::HasFatalFailure()) return;
    }
  } else {
    for (std::size_t i = 0; i < map.size(); ++i) {
      check(i);
      if (::testing::Test::HasFatalFailure()) return;
    }
  }
  // Summary counts agree with the grids.
  std::size_t blocked = 0, unknown = 0, freec = 0, lethal = 0;
  for (std::size_t i = 0; i < map.size(); ++i) {
    blocked += cs.cls[i] == cspace::kObstacle;
    unknown += cs.cls[i] == cspace::kUnknown;
    freec += cs.cls[i] == cspace::kFree;
    lethal += cs.cost[i] == cost::kLethal;
  }
  EXPECT_EQ(cs.counts.blocked, blocked);
  EXPECT_EQ(cs.counts.unknown, unknown);
  EXPECT_EQ(cs.counts.free, freec);
  EXPECT_EQ(cs.counts.obstacle_cells, lethal);
  EXPECT_EQ(cs.counts.cells, map.size());
  EXPECT_EQ(cs.status, freec > 0 ? CSpaceStatus::kOk : CSpaceStatus::kNoFreeSpace);
}

OccupancyGrid randomMap(int w, int h, double res, double p_occ, double p_unknown,
                        std::uint32_t seed) {
  OccupancyGrid m(w, h, res, 0);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<int> mid(1, 99);
  for (auto& v : m) {
    const double r = u(rng);
    if (r < p_occ)
      v = 100;
    else if (r < p_occ + p_unknown)
      v = -1;
    else
      v = static_cast<std::int8_t>(u(rng) < 0.2 ? mid(rng) : 0);  // some in-between values
  }
  return m;
}

TEST(CSpaceOptions, DefaultsAreValid) { EXPECT_NO_THROW(CSpaceOptions().validate()); }

void expectBadField(const CSpaceOptions& o, const std::string& field) {
  try {
    o.validate();
    FAIL() << "expected std::invalid_argument naming " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
  EXPECT_THROW(harmonic_nav::buildCSpace(OccupancyGrid(3, 3, 0.05, 0), o), std::invalid_argument);
}

TEST(CSpaceOptions, ValidateNamesTheBadField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  CSpaceOptions o;
  o.robot_radius = -0.1;
  expectBadField(o, "robot_radius");
  o = CSpaceOptions();
  o.robot_radius = nan;
  expectBadField(o, "robot_radius");
  o = CSpaceOptions();
  o.tolerance = -1e-3;
  expectBadField(o, "tolerance");
  o = CSpaceOptions();
  o.tolerance = nan;
  expectBadField(o, "tolerance");
  o = CSpaceOptions();
  o.inflation_radius = 0.1;  // < robot_radius 0.2
  expectBadField(o, "inflation_radius");
  o = CSpaceOptions();
  o.inflation_radius = inf;
  expectBadField(o, "inflation_radius");
  o = CSpaceOptions();
  o.cost_scaling_factor = -2.0;
  expectBadField(o, "cost_scaling_factor");
  o = CSpaceOptions();
  o.cost_scaling_factor = nan;
  expectBadField(o, "cost_scaling_factor");
  o = CSpaceOptions();
  o.occupied_threshold = 0;
  expectBadField(o, "occupied_threshold");
  o.occupied_threshold = 101;
  expectBadField(o, "occupied_threshold");
  o = CSpaceOptions();
  o.unknown = static_cast<UnknownPolicy>(7);
  expectBadField(o, "unknown");
}

TEST(UnknownPolicy, StringsRoundTrip) {
  for (UnknownPolicy p : {UnknownPolicy::kFree, UnknownPolicy::kObstacle, UnknownPolicy::kUnknown})
    EXPECT_EQ(harmonic_nav::unknownPolicyFromString(harmonic_nav::toString(p)), p);
  EXPECT_STREQ(harmonic_nav::toString(UnknownPolicy::kFree), "free");
  EXPECT_THROW(harmonic_nav::unknownPolicyFromString("lethal"), std::invalid_argument);
}

TEST(InflationCost, MatchesCostmapComputeCost) {
  // costmap_2d evaluates at cell distances hypot(i, j); compare over a range of them.
  const double res = 0.05, inscribed = 0.2, inflation = 0.55, w = 10.0;
  for (int i = 0; i <= 12; ++i)
    for (int j = 0; j <= 12; ++j) {
      const double dc = std::hypot(double(i), double(j));
      unsigned char expect = costmapComputeCost(dc, res, inscribed, w);
      if (dc * res > inflation) expect = 0;
      EXPECT_EQ(int(harmonic_nav::inflationCost(dc * res, inscribed, inflation, w)), int(expect))
          << "cell offset " << i << "," << j;
    }
}

TEST(InflationCost, BoundariesAndShape) {
  EXPECT_EQ(harmonic_nav::inflationCost(0.0, 0.2, 0.55, 10.0), cost::kLethal);
  EXPECT_EQ(harmonic_nav::inflationCost(0.2, 0.2, 0.55, 10.0), cost::kInscribed);  // bound included
  EXPECT_EQ(harmonic_nav::inflationCost(0.2 + 1e-12, 0.2, 0.55, 10.0), 251);     // 252 * (1 - eps)
  EXPECT_EQ(harmonic_nav::inflationCost(0.55 + 1e-12, 0.2, 0.55, 10.0), 0);      // beyond: 0
  // At d = inscribed + 0.35 the factor is exp(-3.5) = 0.030197..., 252 * that = 7.6.
  EXPECT_EQ(harmonic_nav::inflationCost(0.55, 0.2, 0.55, 10.0), 7);
  EXPECT_EQ(harmonic_nav::inflationCost(std::numeric_limits<double>::infinity(), 0.2, 0.55, 10.0),
            0);
  EXPECT_EQ(harmonic_nav::inflationCost(std::nan(""), 0.2, 0.55, 10.0), 0);
  // Scaling factor 0: flat 252 out to the inflation radius.
  EXPECT_EQ(harmonic_nav::inflationCost(0.5, 0.2, 0.55, 0.0), 252);
  int prev = 254;
  for (double d = 0.0; d < 1.0; d += 0.001) {
    const int c = harmonic_nav::inflationCost(d, 0.2, 0.55, 10.0);
    EXPECT_LE(c, prev) << "non-increasing at d = " << d;
    prev = c;
  }
}

TEST(CSpace, GrowRuleIsInclusiveCellCentreDistance) {
  // One obstacle cell in the middle of a 21 x 21 grid at 5 cm; robot radius 0.2 m = 4 cells.
  // A cell is blocked when its centre is within 0.2 m of the obstacle's centre, bound included:
  // the blocked set is the lattice disc dx^2 + dy^2 <= 16, 49 cells (Gauss's circle problem
  // N(4) = 49), as costmap_2d's inscribed rule (distance * resolution <= inscribed_radius).
  OccupancyGrid m(21, 21, 0.05, 0);
  m(10, 10) = 100;
  CSpaceOptions o;
  o.robot_radius = 0.2;
  o.unknown = UnknownPolicy::kUnknown;
  CSpace cs = harmonic_nav::buildCSpace(m, o);
  EXPECT_EQ(cs.counts.blocked, 49u);
  EXPECT_EQ(cs.cls(14, 10), cspace::kObstacle);  // 4 cells: exactly 0.2 m
  EXPECT_EQ(cs.cls(10, 6), cspace::kObstacle);
  EXPECT_EQ(cs.cls(14, 11), cspace::kFree);      // sqrt(17) cells
  EXPECT_EQ(cs.cls(13, 13), cspace::kFree);      // sqrt(18) cells
  EXPECT_EQ(cs.cost(10, 10), cost::kLethal);
  EXPECT_EQ(cs.cost(14, 10), cost::kInscribed);
  EXPECT_LT(cs.cost(14, 11), cost::kInscribed);
  EXPECT_GT(cs.cost(14, 11), 0);
  EXPECT_EQ(cs.counts.obstacle_cells, 1u);
  // With a tolerance of 0.05 m the radius is 5 cells: N(5) = 81.
  o.tolerance = 0.05;
  o.inflation_radius = 0.6;
  cs = harmonic_nav::buildCSpace(m, o);
  EXPECT_EQ(cs.counts.blocked, 81u);
  EXPECT_DOUBLE_EQ(cs.grow_radius, 0.25);
  // Zero radius: only the obstacle cell itself.
  o.robot_radius = 0.0;
  o.tolerance = 0.0;
  cs = harmonic_nav::buildCSpace(m, o);
  EXPECT_EQ(cs.counts.blocked, 1u);
}

TEST(CSpace, RandomGridsMatchBruteForceForEveryPolicy) {
  std::uint32_t seed = 7;
  for (UnknownPolicy p : {UnknownPolicy::kFree, UnknownPolicy::kObstacle, UnknownPolicy::kUnknown})
    for (double res : {0.05, 0.1, 0.025})
      for (double p_occ : {0.003, 0.03, 0.2}) {
        const OccupancyGrid m = randomMap(53, 41, res, p_occ, 0.15, seed++);
        CSpaceOptions o;
        o.unknown = p;
        o.robot_radius = 0.17;
        o.tolerance = 0.03;
        o.inflation_radius = 0.45;
        o.cost_scaling_factor = 6.0;
        std::ostringstream what;
        what << "policy " << harmonic_nav::toString(p) << " res " << res << " p_occ " << p_occ;
        expectMatches(m, o, what.str());
        if (HasFatalFailure()) return;
      }
}

TEST(CSpace, OccupiedThresholdAndLargeInflation) {
  // A threshold of 50 makes the in-between values >= 50 obstacles; an inflation radius of many
  // cells exercises long cost tails.
  const OccupancyGrid m = randomMap(70, 30, 0.05, 0.01, 0.1, 321);
  CSpaceOptions o;
  o.occupied_threshold = 50;
  o.robot_radius = 0.3;
  o.inflation_radius = 1.5;
  o.cost_scaling_factor = 2.5;
  expectMatches(m, o, "threshold 50, inflation 1.5 m");
}

TEST(CSpace, CostmapCellCutoffOption) {
  // inflation_radius 0.53 m at 5 cm: costmap_2d's cell_inflation_radius_ is ceil(10.6) = 11
  // cells, so a cell 11 cells (0.55 m) from the obstacle still gets (unsigned char)(252 *
  // exp(-10 * 0.35)) = 7 there, and 0 here by default (0.55 > 0.53).
  OccupancyGrid m(40, 3, 0.05, 0);
  m(0, 1) = 100;
  CSpaceOptions o;
  o.inflation_radius = 0.53;
  CSpace cs = harmonic_nav::buildCSpace(m, o);
  EXPECT_EQ(cs.cost(10, 1), 12);  // 0.5 m: 252 * exp(-3) = 12.5
  EXPECT_EQ(cs.cost(11, 1), 0);
  o.costmap_cell_cutoff = true;
  cs = harmonic_nav::buildCSpace(m, o);
  EXPECT_EQ(cs.cost(10, 1), 12);
  EXPECT_EQ(cs.cost(11, 1), 7);
  EXPECT_EQ(cs.cost(12, 1), 0);
  // With the default 0.55 m (exactly 11 cells) both rules agree.
  o.inflation_radius = 0.55;
  cs = harmonic_nav::buildCSpace(m, o);
  EXPECT_EQ(cs.cost(11, 1), 7);
  EXPECT_EQ(cs.cost(12, 1), 0);
  // The same rule on random grids against the brute force, with and without unknown cells.
  std::uint32_t seed = 77;
  for (UnknownPolicy p : {UnknownPolicy::kUnknown, UnknownPolicy::kObstacle})
    for (double res : {0.05, 0.07}) {
      CSpaceOptions r;
      r.costmap_cell_cutoff = true;
      r.unknown = p;
      r.inflation_radius = 0.5;
      expectMatches(randomMap(47, 39, res, 0.02, 0.1, seed++), r, "cell cutoff");
      if (HasFatalFailure()) return;
    }
}

TEST(CSpace, NoObstacleAllObstacleAndEmpty) {
  OccupancyGrid free_map(9, 4, 0.05, 0);
  free_map(3, 2) = -1;
  CSpace cs = harmonic_nav::buildCSpace(free_map);
  EXPECT_EQ(cs.status, CSpaceStatus::kOk);
  EXPECT_EQ(cs.counts.free, 35u);
  EXPECT_EQ(cs.counts.unknown, 1u);
  EXPECT_EQ(cs.cost(3, 2), cost::kUnknown);
  EXPECT_EQ(cs.cost(0, 0), cost::kFree);
  EXPECT_TRUE(std::isinf(cs.clearance(0, 0)));

  OccupancyGrid full(5, 5, 0.05, 100);
  cs = harmonic_nav::buildCSpace(full);
  EXPECT_EQ(cs.status, CSpaceStatus::kNoFreeSpace);
  EXPECT_EQ(cs.counts.obstacle_cells, 25u);
  EXPECT_NE(cs.summary().find("no_free_space"), std::string::npos) << cs.summary();

  cs = harmonic_nav::buildCSpace(OccupancyGrid());
  EXPECT_EQ(cs.status, CSpaceStatus::kEmptyMap);
  EXPECT_EQ(cs.cls.size(), 0u);
}

TEST(CSpace, UnknownPolicies) {
  // A row: obstacle, 3 free, unknown, 3 free at 0.1 m; robot radius 0.15 m.
  OccupancyGrid m(8, 1, 0.1, 0);
  m(0, 0) = 100;
  m(4, 0) = -1;
  CSpaceOptions o;
  o.robot_radius = 0.15;
  o.inflation_radius = 0.3;
  o.unknown = UnknownPolicy::kFree;
  CSpace cs = harmonic_nav::buildCSpace(m, o);
  EXPECT_EQ(cs.cls(4, 0), cspace::kFree);
  EXPECT_EQ(cs.cls(5, 0), cspace::kFree);
  o.unknown = UnknownPolicy::kObstacle;
  cs = harmonic_nav::buildCSpace(m, o);
  EXPECT_EQ(cs.cost(4, 0), cost::kLethal);
  EXPECT_EQ(cs.cls(5, 0), cspace::kObstacle);  // grown like a wall
  EXPECT_EQ(cs.cls(3, 0), cspace::kObstacle);
  EXPECT_EQ(cs.cls(6, 0), cspace::kFree);
  o.unknown = UnknownPolicy::kUnknown;
  cs = harmonic_nav::buildCSpace(m, o);
  EXPECT_EQ(cs.cls(4, 0), cspace::kUnknown);
  EXPECT_EQ(cs.cost(4, 0), cost::kUnknown);
  EXPECT_EQ(cs.cls(5, 0), cspace::kFree);  // unknown cells do not grow
  EXPECT_FALSE(cs.isFree(4, 0));
  EXPECT_TRUE(cs.isFree(5, 0));
  EXPECT_FALSE(cs.isFree(-1, 0));
  // An unknown cell within the grow radius of an obstacle is blocked (costmap_2d writes 253).
  m(1, 0) = -1;
  cs = harmonic_nav::buildCSpace(m, o);
  EXPECT_EQ(cs.cls(1, 0), cspace::kObstacle);
  EXPECT_EQ(cs.cost(1, 0), cost::kInscribed);
}

// ---------------------------------------------------------------------------------------------
// Real maps (copies in the repository's maps/, loaded with the project's map_server loader).
OccupancyGrid loadRepoMap(const std::string& rel) {
  return harmonic_nav::loadMap(std::string(HARMONIC_NAV_SOURCE_DIR) + "/maps/" + rel).grid;
}

TEST(CSpaceRealMaps, LseArenaMatchesBruteForce) {
  const OccupancyGrid m = loadRepoMap("lse_arena/lse_arena.yaml");
  ASSERT_EQ(m.width(), 80);
  CSpaceOptions o;  // defaults: robot 0.2 m, inflation 0.55 m, factor 10
  expectMatches(m, o, "lse_arena");
}

TEST(CSpaceRealMaps, TurtleBot3MatchesBruteForceForEveryPolicy) {
  const OccupancyGrid m = loadRepoMap("turtlebot3_world/map.yaml");
  ASSERT_EQ(m.width(), 384);
  for (UnknownPolicy p : {UnknownPolicy::kUnknown, UnknownPolicy::kFree}) {
    CSpaceOptions o;
    o.robot_radius = 0.105;  // TurtleBot3 burger
    o.tolerance = 0.02;
    o.unknown = p;
    expectMatches(m, o, std::string("turtlebot3 ") + harmonic_nav::toString(p));
    if (HasFatalFailure()) return;
  }
}

TEST(CSpaceRealMaps, WillowSampleMatchesBruteForce) {
  const OccupancyGrid m = loadRepoMap("willow_full/willow-full-0.05.yaml");
  ASSERT_EQ(m.width(), 1165);
  ASSERT_EQ(m.height(), 945);
  // Brute force over every obstacle cell for a random sample of cells, biased towards the
  // neighbourhood of walls where the rules matter.
  std::mt19937 rng(5);
  std::uniform_int_distribution<std::size_t> pick(0, m.size() - 1);
  std::vector<std::size_t> sample;
  const auto& info = m.info();
  while (sample.size() < 1500) {
    const std::size_t i = pick(rng);
    const Cell c = info.cellOf(i);
    bool near_wall = false;
    for (int dy = -12; dy <= 12 && !near_wall; ++dy)
      for (int dx = -12; dx <= 12 && !near_wall; ++dx)
        near_wall = m.inBounds(c.x + dx, c.y + dy) && m(c.x + dx, c.y + dy) >= 65;
    if (near_wall || sample.size() % 4 == 0) sample.push_back(i);
  }
  CSpaceOptions o;
  o.unknown = UnknownPolicy::kUnknown;
  // expectMatches computes the oracle for every cell; restrict it to the sample instead.
  const CSpace cs = harmonic_nav::buildCSpace(m, o);
  std::vector<Cell> obstacles;
  for (std::size_t i = 0; i < m.size(); ++i)
    if (m[i] >= 65) obstacles.push_back(info.cellOf(i));
  for (std::size_t i : sample) {
    const Cell c = info.cellOf(i);
    double best = std::numeric_limits<double>::infinity();
    for (const Cell& ob : obstacles)
      best = std::min(best, std::hypot(double(c.x - ob.x), double(c.y - ob.y)));
    const double d = best * info.resolution;
    const bool blocked = d <= o.robot_radius;
    std::uint8_t k =
        costmapComputeCost(best, info.resolution, o.robot_radius, o.cost_scaling_factor);
    if (d > o.inflation_radius) k = 0;
    if (m[i] < 0) k = blocked ? 253 : 255;
    const std::uint8_t cl =
        blocked ? cspace::kObstacle : (m[i] < 0 ? cspace::kUnknown : cspace::kFree);
    ASSERT_EQ(int(cs.cost[i]), int(k)) << "willow cell " << c.x << "," << c.y << " d " << d;
    ASSERT_EQ(int(cs.cls[i]), int(cl)) << "willow cell " << c.x << "," << c.y;
    ASSERT_NEAR(cs.clearance[i], d, 1e-6 * (1 + d));
  }
}

}  // namespace
