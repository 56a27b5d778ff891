// The base layer's planar geometry, written once: the vector types, pi, angle wrapping, and SE(2)
// composition of poses (Pose2D itself is in grid.hpp, beside the grid's world frame). Every layer
// above (sim, navigation, steering, control, collision) uses these instead of copies of its own.
#pragma once

#include <cmath>

#include <Eigen/Core>

#include "harmonic_nav/core/grid.hpp"

namespace harmonic_nav {

/// A planar vector with algebra (fields, steering, collision): Eigen's.
using Vec2 = Eigen::Vector2d;
using Mat2 = Eigen::Matrix2d;

/// A plain planar point (polygon vertices, follower paths): two doubles, no algebra.
struct Point2D {
  double x = 0.0;
  double y = 0.0;
};

constexpr double kPi = 3.14159265358979323846;

/// An angle wrapped into (-pi, pi].
inline double wrapAngle(double a) {
  a = std::remainder(a, 2.0 * kPi);
  return a <= -kPi ? a + 2.0 * kPi : a;
}

/// Composition a * b of planar rigid transforms (b expressed in a's frame).
inline Pose2D compose(const Pose2D& a, const Pose2D& b) {
  const double c = std::cos(a.yaw), s = std::sin(a.yaw);
  return Pose2D{a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, wrapAngle(a.yaw + b.yaw)};
}
/// Inverse of a planar rigid transform.
inline Pose2D inverse(const Pose2D& a) {
  const double c = std::cos(a.yaw), s = std::sin(a.yaw);
  return Pose2D{-(c * a.x + s * a.y), -(-s * a.x + c * a.y), wrapAngle(-a.yaw)};
}

}  // namespace harmonic_nav
