// The project's own 2D GJK distance (Gilbert, Johnson and Keerthi 1988) between the convex
// cores of two shapes, reduced by the shapes' radii. libccd 2.1 has no distance query; the
// tests check this one against libccd's intersection verdict and an exact oracle.
//
// The simplex is kept with the support points of A and B that made each vertex, so the closest
// points follow from the barycentric coordinates of the point of the simplex nearest the
// origin. Sub-simplex selection is exhaustive (2D has at most 3 edges to look at), which is
// simpler and no slower than Johnson's sub-algorithm at this size.
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "harmonic_nav/core/collision/collision.hpp"

namespace harmonic_nav {
namespace collision {

void DistanceOptions::validate() const {
  if (max_iterations < 1)
    throw std::invalid_argument("DistanceOptions.max_iterations must be >= 1 (got " + std::to_string(max_iterations) + ")");
  if (!(relative_tolerance > 0.0 && relative_tolerance < 1.0))
    throw std::invalid_argument("DistanceOptions.relative_tolerance must be in (0, 1) (got " +
                                detail::fmt(relative_tolerance) + ")");
}

std::string Separation::summary() const {
  std::ostringstream s;
  s << toString(status) << ": distance " << distance << " m";
  if (status == CollisionStatus::kSeparated)
    s << " between (" << point_a.x() << ", " << point_a.y() << ") and (" << point_b.x() << ", " << point_b.y() << ")";
  s << ", " << iterations << " GJK iterations" << (converged ? "" : " (not converged)");
  return s.str();
}

namespace {

struct SVert {
  Vec2 w = Vec2::Zero(), a = Vec2::Zero(), b = Vec2::Zero();  // w = a - b
};

struct Simplex {
  SVert v[3];
  double lambda[3] = {1.0, 0.0, 0.0};
  int n = 0;
};

/// Closest point of segment [p, q] to the origin; reduces `s` (holding exactly p and q).
Vec2 closestOnSegment(const SVert& p, const SVert& q, Simplex& out) {
  const Vec2 e = q.w - p.w;
  const double ee = e.squaredNorm();
  const double t = ee > 0.0 ? -p.w.dot(e) / ee : 0.0;
  if (t <= 0.0) {
    out.n = 1;
    out.v[0] = p;
    out.lambda[0] = 1.0;
    return p.w;
  }
  if (t >= 1.0) {
    out.n = 1;
    out.v[0] = q;
    out.lambda[0] = 1.0;
    return q.w;
  }
  out.n = 2;
  out.v[0] = p;
  out.v[1] = q;
  out.lambda[0] = 1.0 - t;
  out.lambda[1] = t;
  return p.w + t * e;
}

/// Closest point of the simplex to the origin; reduces the simplex. Returns false when the
/// origin lies in the (closed) triangle.
bool closest(Simplex& s, Vec2& v) {
  if (s.n == 1) {
    s.lambda[0] = 1.0;
    v = s.v[0].w;
    return true;
  }
  if (s.n == 2) {
    Simplex r;
    v = closestOnSegment(s.v[0], s.v[1], r);
    s = r;
    return true;
  }
  const Vec2 &p = s.v[0].w, &q = s.v[1].w, &r = s.v[2].w;
  const double c1 = detail::cross(q - p, -p), c2 = detail::cross(r - q, -q), c3 = detail::cross(p - r, -r);
  if ((c1 >= 0 && c2 >= 0 && c3 >= 0) || (c1 <= 0 && c2 <= 0 && c3 <= 0)) return false;
  Simplex best;
  double bestd = std::numeric_limits<double>::infinity();
  const int pairs[3][2] = {{0, 1}, {1, 2}, {2, 0}};
  for (const auto& pr : pairs) {
    Simplex t;
    const Vec2 c = closestOnSegment(s.v[pr[0]], s.v[pr[1]], t);
    const double d = c.squaredNorm();
    if (d < bestd) bestd = d, best = t, v = c;
  }
  s = best;
  return true;
}

}  // namespace

Separation distance(const PlacedShape& A, const PlacedShape& B, const DistanceOptions& options) {
  if (A.shape == nullptr || B.shape == nullptr) throw std::invalid_argument("distance query: shape is null");
  validatePose(A.pose, "distance query: pose of shape A");
  validatePose(B.pose, "distance query: pose of shape B");
  const Shape& sa = *A.shape;
  const Shape& sb = *B.shape;
  const Transform2D Ta(A.pose), Tb(B.pose);
  auto supportVert = [&](const Vec2& d) {
    SVert r;
    r.a = Ta.apply(sa.coreSupport(Ta.inverseRotate(d)));
    r.b = Tb.apply(sb.coreSupport(Tb.inverseRotate(-d)));
    r.w = r.a - r.b;
    return r;
  };

  Separation out;
  Simplex s;
  s.n = 1;
  s.v[0].a = Ta.apply(sa.core()[0]);
  s.v[0].b = Tb.apply(sb.core()[0]);
  s.v[0].w = s.v[0].a - s.v[0].b;
  Vec2 v = s.v[0].w;
  double scale = std::max(1.0, v.norm());
  bool inside = false;
  int it = 0;
  out.converged = false;
  for (; it < options.max_iterations; ++it) {
    const double vv = v.squaredNorm();
    if (vv <= 1e-30 * scale * scale) {
      inside = true;
      out.converged = true;
      break;
    }
    const SVert w = supportVert(-v);
    scale = std::max(scale, w.w.norm());
    // No progress possible: the support point is no further along -v than v itself.
    if (vv - v.dot(w.w) <= options.relative_tolerance * vv) {
      out.converged = true;
      break;
    }
    bool repeated = false;
    for (int i = 0; i < s.n; ++i) repeated = repeated || (s.v[i].w == w.w);
    if (repeated) {
      out.converged = true;
      break;
    }
    const Simplex prev = s;
    s.v[s.n++] = w;
    Vec2 nv = Vec2::Zero();
    if (!closest(s, nv)) {
      inside = true;
      out.converged = true;
      break;
    }
    if (nv.squaredNorm() >= vv) {  // rounding: no strict decrease, keep the previous answer
      s = prev;
      out.converged = true;
      break;
    }
    v = nv;
  }
  out.iterations = it + 1;
  const double rsum = sa.radius() + sb.radius();
  const double core = inside ? 0.0 : v.norm();
  if (inside || core <= rsum) {
    out.status = CollisionStatus::kIntersecting;
    out.distance = 0.0;
    return out;
  }
  Vec2 pa = Vec2::Zero(), pb = Vec2::Zero();
  for (int i = 0; i < s.n; ++i) {
    pa += s.lambda[i] * s.v[i].a;
    pb += s.lambda[i] * s.v[i].b;
  }
  const Vec2 u = v / core;  // from B towards A
  out.status = CollisionStatus::kSeparated;
  out.distance = core - rsum;
  out.point_a = pa - sa.radius() * u;
  out.point_b = pb + sb.radius() * u;
  return out;
}

}  // namespace collision
}  // namespace harmonic_nav
