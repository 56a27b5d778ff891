// The storage policies of HarmonicSolver (harmonic/solver.hpp) and the runs of unknowns its
// sweeps walk. Internal: included by the solver's declaration and its sources in
// src/core/harmonic/ (DESIGN.md section 4, docs/harmonic.md for the numerics).
//
//   LogRep            log u: goal 0, obstacles -inf; the 5-point mean by log-sum-exp
//   LinearRep         u: goal 1, obstacles 0
//   LinearGoalLowRep  w = 1 - u: goal 0, obstacles 1 (the same linear algebra)
//
// The scaled storage (u = exp(-D) w) has no policy: its coefficients live in the solver
// (src/core/harmonic/solver_scaled.cpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "harmonic_nav/core/harmonic/field.hpp"

namespace harmonic_nav {
namespace harmonic {
namespace detail {

// Storage policies. Each gives the fixed values and the algebra of the 5-point mean.
struct LogRep {
  static constexpr Representation kRep = Representation::kLog;
  static double low() { return kNegInf; }
  static double high() { return 0.0; }
  // mean of the neighbours with weight 1/deg, deg given as log(deg)
  // exp for log-sum-exp terms: below e^-40 a term cannot change a sum that holds 1 (double
  // epsilon 1.1e-16), and skipping it avoids exp's slow subnormal range.
  static double ex(double x) { return x < -40.0 ? 0.0 : std::exp(x); }
  static double mean4(double a, double b, double c, double d, double log_deg) {
    const double m = std::max(std::max(a, b), std::max(c, d));
    if (m == kNegInf) return kNegInf;
    return m + std::log(ex(a - m) + ex(b - m) + ex(c - m) + ex(d - m)) - log_deg;
  }
  static double add(double a, double b) { return logSumExp(a, b); }
  static double scale(double a, double log_factor) { return a + log_factor; }
  // Over-relaxation in log space: exactly linear over-relaxation of u, u' = u + omega (g - u),
  // written relative to u: v' = v + log1p(omega * expm1(g - v)). (Scaling the log step,
  // v + omega (g - v), is not equivalent: it overshoots upwards more than downwards and drifts
  // to u > 1 -- measured, it diverges on real maps.) Where linear SOR would make u negative the
  // step is taken unrelaxed (Gauss-Seidel). Tiny steps use the first-order form.
  static double relax(double old_v, double new_v, double omega) {
    const double d = new_v - old_v;
    if (d == 0.0 || old_v == kNegInf || new_v == kNegInf) return new_v;
    // |d| < 1e-3: the first-order form; it differs from the exact one by omega (omega - 1) d^2 / 2
    // per step, which vanishes at the fixed point (the fixed point is the same).
    if (d < 1e-3 && d > -1e-3) return old_v + omega * d;
    const double t = omega * std::expm1(d);
    if (!(t > -0.999999)) return new_v;
    return old_v + std::log1p(t);
  }
  // change in storage units, and the residual measure
  static double delta(double old_v, double new_v) {
    if (old_v == new_v) return 0.0;
    if (old_v == kNegInf || new_v == kNegInf) return std::numeric_limits<double>::infinity();
    return std::abs(new_v - old_v);
  }
  static double linearDelta(double old_v, double new_v) {
    return std::abs(std::exp(new_v) - std::exp(old_v));
  }
  static bool unreached(double v) { return v == kNegInf; }
  static double toLog(double v) { return v; }
  static double fromLog(double lv) { return lv; }
};

struct LinearRep {
  static constexpr Representation kRep = Representation::kLinear;
  static double low() { return 0.0; }
  static double high() { return 1.0; }
  static double mean4(double a, double b, double c, double d, double inv_deg) {
    return (a + b + c + d) * inv_deg;
  }
  static double add(double a, double b) { return a + b; }
  static double scale(double a, double factor) { return a * factor; }
  static double relax(double old_v, double new_v, double omega) {
    return old_v + omega * (new_v - old_v);
  }
  static double delta(double old_v, double new_v) { return std::abs(new_v - old_v); }
  static double linearDelta(double old_v, double new_v) { return std::abs(new_v - old_v); }
  static bool unreached(double v) { return v == 0.0; }
  static double toLog(double v) { return harmonic::toLog(v, kRep); }
  static double fromLog(double lv) { return harmonic::fromLog(lv, kRep); }
};

// w = 1 - u: goal 0, obstacles 1; the same linear algebra with other fixed values.
struct LinearGoalLowRep : LinearRep {
  static constexpr Representation kRep = Representation::kLinearGoalLow;
  static double low() { return 1.0; }
  static double high() { return 0.0; }
  static bool unreached(double v) { return v == 1.0; }
  static double toLog(double v) { return harmonic::toLog(v, kRep); }
  static double fromLog(double lv) { return harmonic::fromLog(lv, kRep); }
};

// A maximal run of unknowns along a row or a column of the padded grid.
struct Run {
  int line;  // row (rows) or column (columns)
  int a, b;  // [a, b) along the line
};

}  // namespace detail
}  // namespace harmonic
}  // namespace harmonic_nav
