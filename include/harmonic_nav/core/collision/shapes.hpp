// Convex 2D shapes for collision queries: polygon, disc, box, capsule and robot footprints.
//
// Every shape is stored the same way: a convex *core* (one point, a segment, or a convex
// polygon with counter-clockwise vertices) swept by a disc of `radius` >= 0. A disc is a point
// core with a radius, a capsule a segment core with a radius, a box or polygon a polygon core
// with radius 0. The support function of such a shape is the core's support plus
// radius * d / |d|, and GJK distances are computed between cores and then reduced by the radii,
// which is exact for the rounded shapes too.
//
// Shapes are defined in their own (body) frame; a Pose2D (x, y, yaw) places them in the world.
// Header-only; uses the standard library and Eigen only. Bad input throws
// std::invalid_argument naming the shape, the field and the bad value.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "harmonic_nav/core/geometry.hpp"
#include "harmonic_nav/core/error.hpp"
#include "harmonic_nav/core/grid.hpp"

namespace harmonic_nav {
namespace collision {

using harmonic_nav::Vec2;  // core/geometry.hpp
using harmonic_nav::kPi;  // core/geometry.hpp

/// The orientation of a vertex list as given by the caller.
enum class Orientation { kCounterClockwise, kClockwise };
inline const char* toString(Orientation o) {
  return o == Orientation::kCounterClockwise ? "counter-clockwise" : "clockwise";
}

namespace detail {
inline double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }
inline std::string fmt(double v) { return showNumber(v); }  // core/error.hpp
inline std::string fmt(const Vec2& p) { return "(" + fmt(p.x()) + ", " + fmt(p.y()) + ")"; }
inline void requireFinite(const Vec2& p, const std::string& what) {
  if (!std::isfinite(p.x()) || !std::isfinite(p.y()))
    throw std::invalid_argument(what + " must be finite (got " + fmt(p) + ")");
}
/// Twice the signed area of a closed vertex loop (positive: counter-clockwise).
inline double signedArea2(const std::vector<Vec2>& v) {
  double a = 0.0;
  for (std::size_t i = 0, n = v.size(); i < n; ++i) a += cross(v[i], v[(i + 1) % n]);
  return a;
}
}  // namespace detail

/// Throws std::invalid_argument when a pose is not finite; `what` names the pose.
inline void validatePose(const Pose2D& p, const std::string& what = "pose") {
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.yaw))
    throw std::invalid_argument(what + " must be finite (got x=" + detail::fmt(p.x) +
                                ", y=" + detail::fmt(p.y) + ", yaw=" + detail::fmt(p.yaw) + ")");
}

/// A rigid transform of the plane: rotation by yaw, then translation. Precomputes cos/sin.
struct Transform2D {
  double c = 1.0, s = 0.0;
  Vec2 t = Vec2::Zero();
  Transform2D() = default;
  explicit Transform2D(const Pose2D& p) : c(std::cos(p.yaw)), s(std::sin(p.yaw)), t(p.x, p.y) {}
  Vec2 apply(const Vec2& q) const {
    return Vec2(c * q.x() - s * q.y() + t.x(), s * q.x() + c * q.y() + t.y());
  }
  Vec2 rotate(const Vec2& q) const { return Vec2(c * q.x() - s * q.y(), s * q.x() + c * q.y()); }
  Vec2 inverseRotate(const Vec2& q) const {
    return Vec2(c * q.x() + s * q.y(), -s * q.x() + c * q.y());
  }
  Vec2 inverseApply(const Vec2& q) const { return inverseRotate(q - t); }
};

// Poses compose as everywhere in the core (core/geometry.hpp; the yaw wrapped into (-pi, pi]).
using harmonic_nav::compose;
using harmonic_nav::inverse;

/// A convex polygon: at least 3 vertices, stored counter-clockwise, strictly convex (no
/// repeated, collinear or reflex vertices), non-zero area.
class ConvexPolygon {
 public:
  ConvexPolygon() = default;
  /// Checks the loop and stores it counter-clockwise (a clockwise loop is reversed and
  /// inputOrientation() says so). Throws std::invalid_argument for fewer than 3 vertices,
  /// non-finite coordinates, repeated vertices, collinear or reflex (non-convex) corners and
  /// self-intersecting loops. `name` is used in error messages.
  explicit ConvexPolygon(std::vector<Vec2> vertices, const std::string& name = "polygon")
      : v_(std::move(vertices)) {
    const std::size_t n = v_.size();
    if (n < 3)
      throw std::invalid_argument(name + ": a convex polygon needs at least 3 vertices (got " +
                                  std::to_string(n) + ")");
    double scale = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      detail::requireFinite(v_[i], name + ": vertex " + std::to_string(i));
      scale = std::max(scale, v_[i].cwiseAbs().maxCoeff());
    }
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 e = v_[(i + 1) % n] - v_[i];
      if (e.norm() <= 1e-12 * std::max(1.0, scale))
        throw std::invalid_argument(name + ": vertices " + std::to_string(i) + " and " +
                                    std::to_string((i + 1) % n) + " coincide at " +
                                    detail::fmt(v_[i]) + " (degenerate polygon)");
    }
    const double area2 = detail::signedArea2(v_);
    if (std::fabs(area2) <= 1e-12 * std::max(1.0, scale * scale))
      throw std::invalid_argument(name + ": the vertices enclose no area (degenerate polygon)");
    orientation_ = area2 > 0 ? Orientation::kCounterClockwise : Orientation::kClockwise;
    if (area2 < 0) std::reverse(v_.begin(), v_.end());
    // Every corner must turn left by a clear margin; together with a total turn of 2*pi (the
    // loop winds once) this rules out reflex corners and self-intersections.
    double turn = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 a = v_[(i + n - 1) % n], b = v_[i], c = v_[(i + 1) % n];
      const Vec2 e1 = b - a, e2 = c - b;
      const double cr = detail::cross(e1, e2);
      if (!(cr > 1e-12 * e1.norm() * e2.norm()))
        throw std::invalid_argument(name + ": vertex " + std::to_string(i) + " at " +
                                    detail::fmt(b) +
                                    (std::fabs(cr) <= 1e-12 * e1.norm() * e2.norm()
                                         ? " is collinear with its neighbours (degenerate polygon)"
                                         : " is a reflex corner (polygon is not convex)"));
      turn += std::atan2(cr, e1.dot(e2));
    }
    if (std::fabs(turn - 2.0 * kPi) > 1e-6)
      throw std::invalid_argument(name + ": the vertex loop winds " +
                                  detail::fmt(turn / (2.0 * kPi)) +
                                  " times (self-intersecting, not a convex polygon)");
  }

  /// The convex hull of a point set (Andrew's monotone chain; collinear points dropped), for
  /// shapes given as unordered point sets as in seed 003. Throws when the hull has no area.
  static ConvexPolygon hullOf(std::vector<Vec2> pts, const std::string& name = "point set") {
    for (std::size_t i = 0; i < pts.size(); ++i)
      detail::requireFinite(pts[i], name + ": point " + std::to_string(i));
    std::sort(pts.begin(), pts.end(), [](const Vec2& a, const Vec2& b) {
      return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
    });
    pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
    if (pts.size() < 3)
      throw std::invalid_argument(name + ": the convex hull needs 3 distinct points (got " +
                                  std::to_string(pts.size()) + ")");
    std::vector<Vec2> h(2 * pts.size());
    std::size_t k = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      while (k >= 2 && detail::cross(h[k - 1] - h[k - 2], pts[i] - h[k - 2]) <= 0) --k;
      h[k++] = pts[i];
    }
    for (std::size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
      while (k >= t && detail::cross(h[k - 1] - h[k - 2], pts[i - 1] - h[k - 2]) <= 0) --k;
      h[k++] = pts[i - 1];
    }
    h.resize(k - 1);
    if (h.size() < 3)
      throw std::invalid_argument(name + ": all points are collinear (degenerate hull)");
    return ConvexPolygon(std::move(h), name);
  }

  const std::vector<Vec2>& vertices() const { return v_; }
  std::size_t size() const { return v_.size(); }
  Orientation inputOrientation() const { return orientation_; }
  double area() const { return 0.5 * detail::signedArea2(v_); }
  Vec2 centroid() const {
    double a = 0.0;
    Vec2 c = Vec2::Zero();
    for (std::size_t i = 0, n = v_.size(); i < n; ++i) {
      const double w = detail::cross(v_[i], v_[(i + 1) % n]);
      a += w;
      c += w * (v_[i] + v_[(i + 1) % n]);
    }
    return c / (3.0 * a);
  }
  /// True when p lies inside or on the boundary (within `tol`).
  bool contains(const Vec2& p, double tol = 0.0) const {
    for (std::size_t i = 0, n = v_.size(); i < n; ++i) {
      const Vec2 e = v_[(i + 1) % n] - v_[i];
      if (detail::cross(e, p - v_[i]) < -tol * e.norm()) return false;
    }
    return true;
  }
  /// The vertex furthest along d.
  Vec2 support(const Vec2& d) const {
    std::size_t best = 0;
    double bd = v_[0].dot(d);
    for (std::size_t i = 1; i < v_.size(); ++i) {
      const double x = v_[i].dot(d);
      if (x > bd) bd = x, best = i;
    }
    return v_[best];
  }

 private:
  std::vector<Vec2> v_;
  Orientation orientation_ = Orientation::kCounterClockwise;
};

/// Which primitive a Shape was made from.
enum class ShapeKind { kPolygon, kDisc, kBox, kCapsule };
inline const char* toString(ShapeKind k) {
  switch (k) {
    case ShapeKind::kPolygon: return "polygon";
    case ShapeKind::kDisc: return "disc";
    case ShapeKind::kBox: return "box";
    case ShapeKind::kCapsule: return "capsule";
  }
  return "?";
}

/// A convex shape in its body frame: a convex core (1 point, 2 points or a CCW convex polygon)
/// swept by a disc of `radius()`.
class Shape {
 public:
  Shape() : Shape(ShapeKind::kDisc, {Vec2::Zero()}, 0.0) {}

  static Shape polygon(const ConvexPolygon& p) {
    return Shape(ShapeKind::kPolygon, p.vertices(), 0.0);
  }
  static Shape polygon(std::vector<Vec2> vertices, const std::string& name = "polygon") {
    return polygon(ConvexPolygon(std::move(vertices), name));
  }
  /// A disc of radius [m] > 0 centred on the body origin.
  static Shape disc(double radius) {
    if (!(radius > 0.0) || !std::isfinite(radius))
      throw std::invalid_argument("disc.radius must be a finite number > 0 (got " +
                                  detail::fmt(radius) + ")");
    return Shape(ShapeKind::kDisc, {Vec2::Zero()}, radius);
  }
  /// An axis-aligned box of size length (x) by width (y) [m], centred on the body origin.
  static Shape box(double length, double width) {
    if (!(length > 0.0) || !std::isfinite(length))
      throw std::invalid_argument("box.length must be a finite number > 0 (got " +
                                  detail::fmt(length) + ")");
    if (!(width > 0.0) || !std::isfinite(width))
      throw std::invalid_argument("box.width must be a finite number > 0 (got " +
                                  detail::fmt(width) + ")");
    const double hx = 0.5 * length, hy = 0.5 * width;
    return Shape(ShapeKind::kBox, {Vec2(-hx, -hy), Vec2(hx, -hy), Vec2(hx, hy), Vec2(-hx, hy)},
                 0.0);
  }
  /// A capsule: the segment from (-length/2, 0) to (length/2, 0) swept by a disc of `radius`.
  static Shape capsule(double length, double radius) {
    if (!(length > 0.0) || !std::isfinite(length))
      throw std::invalid_argument("capsule.length must be a finite number > 0 (got " +
                                  detail::fmt(length) + ")");
    if (!(radius > 0.0) || !std::isfinite(radius))
      throw std::invalid_argument("capsule.radius must be a finite number > 0 (got " +
                                  detail::fmt(radius) + ")");
    return Shape(ShapeKind::kCapsule, {Vec2(-0.5 * length, 0.0), Vec2(0.5 * length, 0.0)}, radius);
  }

  ShapeKind kind() const { return kind_; }
  const std::vector<Vec2>& core() const { return core_; }
  double radius() const { return radius_; }
  /// Radius of the smallest origin-centred disc holding the shape (for broad-phase culling).
  double boundingRadius() const { return bounding_; }
  /// Mean of the core's vertices: a point inside the shape (MPR's interior point).
  const Vec2& coreCentre() const { return centre_; }

  /// Support point in the body frame: the point of the shape furthest along d (d != 0).
  Vec2 support(const Vec2& d) const {
    Vec2 p = coreSupport(d);
    if (radius_ > 0.0) {
      const double n = d.norm();
      if (n > 0.0) p += (radius_ / n) * d;
    }
    return p;
  }
  /// Support point of the core only.
  Vec2 coreSupport(const Vec2& d) const {
    const Vec2* best = &core_[0];
    double bd = best->dot(d);
    for (std::size_t i = 1; i < core_.size(); ++i) {
      const double x = core_[i].dot(d);
      if (x > bd) bd = x, best = &core_[i];
    }
    return *best;
  }
  /// The core's vertices placed at `pose`.
  std::vector<Vec2> worldCore(const Pose2D& pose) const {
    const Transform2D T(pose);
    std::vector<Vec2> out;
    out.reserve(core_.size());
    for (const Vec2& p : core_) out.push_back(T.apply(p));
    return out;
  }
  /// An outline of the shape at `pose` for drawing: the polygon, or arcs sampled with
  /// `segments` points per full turn for rounded shapes.
  std::vector<Vec2> outline(const Pose2D& pose, int segments = 32) const {
    const Transform2D T(pose);
    std::vector<Vec2> out;
    if (radius_ <= 0.0) {
      for (const Vec2& p : core_) out.push_back(T.apply(p));
      return out;
    }
    for (int i = 0; i < segments; ++i) {
      const double a = 2.0 * kPi * i / segments;
      out.push_back(T.apply(support(Vec2(std::cos(a), std::sin(a)))));
    }
    return out;
  }

 private:
  Shape(ShapeKind k, std::vector<Vec2> core, double radius)
      : kind_(k), core_(std::move(core)), radius_(radius) {
    bounding_ = 0.0;
    centre_ = Vec2::Zero();
    for (const Vec2& p : core_) bounding_ = std::max(bounding_, p.norm()), centre_ += p;
    bounding_ += radius_;
    centre_ /= static_cast<double>(core_.size());
  }
  ShapeKind kind_;
  std::vector<Vec2> core_;
  double radius_ = 0.0;
  double bounding_ = 0.0;
  Vec2 centre_ = Vec2::Zero();
};

/// A shape placed in the world: a reference to the shape (which must outlive it) and a pose,
/// with the pose's rotation precomputed so that repeated queries do not pay for cos/sin. A
/// non-finite pose is accepted here and rejected by every query, naming the shape.
class PlacedShape {
 public:
  PlacedShape() = default;
  PlacedShape(const Shape& s, const Pose2D& p)
      : shape_(&s),
        pose_(p),
        T_(p),
        centre_(T_.apply(s.coreCentre())),
        core_(s.core().data()),
        n_(s.core().size()),
        radius_(s.radius()),
        bounding_(s.boundingRadius()),
        finite_(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.yaw)) {}
  const Shape* shape() const { return shape_; }
  const Pose2D& pose() const { return pose_; }
  const Transform2D& transform() const { return T_; }
  bool finite() const { return finite_; }
  /// Cached from the shape, so that a query reads this object and the vertices only.
  const Vec2& worldCentre() const { return centre_; }
  const Vec2* coreData() const { return core_; }
  std::size_t coreSize() const { return n_; }
  double radius() const { return radius_; }
  double boundingRadius() const { return bounding_; }

 private:
  const Shape* shape_ = nullptr;
  Pose2D pose_;
  Transform2D T_;
  Vec2 centre_ = Vec2::Zero();
  const Vec2* core_ = nullptr;
  std::size_t n_ = 0;
  double radius_ = 0.0;
  double bounding_ = 0.0;
  bool finite_ = true;
};

/// Support point of a placed shape in world coordinates along world direction d.
inline Vec2 support(const Shape& s, const Transform2D& T, const Vec2& d) {
  return T.apply(s.support(T.inverseRotate(d)));
}

/// Parses ROS's footprint parameter string "[[x1, y1], [x2, y2], ...]" (as costmap_2d's
/// makeFootprintFromString accepts it) into a convex polygon shape. Throws
/// std::invalid_argument for malformed text, fewer than 3 points, or a non-convex footprint.
inline Shape footprintFromString(const std::string& text) {
  std::vector<Vec2> pts;
  std::vector<double> cur;
  int depth = 0;
  std::string num;
  auto flushNum = [&](std::size_t pos) {
    if (num.empty()) return;
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(num, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != num.size() || !std::isfinite(v))
      throw std::invalid_argument("footprint: bad number '" + num + "' before character " +
                                  std::to_string(pos) + " of \"" + text + "\"");
    cur.push_back(v);
    num.clear();
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char ch = text[i];
    if (ch == '[') {
      ++depth;
      if (depth > 2)
        throw std::invalid_argument("footprint: too many '[' at character " + std::to_string(i) +
                                    " of \"" + text + "\"");
      if (depth == 2) cur.clear();
    } else if (ch == ']') {
      flushNum(i);
      if (depth == 2) {
        if (cur.size() != 2)
          throw std::invalid_argument("footprint: point " + std::to_string(pts.size()) + " has " +
                                      std::to_string(cur.size()) +
                                      " coordinates, expected 2 in \"" + text + "\"");
        pts.emplace_back(cur[0], cur[1]);
      }
      --depth;
      if (depth < 0)
        throw std::invalid_argument("footprint: unbalanced ']' at character " + std::to_string(i) +
                                    " of \"" + text + "\"");
    } else if (ch == ',') {
      flushNum(i);
    } else if (std::isspace(static_cast<unsigned char>(ch))) {
      flushNum(i);
    } else {
      if (depth != 2)
        throw std::invalid_argument("footprint: unexpected '" + std::string(1, ch) +
                                    "' at character " + std::to_string(i) + " of \"" + text + "\"");
      num += ch;
    }
  }
  if (depth != 0) throw std::invalid_argument("footprint: unbalanced '[' in \"" + text + "\"");
  if (pts.empty()) throw std::invalid_argument("footprint: empty footprint \"" + text + "\"");
  if (pts.size() < 3)
    throw std::invalid_argument("footprint: needs at least 3 points (got " +
                                std::to_string(pts.size()) + ") in \"" + text + "\"");
  return Shape::polygon(ConvexPolygon(std::move(pts), "footprint"));
}

/// The robot's shape from costmap_2d's parameters: `footprint` when non-empty, else a disc of
/// `robot_radius` [m].
inline Shape footprintShape(const std::string& footprint, double robot_radius) {
  const bool blank = std::all_of(footprint.begin(), footprint.end(), [](char c) {
    return std::isspace(static_cast<unsigned char>(c)) != 0;
  });
  if (!blank && footprint != "[]") return footprintFromString(footprint);
  if (!(robot_radius > 0.0) || !std::isfinite(robot_radius))
    throw std::invalid_argument(
        "robot_radius must be a finite number > 0 when no footprint is given (got " +
        detail::fmt(robot_radius) + ")");
  return Shape::disc(robot_radius);
}

/// All pairwise differences a_i - b_j of two point sets, i outer, j inner: the points whose
/// convex hull is the Minkowski difference A - B (seed 003's "minkowski points").
inline std::vector<Vec2> minkowskiDifferencePoints(const std::vector<Vec2>& a,
                                                   const std::vector<Vec2>& b) {
  std::vector<Vec2> out;
  out.reserve(a.size() * b.size());
  for (const Vec2& p : a)
    for (const Vec2& q : b) out.push_back(p - q);
  return out;
}
/// The Minkowski difference A - B = {a - b} of two convex polygons, as a convex polygon.
inline ConvexPolygon minkowskiDifference(const ConvexPolygon& a, const ConvexPolygon& b) {
  return ConvexPolygon::hullOf(minkowskiDifferencePoints(a.vertices(), b.vertices()),
                               "Minkowski difference");
}

}  // namespace collision
}  // namespace harmonic_nav
