// The environments of seed 003's swarm chapter, rebuilt as occupancy grids in code
// (include/harmonic_nav/core/swarm/simulator.hpp). The OCR gives the figures' content, not their
// coordinates; the layouts are written down in docs/swarm.md.
#include <boost/geometry.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "harmonic_nav/core/error.hpp"
#include "harmonic_nav/core/swarm/simulator.hpp"

namespace harmonic_nav {
namespace swarm {

namespace {

namespace bg = boost::geometry;
using BgPoint = bg::model::d2::point_xy<double>;
using BgPolygon = bg::model::polygon<BgPoint>;

constexpr double kResolution = 0.1;  // [m/cell]

/// An empty arena of w x h metres with a wall of 0.5 m around it.
Scenario arena(const std::string& name, double w, double h) {
  Scenario s;
  s.name = name;
  GridInfo info;
  info.width = static_cast<int>(std::lround(w / kResolution));
  info.height = static_cast<int>(std::lround(h / kResolution));
  info.resolution = kResolution;
  s.map = OccupancyGrid(info, occupancy::kFree);
  const int wall = static_cast<int>(std::lround(0.5 / kResolution));
  for (int y = 0; y < info.height; ++y)
    for (int x = 0; x < info.width; ++x)
      if (x < wall || y < wall || x >= info.width - wall || y >= info.height - wall)
        s.map(x, y) = occupancy::kOccupied;
  return s;
}

/// Fills the cells whose centres lie in the polygon (map frame, metres) and records its outline.
void addPolygon(Scenario& s, const std::vector<Vec2>& pts) {
  BgPolygon poly;
  for (const Vec2& p : pts) bg::append(poly.outer(), BgPoint(p.x(), p.y()));
  bg::append(poly.outer(), BgPoint(pts.front().x(), pts.front().y()));
  bg::correct(poly);
  Vec2 lo = pts.front(), hi = pts.front();
  for (const Vec2& p : pts) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const GridInfo& info = s.map.info();
  Cell c0, c1;
  info.worldToCell(lo.x(), lo.y(), c0);
  info.worldToCell(hi.x(), hi.y(), c1);
  for (int y = std::max(0, c0.y); y <= std::min(info.height - 1, c1.y); ++y)
    for (int x = std::max(0, c0.x); x <= std::min(info.width - 1, c1.x); ++x) {
      double wx = 0.0, wy = 0.0;
      info.cellToWorld(Cell{x, y}, wx, wy);
      if (bg::covered_by(BgPoint(wx, wy), poly)) s.map(x, y) = occupancy::kOccupied;
    }
  for (std::size_t i = 0; i < pts.size(); ++i)
    s.obstacle_segments.push_back({pts[i], pts[(i + 1) % pts.size()]});
}

void addBox(Scenario& s, double x0, double y0, double x1, double y1) {
  addPolygon(s, {Vec2(x0, y0), Vec2(x1, y0), Vec2(x1, y1), Vec2(x0, y1)});
}

/// A dead-end passageway open to the left: walls of 0.4 m around [x0, x1] x [y0, y1].
void addCup(Scenario& s, double x0, double y0, double x1, double y1) {
  constexpr double t = 0.4;
  addBox(s, x0, y0 - t, x1 + t, y0);  // lower wall
  addBox(s, x0, y1, x1 + t, y1 + t);  // upper wall
  addBox(s, x1, y0, x1 + t, y1);      // closed end
  s.dead_ends.push_back(Box{x0, y0, x1, y1});
}

}  // namespace

Scenario scenarioFig11(double passage_depth) {
  if (!(std::isfinite(passage_depth) && passage_depth > 0.0 && passage_depth <= 20.0))
    throw InputError("scenario fig11", "passage_depth " + std::to_string(passage_depth),
                     "must be in (0, 20] m");
  Scenario s = arena("fig11", 48.0, 26.0);
  s.start = Vec2(6.0, 13.0);
  s.goal = Vec2(40.0, 12.5);
  addPolygon(s, {Vec2(16.0, 9.5), Vec2(23.0, 5.0), Vec2(23.0, 11.5)});  // apex toward the swarm
  addCup(s, 17.0, 13.4, 17.0 + passage_depth, 18.0);  // the dead-end passageway above it
  return s;
}

Scenario scenarioFig13() {
  Scenario s = arena("fig13", 48.0, 26.0);
  s.start = Vec2(6.0, 13.0);
  s.goal = Vec2(40.0, 13.0);
  addBox(s, 14.0, 11.5, 17.0, 14.5);  // the rectangle that splits the swarm
  addCup(s, 21.0, 8.2, 27.0, 12.4);   // what the lower group meets next: a dead end
  return s;
}

Scenario scenarioByName(const std::string& name) {
  if (name == "fig11") return scenarioFig11();
  if (name == "fig13") return scenarioFig13();
  throw InputError("scenario", "name '" + name + "'", "unknown scenario (known: fig11, fig13)");
}

Scenario scenarioFromMap(OccupancyGrid map, const std::string& name, const Vec2& start,
                         const Vec2& goal) {
  Scenario s;
  s.name = name;
  s.map = std::move(map);
  s.start = start;
  s.goal = goal;
  return s;
}

}  // namespace swarm
}  // namespace harmonic_nav
