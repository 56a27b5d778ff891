// Scoring a planned path against a MovingAI scenario's optimal length.
//
// The newer scenario files print 8 decimals of the exact octile length. The older ones print
// about 6 significant digits of a length that on long paths lies below the exact optimum by
// more than their last digit (maze512-4-0 line 8320: file 3331.91, exact 2226 + 782 sqrt 2 =
// 3331.91501). Scenario::lengthMatches allows 0.005 absolute for them; the few longer paths
// beyond that are matched by recomputing the path's length with sqrt 2 ~ 1.41421 (which
// reproduces those values: 3331.91222 -> "3331.91"; single-precision sums would explain them
// as well). So a path passes when its exact length matches or, for files with fewer than 8
// decimals, when its 1.41421-length does; the CLI and the test count how many needed that.
#pragma once

#include <vector>

#include "harmonic_nav/core/movingai.hpp"
#include "harmonic_nav/core/planning/common.hpp"

namespace harmonic_nav {
namespace planning {

constexpr double kMovingAiLegacySqrt2 = 1.41421;

struct ScenarioCheck {
  bool pass = false;
  bool legacy = false;  ///< passed only by the 1.41421 rule
  double exact = 0.0;   ///< the path's exact octile length
  double legacy_length = 0.0;
};

inline ScenarioCheck checkScenario(const Scenario& s, const std::vector<Cell>& cells) {
  ScenarioCheck c;
  c.exact = pathLength(cells);
  c.legacy_length = countMoves(cells).length(kMovingAiLegacySqrt2);
  if (s.lengthMatches(c.exact)) {
    c.pass = true;
  } else if (s.decimals < 8 && s.lengthMatches(c.legacy_length)) {
    c.pass = true;
    c.legacy = true;
  }
  return c;
}

/// Bounded suboptimality (weighted A*): the path's exact length is at most `weight` times the
/// file's optimal length, the latter taken with the older files' tolerance (0.005 + 1e-6
/// relative, Scenario::lengthMatches), so a length printed a little low cannot fail a path.
inline bool withinBound(const Scenario& s, double length, double weight) {
  const double opt_high = s.optimal_length + 0.005 + 1e-6 * s.optimal_length;
  return length <= weight * opt_high;
}

}  // namespace planning
}  // namespace harmonic_nav
