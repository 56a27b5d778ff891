// Gaussian attractors and repulsors (seed 002, McIsaac, Ren & Huang 2003, Eq. 1-2).
//
//   attractor at a:  f_A(q) = w (1 - exp(-|q - a|^2 / (2 sigma^2)))          (a well, 0 at a)
//   repulsor at r:   f_R(q) = w exp(-(|q - r|^2 / sigma^2)^C)                  (a hill, w at r)
//
// sigma [m] is the size of the attractor or obstacle. C (a positive integer) sets the repulsor's
// steepness: C = 1 is a Gaussian bump, larger C a flatter top with steeper flanks and a sharper
// range |q - r| ~ sigma. The OCR of the seed loses part of Eq. 2; this reading (the exponent C on
// the normalised squared distance) is our assumption, and C = 1 gives the plain Gaussian the seed
// cites. The seed represents a convex obstacle by its superscribed circle: sigma = that radius.
//
// All three derivatives are analytic. Header-only; standard library and Eigen only.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

#include "harmonic_nav/core/fields/field.hpp"

namespace harmonic_nav {
namespace fields {

/// 1 - exp(-d^2/2sigma^2), scaled by `weight`.
class GaussianAttractor : public Field {
 public:
  GaussianAttractor(const Vec2& centre, double sigma, double weight = 1.0)
      : c_(centre), sigma_(sigma), w_(weight) {
    if (!std::isfinite(c_.x()) || !std::isfinite(c_.y()))
      throw std::invalid_argument("GaussianAttractor.centre must be finite");
    if (!(sigma_ > 0.0) || !std::isfinite(sigma_))
      throw std::invalid_argument("GaussianAttractor.sigma must be a finite number > 0 [m] (got " +
                                  std::to_string(sigma_) + ")");
    if (!(w_ > 0.0) || !std::isfinite(w_))
      throw std::invalid_argument("GaussianAttractor.weight must be a finite number > 0");
  }
  const Vec2& centre() const { return c_; }
  double sigma() const { return sigma_; }

  FieldSample sample(const Vec2& q) const override {
    const Vec2 d = q - c_;
    const double s2 = sigma_ * sigma_;
    const double e = std::exp(-d.squaredNorm() / (2 * s2));
    FieldSample s;
    s.value = w_ * (1.0 - e);
    // grad = w e d / s2 ; H = w e (I / s2 - d d^T / s2^2)
    s.gradient = w_ * e * d / s2;
    s.hessian = w_ * e * (Mat2::Identity() / s2 - d * d.transpose() / (s2 * s2));
    return s;
  }

 private:
  Vec2 c_;
  double sigma_, w_;
};

/// exp(-(d^2/sigma^2)^C), scaled by `weight`.
class GaussianRepulsor : public Field {
 public:
  GaussianRepulsor(const Vec2& centre, double sigma, int steepness = 1, double weight = 1.0)
      : c_(centre), sigma_(sigma), C_(steepness), w_(weight) {
    if (!std::isfinite(c_.x()) || !std::isfinite(c_.y()))
      throw std::invalid_argument("GaussianRepulsor.centre must be finite");
    if (!(sigma_ > 0.0) || !std::isfinite(sigma_))
      throw std::invalid_argument("GaussianRepulsor.sigma must be a finite number > 0 [m] (got " +
                                  std::to_string(sigma_) + ")");
    if (C_ < 1 || C_ > 16)
      throw std::invalid_argument(
          "GaussianRepulsor.steepness (C) must be an integer in [1, 16] (got " +
          std::to_string(C_) + ")");
    if (!(w_ > 0.0) || !std::isfinite(w_))
      throw std::invalid_argument("GaussianRepulsor.weight must be a finite number > 0");
  }
  const Vec2& centre() const { return c_; }
  double sigma() const { return sigma_; }
  int steepness() const { return C_; }

  FieldSample sample(const Vec2& q) const override {
    const Vec2 d = q - c_;
    const double s2 = sigma_ * sigma_;
    const double u = d.squaredNorm() / s2;  // normalised squared distance
    const Vec2 gu = 2.0 * d / s2;           // grad u
    // g(u) = exp(-u^C): g' = -C u^(C-1) g, g'' = (C^2 u^(2C-2) - C (C-1) u^(C-2)) g
    const double uc1 = C_ == 1 ? 1.0 : std::pow(u, C_ - 1);
    const double uc2 = C_ == 1 ? 0.0 : (C_ == 2 ? 1.0 : std::pow(u, C_ - 2));
    const double g = std::exp(-uc1 * u);
    const double g1 = -C_ * uc1 * g;
    const double g2 =
        (static_cast<double>(C_) * C_ * uc1 * uc1 - static_cast<double>(C_) * (C_ - 1) * uc2) * g;
    FieldSample s;
    s.value = w_ * g;
    s.gradient = w_ * g1 * gu;
    s.hessian = w_ * (g2 * gu * gu.transpose() + g1 * (2.0 / s2) * Mat2::Identity());
    return s;
  }

 private:
  Vec2 c_;
  double sigma_;
  int C_;
  double w_;
};

}  // namespace fields
}  // namespace harmonic_nav
