// harmonic_nav_dynamic's measurements on a finished grid run (ScenarioResult with its paths):
//  - timeDecisions: the compute time of the planner's decisions (DT step choice + GJK
//    collision prediction), the recorded run replayed step by step, median over repeats;
//  - measureWarmStart: GJK's temporal-coherence warm start (collision/gjk_warm.hpp) against
//    the cold starts, on every robot-candidate x obstacle-move query of every step of the run.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "harmonic_nav/core/collision/gjk_warm.hpp"
#include "harmonic_nav/core/dynamic_planner.hpp"

namespace hn_dynamic_tool {

namespace dyn = harmonic_nav::dynamic;
namespace col = harmonic_nav::collision;

/// The obstacles as they were before step t of the run.
inline std::vector<dyn::DynamicObstacle> obstaclesAt(
    const std::vector<dyn::DynamicObstacle>& initial, const dyn::ScenarioResult& r, std::size_t t) {
  std::vector<dyn::DynamicObstacle> o = initial;
  for (std::size_t i = 0; i < o.size(); ++i) o[i].cell = r.obstacle_paths[i][t];
  return o;
}

struct DecisionTiming {
  double median_ms = 0.0;  ///< planner.step over the whole run, median of the repeats
  double min_ms = 0.0, max_ms = 0.0;
  int repeats = 0;
  int decisions = 0;        ///< steps replayed per repeat
  bool matches_run = true;  ///< every replayed decision equals the recorded move
};

inline DecisionTiming timeDecisions(const dyn::DynamicPlanner& planner,
                                    const dyn::ScenarioResult& r,
                                    const std::vector<dyn::DynamicObstacle>& initial, int repeats) {
  DecisionTiming out;
  out.repeats = repeats;
  std::vector<std::vector<dyn::DynamicObstacle>> at;
  for (std::size_t t = 0; t + 1 < r.robot_path.size(); ++t)
    at.push_back(obstaclesAt(initial, r, t));
  out.decisions = static_cast<int>(at.size());
  std::vector<double> ms;
  for (int k = 0; k < repeats; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t t = 0; t < at.size(); ++t) {
      const dyn::StepDecision d = planner.step(r.robot_path[t], at[t]);
      if (!(d.next == r.robot_path[t + 1])) out.matches_run = false;
    }
    ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  if (!ms.empty()) {
    out.median_ms =
        ms.size() % 2 ? ms[ms.size() / 2] : 0.5 * (ms[ms.size() / 2 - 1] + ms[ms.size() / 2]);
    out.min_ms = ms.front();
    out.max_ms = ms.back();
  }
  return out;
}

struct WarmStartFigure {
  long queries = 0;
  long calls_default = 0;        ///< support calls, libccd's default first direction (1, 0, 0)
  long calls_centres = 0;        ///< first direction from the robot's centre to the obstacle's
  long calls_warm = 0;           ///< the same query's last direction one time step earlier
  long mismatches = 0;           ///< queries whose warm verdict differs from the default's
  long mismatches_touching = 0;  ///< of those, pairs that exactly touch (EPA depth < 1e-9)
  double savedPercent(long cold) const {
    return cold > 0 ? 100.0 * (cold - calls_warm) / cold : 0.0;
  }
};

/// Every step t: the robot's 9 options (8 neighbours where it fits, and staying) against each
/// obstacle's 9 possible next cells (within the planner's broad phase), by libccd's GJK from the
/// three first directions. Slot of the warm start: (obstacle, robot option, obstacle move).
inline WarmStartFigure measureWarmStart(const dyn::DynamicPlanner& planner,
                                        const dyn::ScenarioResult& r,
                                        const std::vector<dyn::DynamicObstacle>& initial) {
  using harmonic_nav::Cell;
  using harmonic_nav::kNeighbourDx;
  using harmonic_nav::kNeighbourDy;
  WarmStartFigure f;
  col::GjkWarmStart warm;
  const harmonic_nav::GridInfo& info = planner.walls().info();
  const double res = info.resolution;
  for (std::size_t t = 0; t + 1 < r.robot_path.size(); ++t) {
    const Cell R = r.robot_path[t];
    for (int k = -1; k < 8; ++k) {
      const Cell c = k < 0 ? R : Cell{R.x + kNeighbourDx[k], R.y + kNeighbourDy[k]};
      if (!planner.traversable().inBounds(c) || !planner.traversable()[c]) continue;
      const col::PlacedShape a(planner.robot(), dyn::cellPose(info, c));
      for (std::size_t i = 0; i < initial.size(); ++i) {
        const Cell O = r.obstacle_paths[i][t];
        const double dx = (c.x - O.x) * res, dy = (c.y - O.y) * res;
        const double reach = planner.robot().boundingRadius() + initial[i].shape.boundingRadius() +
                             std::sqrt(2.0) * res;
        if (dx * dx + dy * dy > reach * reach) continue;
        for (int m = -1; m < 8; ++m) {
          const Cell oc = m < 0 ? O : Cell{O.x + kNeighbourDx[m], O.y + kNeighbourDy[m]};
          const col::PlacedShape b(initial[i].shape, dyn::cellPose(info, oc));
          const col::GjkTrace d = col::intersectGjkTraced(a, b, col::GjkStart::kDefault);
          const col::GjkTrace ce = col::intersectGjkTraced(a, b, col::GjkStart::kCentres);
          const std::size_t slot =
              (i * 9 + static_cast<std::size_t>(k + 1)) * 9 + static_cast<std::size_t>(m + 1);
          const long before = warm.supportCalls();
          const col::CollisionStatus w = warm.intersect(slot, a, b);
          ++f.queries;
          f.calls_default += d.support_calls;
          f.calls_centres += ce.support_calls;
          f.calls_warm += warm.supportCalls() - before;
          if (w != d.status) {
            ++f.mismatches;
            if (col::distance(a, b).distance == 0.0 && col::penetrationEpa2D(a, b).depth < 1e-9)
              ++f.mismatches_touching;
          }
        }
      }
    }
  }
  return f;
}

}  // namespace hn_dynamic_tool
