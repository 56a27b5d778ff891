// Representation of the harmonic potential.
//
// The planner's harmonic function u solves Laplace's equation on the free cells, u = 1 at the goal
// and u = 0 on obstacles and the map border ("goal-high" form). Far from the goal u is tiny: in a
// corridor of width w it falls by about e^(-pi/(w+1)) per cell, so on a large map the heights
// that carry the gradient are 1e-300 and far below (a 1024^2 maze with 8-cell corridors needs
// about 1e-5340). Three ways of storing it are offered, and measured (docs/harmonic.md):
//
//   kLog        stores v = log u (goal 0, obstacles -inf); the 5-point average becomes a
//               log-sum-exp. No underflow, and the relative accuracy that descent needs is
//               kept everywhere. The default, chosen by measurement.
//   kLinear     stores u itself (goal 1, obstacles 0): underflows after a few hundred
//               corridor widths, far regions become exactly 0 and flat.
//   kLinearGoalLow stores w = 1 - u (goal 0, obstacles 1), the textbook form: values crowd
//               against 1 and the far field is exactly flat after about a dozen widths.
//   kScaled     stores w with u = exp(-D) w, D a per-cell scale (the distance-transform guess,
//               rebased to the field as it converges: D <- D - log w, w <- 1). The 5-point mean
//               becomes linear in w with coefficients exp(D_i - D_n) / deg computed once, so a
//               sweep has no exp/log (bandwidth bound) and nothing underflows. Needs the scale
//               to read back: HarmonicSolver::logField(), not toLog() below.
//
// Whatever the storage, the field is handed to the descent code as log u (logField()); the
// potential that is descended is phi = -log u >= 0 (0 at the goal, +inf on obstacles).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>

#include "harmonic_nav/core/grid.hpp"

namespace harmonic_nav {
namespace harmonic {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();

enum class Representation { kLog, kLinear, kLinearGoalLow, kScaled };

inline const char* toString(Representation r) {
  switch (r) {
    case Representation::kLog: return "log";
    case Representation::kLinear: return "linear";
    case Representation::kLinearGoalLow: return "linear_goal_low";
    case Representation::kScaled: return "scaled";
  }
  return "?";
}
inline Representation representationFromString(const std::string& s) {
  if (s == "log") return Representation::kLog;
  if (s == "linear") return Representation::kLinear;
  if (s == "linear_goal_low") return Representation::kLinearGoalLow;
  if (s == "scaled") return Representation::kScaled;
  throw std::invalid_argument(
      "representation must be log, linear, linear_goal_low or scaled (got '" + s + "')");
}

/// log(e^a + e^b), exact for -inf arguments.
inline double logSumExp(double a, double b) {
  if (a < b) std::swap(a, b);
  if (b == kNegInf) return a;
  const double d = b - a;
  return d < -40.0 ? a : a + std::log1p(std::exp(d));
}

/// log(e^a + e^b + e^c + e^d), exact for -inf arguments (all -inf gives -inf).
inline double logSumExp(double a, double b, double c, double d) {
  const double m = std::max(std::max(a, b), std::max(c, d));
  if (m == kNegInf) return kNegInf;
  return m + std::log(std::exp(a - m) + std::exp(b - m) + std::exp(c - m) + std::exp(d - m));
}

/// A stored value of representation `r` -> log u. kScaled: the value with scale D = 0 (i.e. as
/// kLinear); the solver applies the per-cell scale itself.
inline double toLog(double stored, Representation r) {
  switch (r) {
    case Representation::kLog: return stored;
    case Representation::kScaled:
    case Representation::kLinear: return stored > 0.0 ? std::log(stored) : kNegInf;
    case Representation::kLinearGoalLow: {
      const double u = 1.0 - stored;  // exactly what the stored double still carries
      return u > 0.0 ? std::log(u) : kNegInf;
    }
  }
  return kNegInf;
}

/// log u -> the stored value of representation `r` (may underflow or round, as that storage does).
inline double fromLog(double logu, Representation r) {
  switch (r) {
    case Representation::kLog: return logu;
    case Representation::kScaled:
    case Representation::kLinear: return std::exp(logu);
    case Representation::kLinearGoalLow: return 1.0 - std::exp(logu);
  }
  return 0.0;
}

/// Values of the potential for pictures: phi = -log u (0 at the goal, larger away from it), NaN
/// where u is 0 (obstacles, unreached cells). Monotone in the distance-to-goal sense; draw it on
/// a rank or linear scale (it is already logarithmic in u).
inline Grid<double> potentialForDisplay(const Grid<double>& log_u) {
  Grid<double> out(log_u.info(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < log_u.size(); ++i)
    if (log_u[i] > kNegInf) out[i] = -log_u[i];
  return out;
}

}  // namespace harmonic
}  // namespace harmonic_nav
