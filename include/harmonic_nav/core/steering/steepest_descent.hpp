// Steepest descent steering and the pieces every steering law shares.
//
//   q_dot = -alpha grad(phi) / |grad(phi)|        (unit direction, fixed control interval)
//
// The robot moves `alpha` times the control interval along a unit direction each step; the
// steering laws only choose the direction. Zero or non-finite gradients give a zero direction,
// which a rollout (steering/rollout.hpp) reports as a flat field.
//
// Also here: the closed-form eigenvalues of a symmetric 2x2 matrix (used by the modified Newton
// law) and heading helpers. Header-only; standard library and Eigen only.
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "harmonic_nav/core/geometry.hpp"

namespace harmonic_nav {
namespace steering {

using harmonic_nav::Mat2;  // core/geometry.hpp
using harmonic_nav::Vec2;
using harmonic_nav::kPi;        // core/geometry.hpp
using harmonic_nav::wrapAngle;  // into (-pi, pi]
inline double headingOf(const Vec2& v) { return std::atan2(v.y(), v.x()); }
inline Vec2 unitAt(double heading) { return Vec2(std::cos(heading), std::sin(heading)); }
inline double deg(double rad) { return rad * 180.0 / kPi; }
inline double rad(double deg) { return deg * kPi / 180.0; }

/// Unit steepest-descent direction -g/|g|; zero when g is zero or not finite.
inline Vec2 steepestDescentDirection(const Vec2& gradient) {
  const double n = gradient.norm();
  if (!(n > 0.0) || !std::isfinite(n)) return Vec2::Zero();
  return -gradient / n;
}

/// Eigenvalues of a symmetric 2x2 matrix, closed form (seed 002):
///   lambda = ((h11 + h22) -+ sqrt((h11 - h22)^2 + 4 h12^2)) / 2.
/// The matrix is symmetrised first (h12 = (H(0,1) + H(1,0)) / 2).
struct SymmetricEigenvalues2 {
  double min = 0.0;
  double max = 0.0;
};
inline SymmetricEigenvalues2 eigenvalues2(const Mat2& H) {
  const double a = H(0, 0), d = H(1, 1), b = 0.5 * (H(0, 1) + H(1, 0));
  const double mean = 0.5 * (a + d);
  const double r = std::hypot(0.5 * (a - d), b);  // = sqrt((a-d)^2 + 4b^2) / 2, no overflow
  return SymmetricEigenvalues2{mean - r, mean + r};
}

}  // namespace steering
}  // namespace harmonic_nav
