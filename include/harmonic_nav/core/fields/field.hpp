// Scalar potential fields of the plane: the interface the steering laws use.
//
// A Field gives, at a point q = (x, y) [m] of the map frame, the potential phi(q), its gradient
// and its Hessian. The steering laws (steering/steepest_descent.hpp, steering/modified_newton.hpp)
// only need these three, so they run unchanged on analytic fields (fields/gaussian.hpp,
// fields/apf.hpp) and on fields sampled on a grid (fields/grid_field.hpp, e.g. the harmonic
// potential). Units: phi is dimensionless unless a field says otherwise; gradients are per
// metre, Hessians per square metre.
//
// Header-only; standard library and Eigen only.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "harmonic_nav/core/geometry.hpp"

namespace harmonic_nav {
namespace fields {

using harmonic_nav::Mat2;  // core/geometry.hpp
using harmonic_nav::Vec2;

/// Value, gradient and Hessian of a field at one point.
struct FieldSample {
  double value = 0.0;
  Vec2 gradient = Vec2::Zero();
  Mat2 hessian = Mat2::Zero();
};

/// A twice differentiable scalar field of the plane (almost everywhere: the fields here are
/// smooth except on sets of measure zero, where they return a one-sided value).
class Field {
 public:
  virtual ~Field() = default;
  /// phi(q), value, gradient and Hessian at q. The default implementations of value(),
  /// gradient() and hessian() call sample(); fields override whichever is cheaper.
  virtual FieldSample sample(const Vec2& q) const = 0;
  virtual double value(const Vec2& q) const { return sample(q).value; }
  virtual Vec2 gradient(const Vec2& q) const { return sample(q).gradient; }
  virtual Mat2 hessian(const Vec2& q) const { return sample(q).hessian; }
};

using FieldPtr = std::shared_ptr<const Field>;

/// A field made of three callables (any of them may be empty; hessian() then returns a
/// central-difference Hessian of the gradient with step `h` [m], gradient() a central
/// difference of the value).
class LambdaField : public Field {
 public:
  using ValueFn = std::function<double(const Vec2&)>;
  using GradientFn = std::function<Vec2(const Vec2&)>;
  using HessianFn = std::function<Mat2(const Vec2&)>;
  LambdaField(ValueFn value, GradientFn gradient = {}, HessianFn hessian = {}, double h = 1e-4)
      : value_(std::move(value)),
        gradient_(std::move(gradient)),
        hessian_(std::move(hessian)),
        h_(h) {
    if (!value_) throw std::invalid_argument("LambdaField: the value function must be set");
    if (!(h_ > 0.0) || !std::isfinite(h_))
      throw std::invalid_argument("LambdaField.h must be a finite step > 0 [m]");
  }
  FieldSample sample(const Vec2& q) const override {
    FieldSample s;
    s.value = value_(q);
    s.gradient = gradient(q);
    s.hessian = hessian(q);
    return s;
  }
  double value(const Vec2& q) const override { return value_(q); }
  Vec2 gradient(const Vec2& q) const override {
    if (gradient_) return gradient_(q);
    const Vec2 ex(h_, 0.0), ey(0.0, h_);
    return Vec2((value_(q + ex) - value_(q - ex)) / (2 * h_),
                (value_(q + ey) - value_(q - ey)) / (2 * h_));
  }
  Mat2 hessian(const Vec2& q) const override {
    if (hessian_) return hessian_(q);
    const Vec2 ex(h_, 0.0), ey(0.0, h_);
    Mat2 H;
    H.col(0) = (gradient(q + ex) - gradient(q - ex)) / (2 * h_);
    H.col(1) = (gradient(q + ey) - gradient(q - ey)) / (2 * h_);
    return 0.5 * (H + H.transpose());
  }

 private:
  ValueFn value_;
  GradientFn gradient_;
  HessianFn hessian_;
  double h_;
};

/// The weighted sum of fields: phi = sum_i w_i phi_i.
class SumField : public Field {
 public:
  SumField() = default;
  /// Adds w * field; the field is shared, not copied.
  SumField& add(FieldPtr field, double weight = 1.0) {
    if (!field) throw std::invalid_argument("SumField::add: field is null");
    if (!std::isfinite(weight)) throw std::invalid_argument("SumField::add: weight must be finite");
    terms_.emplace_back(std::move(field), weight);
    return *this;
  }
  std::size_t size() const { return terms_.size(); }
  const std::vector<std::pair<FieldPtr, double>>& terms() const { return terms_; }

  FieldSample sample(const Vec2& q) const override {
    FieldSample s;
    for (const auto& t : terms_) {
      const FieldSample p = t.first->sample(q);
      s.value += t.second * p.value;
      s.gradient += t.second * p.gradient;
      s.hessian += t.second * p.hessian;
    }
    return s;
  }
  double value(const Vec2& q) const override {
    double v = 0.0;
    for (const auto& t : terms_) v += t.second * t.first->value(q);
    return v;
  }
  Vec2 gradient(const Vec2& q) const override {
    Vec2 g = Vec2::Zero();
    for (const auto& t : terms_) g += t.second * t.first->gradient(q);
    return g;
  }

 private:
  std::vector<std::pair<FieldPtr, double>> terms_;
};

/// Central-difference gradient of a field's value with step h [m]; error O(h^2).
inline Vec2 numericGradient(const Field& f, const Vec2& q, double h = 1e-5) {
  const Vec2 ex(h, 0.0), ey(0.0, h);
  return Vec2((f.value(q + ex) - f.value(q - ex)) / (2 * h),
              (f.value(q + ey) - f.value(q - ey)) / (2 * h));
}

/// Central-difference Hessian of a field's analytic gradient with step h [m]; error O(h^2).
/// Not symmetrised, so that a test sees an asymmetric analytic gradient.
inline Mat2 numericHessian(const Field& f, const Vec2& q, double h = 1e-5) {
  const Vec2 ex(h, 0.0), ey(0.0, h);
  Mat2 H;
  H.col(0) = (f.gradient(q + ex) - f.gradient(q - ex)) / (2 * h);
  H.col(1) = (f.gradient(q + ey) - f.gradient(q - ey)) / (2 * h);
  return H;
}

}  // namespace fields
}  // namespace harmonic_nav
