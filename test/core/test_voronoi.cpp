// Voronoi roadmap: in a straight corridor the ridge is the centre line; on a real map (Intel
// Research Lab) the roadmap path is valid, never shorter than the optimal Dijkstra path, and
// keeps more clearance; status values; the graph matches the ridge.
#include "harmonic_nav/core/planning/voronoi.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "harmonic_nav/core/cspace.hpp"
#include "harmonic_nav/core/map_io.hpp"

using namespace harmonic_nav;
using namespace harmonic_nav::planning;

namespace {

TEST(Voronoi, CorridorRidgeIsTheCentreLine) {
  // A 60 x 11 map: walls on rows 0 and 10, free rows 1..9; centre row 5.
  Grid<std::uint8_t> m(60, 11, 0.1, 1);
  for (int x = 0; x < 60; ++x) m(x, 0) = m(x, 10) = 0;
  VoronoiOptions o;
  o.border_is_obstacle = false;  // only the walls: the ridge is the centre line
  const VoronoiRoadmap rm = buildVoronoiRoadmap(m, o);
  for (int x = 0; x < 60; ++x) {
    EXPECT_TRUE(rm.ridge(x, 5)) << "x " << x;
    for (int y = 1; y <= 9; ++y)
      if (std::abs(y - 5) > 1) {
        EXPECT_FALSE(rm.ridge(x, y)) << x << ", " << y;
      }
  }
  const GridPlan p = planVoronoi(rm, m, {2, 1}, {57, 9});
  ASSERT_TRUE(p.found()) << p.summary;
  EXPECT_EQ(checkPath(m, p.cells, Connectivity::kEight), "");
  // Between the joins the path runs on the ridge, 4 cells (0.4 m) or more from the walls.
  int on_ridge = 0;
  for (const Cell& c : p.cells)
    if (c.x > 8 && c.x < 51) {
      EXPECT_LE(std::abs(c.y - 5), 1);
      EXPECT_GE(rm.clearance[c], 0.4f - 1e-6f);
      ++on_ridge;
    }
  EXPECT_GT(on_ridge, 40);
  EXPECT_EQ(rm.graph.size(), static_cast<int>(std::count(rm.ridge.begin(), rm.ridge.end(), 1)));
}

TEST(Voronoi, RealMapPathKeepsClearance) {
  const std::string yaml = std::string(HARMONIC_NAV_SOURCE_DIR) + "/maps/intel_lab/intel.yaml";
  const LoadedMap lm = loadMap(yaml);
  CSpaceOptions co;
  co.robot_radius = 0.2;
  const CSpace cs = buildCSpace(lm.grid, co);
  const Grid<std::uint8_t> mask = maskFromCSpace(cs);
  const VoronoiRoadmap rm = buildVoronoiRoadmap(mask);
  EXPECT_GT(rm.graph.size(), 500);
  // Start: the free cell of largest clearance (inside the main free space); goals spread
  // over the map, connected to it.
  GridSearch gs(mask);
  Cell start{-1, -1};
  float best = -1.0f;
  for (int y = 0; y < mask.height(); ++y)
    for (int x = 0; x < mask.width(); ++x)
      if (mask(x, y) && rm.clearance(x, y) > best) {
        best = rm.clearance(x, y);
        start = Cell{x, y};
      }
  ASSERT_GE(start.x, 0);
  gs.potential(start);
  std::vector<Cell> goals;
  for (int y = 3; y < mask.height(); y += 31)
    for (int x = 3; x < mask.width(); x += 31)
      if (gs.distance(Cell{x, y}) < GridSearch::kInf && gs.distance(Cell{x, y}) > 60.0)
        goals.push_back(Cell{x, y});
  ASSERT_GE(goals.size(), 10u);
  double sum_vor = 0.0, sum_dij = 0.0;
  int fallbacks = 0;
  for (const Cell& g : goals) {
    const GridPlan v = planVoronoi(rm, mask, start, g);
    const GridPlan d = gs.dijkstra(start, g);
    ASSERT_TRUE(v.found()) << v.summary;
    ASSERT_TRUE(d.found());
    EXPECT_EQ(checkPath(mask, v.cells, Connectivity::kEight), "");
    EXPECT_EQ(v.cells.front(), start);
    EXPECT_EQ(v.cells.back(), g);
    EXPECT_GE(v.length, d.length - 1e-9);
    fallbacks += v.summary.find("fallback") != std::string::npos ||
                 v.summary.find("broken") != std::string::npos;
    double mv = 0.0, md = 0.0;
    for (const Cell& c : v.cells) mv += cs.clearance[c];
    for (const Cell& c : d.cells) md += cs.clearance[c];
    sum_vor += mv / v.cells.size();
    sum_dij += md / d.cells.size();
  }
  // On average the roadmap keeps clearly more clearance than the shortest path.
  EXPECT_GT(sum_vor, 1.2 * sum_dij);
  EXPECT_LE(fallbacks, static_cast<int>(goals.size()) / 5);
  std::printf(
      "intel: %zu goals, mean clearance along the path: voronoi %.3f m, dijkstra %.3f m; %d "
      "fallbacks\n",
      goals.size(), sum_vor / goals.size(), sum_dij / goals.size(), fallbacks);
}

TEST(Voronoi, StatusValues) {
  Grid<std::uint8_t> m(30, 15, 1.0, 1);
  for (int y = 0; y < 15; ++y) m(15, y) = 0;
  const VoronoiRoadmap rm = buildVoronoiRoadmap(m);
  const GridPlan u = planVoronoi(rm, m, {2, 2}, {27, 12});
  EXPECT_EQ(u.status, PlanStatus::kUnreachable);
  EXPECT_TRUE(u.cells.empty());
  EXPECT_EQ(planVoronoi(rm, m, {15, 2}, {27, 12}).status, PlanStatus::kInvalidStart);
  EXPECT_EQ(planVoronoi(rm, m, {2, 2}, {15, 12}).status, PlanStatus::kInvalidGoal);
  const GridPlan ok = planVoronoi(rm, m, {2, 2}, {12, 12});
  ASSERT_TRUE(ok.found()) << ok.summary;
  EXPECT_EQ(checkPath(m, ok.cells, Connectivity::kEight), "");
  VoronoiOptions o;
  o.min_site_separation = 1.0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
}

}  // namespace
