// Modified Newton steering (seed 002, McIsaac, Ren & Huang 2003, Eq. 7-8).
//
//   q_dot = -alpha B(q) grad(phi) / |B(q) grad(phi)|,   B = (eps I + H)^-1,
//   eps   = max(delta - lambda_min(H), 0)
//
// with H the Hessian of the potential and lambda_min its smallest eigenvalue from the closed form
// of the 2x2 symmetric eigenproblem (steering/steepest_descent.hpp). eps is the smallest shift
// that makes every eigenvalue of eps I + H at least delta, so B is positive definite and B grad
// is a descent direction everywhere (grad . B grad > 0 for grad != 0).
//
// The trade-off of delta (seed 002, Remark 2), in the units of H (potential per m^2):
//   * small delta: the law is Newton's method where H is positive definite (second-order
//     convergence, no zig-zag across narrow valleys), but near a singular Hessian (saddles,
//     inflection rings of Gaussian wells, flat plateaus) eps I + H is ill-conditioned and the
//     direction swings with tiny changes of H;
//   * large delta: eps I + H is dominated by eps I, B tends to I / eps and the law becomes
//     steepest descent, with its zig-zag.
// Measured (docs/steering.md, harmonic_nav_steering --section newton): on the seed's setting of
// Gaussian fields of order 1 over metres, delta from 1e-6 to 1e-3 all behave as Newton (107-111
// control intervals), 0.1 is halfway, and from 10 on the law is steepest descent (~297). The
// default, 1e-3, is three orders of magnitude below the Hessians met along such paths. Scaling
// phi by c should scale delta by c.
//
// Header-only; standard library and Eigen only.
#pragma once

#include <Eigen/LU>
#include <cmath>
#include <stdexcept>
#include <string>

#include "harmonic_nav/core/steering/steepest_descent.hpp"

namespace harmonic_nav {
namespace steering {

struct ModifiedNewtonOptions {
  /// Smallest eigenvalue of eps I + H after the shift [potential units / m^2], > 0.
  double delta = 1e-3;
  void validate() const {
    if (!(delta > 0.0) || !std::isfinite(delta))
      throw std::invalid_argument("ModifiedNewtonOptions.delta must be a finite number > 0 (got " +
                                  std::to_string(delta) + ")");
  }
};

/// eps = max(delta - lambda_min(H), 0).
inline double newtonShift(const Mat2& H, double delta) {
  return std::max(delta - eigenvalues2(H).min, 0.0);
}

/// B = (eps I + H)^-1 for the symmetrised H.
inline Mat2 newtonMatrix(const Mat2& H, double delta) {
  const Mat2 Hs = 0.5 * (H + H.transpose());
  return (newtonShift(Hs, delta) * Mat2::Identity() + Hs).inverse();
}

/// Unit modified-Newton direction -B g / |B g|; zero when g is zero or anything is not finite.
inline Vec2 modifiedNewtonDirection(const Vec2& gradient, const Mat2& hessian,
                                    const ModifiedNewtonOptions& options = {}) {
  if (!(gradient.norm() > 0.0) || !gradient.allFinite() || !hessian.allFinite())
    return Vec2::Zero();
  const Vec2 d = -(newtonMatrix(hessian, options.delta) * gradient);
  const double n = d.norm();
  if (!(n > 0.0) || !std::isfinite(n)) return Vec2::Zero();
  return d / n;
}

}  // namespace steering
}  // namespace harmonic_nav
