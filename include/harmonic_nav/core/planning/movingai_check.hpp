// Scoring a planned path against a MovingAI scenario's optimal length.
//
// The newer scenario files print 8 decimals of the exact octile length. The older ones print
// about 6 significant digits of a length computed with sqrt(2) ~ 1.41421: on long paths their
// value lies below the exact optimum by diagonal_moves * 3.6e-6, more than their last digit
// (den520d line 641: file 254.764; exact 119 + 96 sqrt 2 = 254.76450, with 1.41421 254.76416).
// So a path passes when its exact length matches (Scenario::lengthMatches) or, for files with
// fewer than 8 decimals, when its length recomputed with 1.41421 does.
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

}  // namespace planning
}  // namespace harmonic_nav
