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
    throw std::invalid_argument("DistanceOptions.max_iterations must be >= 1 (got " +
                                std::to_string(max_iterations) + ")");
  if (!(relative_tolerance > 0.0 && relative_tolerance < 1.0))
    throw std::invalid_argument("DistanceOptions.relative_tolerance must be in (0, 1) (got " +
                                detail::fmt(relative_tolerance) + ")");
}

std::string Separation::summary() const {
  std::ostringstream s;
  s << toString(status) << ": distance " << distance << " m";
  if (status == CollisionStatus::kSeparated)
    s << " between (" << point_a.x() << ", " << point_a.y() << ") and (" << point_b.x() << ", "
      << point_b.y() << ")";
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
  const double c1 = detail::cross(q - p, -p), c2 = detail::cross(r - q, -q),
               c3 = detail::cross(p - r, -r);
  // A flat triangle (cores of one or two points give segment-like differences) holds no area:
  // fall through to its edges; an origin on them shows as |v| = 0 in the caller.
  const double area2 = detail::cross(q - p, r - p);
  const double scale2 = std::max({p.squaredNorm(), q.squaredNorm(), r.squaredNorm()});
  if (std::fabs(area2) > 1e-13 * scale2 &&
      ((c1 >= 0 && c2 >= 0 && c3 >= 0) || (c1 <= 0 && c2 <= 0 && c3 <= 0)))
    return false;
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

struct Gjk {
  Simplex s;
  Vec2 v = Vec2::Zero();
  bool inside = false;
  bool converged = false;
  int iterations = 0;
};

struct Pair {
  const Shape& sa;
  const Shape& sb;
  Transform2D Ta, Tb;
  SVert support(const Vec2& d) const {
    SVert r;
    r.a = Ta.apply(sa.coreSupport(Ta.inverseRotate(d)));
    r.b = Tb.apply(sb.coreSupport(Tb.inverseRotate(-d)));
    r.w = r.a - r.b;
    return r;
  }
};

Gjk runGjk(const Pair& P, const DistanceOptions& options) {
  Gjk g;
  Simplex& s = g.s;
  // Start from a support point (every simplex vertex must lie on the boundary of A - B, or
  // EPA's polygon would not be convex), in the direction from A's centre to B's.
  s.n = 1;
  const Vec2 ca = P.Ta.apply(P.sa.core()[0]), cb = P.Tb.apply(P.sb.core()[0]);
  Vec2 d0 = cb - ca;
  if (!(d0.squaredNorm() > 0.0)) d0 = Vec2(1.0, 0.0);
  s.v[0] = P.support(d0);
  Vec2 v = s.v[0].w;
  double scale = std::max(1.0, v.norm());
  int it = 0;
  for (; it < options.max_iterations; ++it) {
    const double vv = v.squaredNorm();
    if (vv <= 1e-30 * scale * scale) {
      g.inside = true;
      g.converged = true;
      break;
    }
    const SVert w = P.support(-v);
    scale = std::max(scale, w.w.norm());
    // No progress possible: the support point is no further along -v than v itself.
    if (vv - v.dot(w.w) <= options.relative_tolerance * vv) {
      g.converged = true;
      break;
    }
    bool repeated = false;
    for (int i = 0; i < s.n; ++i) repeated = repeated || (s.v[i].w == w.w);
    if (repeated) {
      g.converged = true;
      break;
    }
    const Simplex prev = s;
    s.v[s.n++] = w;
    Vec2 nv = Vec2::Zero();
    if (!closest(s, nv)) {
      g.inside = true;
      g.converged = true;
      break;
    }
    if (nv.squaredNorm() >= vv) {  // rounding: no strict decrease, keep the previous answer
      s = prev;
      g.converged = true;
      break;
    }
    v = nv;
  }
  g.v = v;
  g.iterations = it + 1;
  return g;
}

void checkQuery(const PlacedShape& A, const PlacedShape& B, const char* what) {
  if (A.shape() == nullptr || B.shape() == nullptr)
    throw std::invalid_argument(std::string(what) + ": shape is null");
  if (!A.finite()) validatePose(A.pose(), std::string(what) + ": pose of shape A");
  if (!B.finite()) validatePose(B.pose(), std::string(what) + ": pose of shape B");
}

}  // namespace

Separation distance(const PlacedShape& A, const PlacedShape& B, const DistanceOptions& options) {
  options.validate();
  checkQuery(A, B, "distance query");
  const Shape& sa = *A.shape();
  const Shape& sb = *B.shape();
  const Pair P{sa, sb, A.transform(), B.transform()};
  const Gjk g = runGjk(P, options);
  Separation out;
  out.iterations = g.iterations;
  out.converged = g.converged;
  const double rsum = sa.radius() + sb.radius();
  const double core = g.inside ? 0.0 : g.v.norm();
  if (g.inside || core <= rsum) {
    out.status = CollisionStatus::kIntersecting;
    out.distance = 0.0;
    return out;
  }
  Vec2 pa = Vec2::Zero(), pb = Vec2::Zero();
  for (int i = 0; i < g.s.n; ++i) {
    pa += g.s.lambda[i] * g.s.v[i].a;
    pb += g.s.lambda[i] * g.s.v[i].b;
  }
  const Vec2 u = g.v / core;  // from B towards A
  out.status = CollisionStatus::kSeparated;
  out.distance = core - rsum;
  out.point_a = pa - sa.radius() * u;
  out.point_b = pb + sb.radius() * u;
  return out;
}

Penetration penetrationEpa2D(const PlacedShape& A, const PlacedShape& B,
                             const DistanceOptions& options) {
  options.validate();
  checkQuery(A, B, "penetration query");
  const Shape& sa = *A.shape();
  const Shape& sb = *B.shape();
  const Pair P{sa, sb, A.transform(), B.transform()};
  const Gjk g = runGjk(P, options);
  const double rsum = sa.radius() + sb.radius();
  Penetration out;
  out.algorithm = Algorithm::kGJK;
  if (!g.inside) {
    // Cores apart: only the rounded parts overlap (or nothing does).
    const double core = g.v.norm();
    if (core > rsum) return out;
    Vec2 pa = Vec2::Zero(), pb = Vec2::Zero();
    for (int i = 0; i < g.s.n; ++i) {
      pa += g.s.lambda[i] * g.s.v[i].a;
      pb += g.s.lambda[i] * g.s.v[i].b;
    }
    const Vec2 u = core > 0.0 ? Vec2(g.v / core) : Vec2(1.0, 0.0);  // from B towards A
    out.status = CollisionStatus::kIntersecting;
    out.depth = rsum - core;
    out.direction = -u;
    out.contact = 0.5 * (pa - sa.radius() * u + pb + sb.radius() * u);
    return out;
  }
  out.status = CollisionStatus::kIntersecting;
  // Expanding polytope (EPA) in 2D from GJK's triangle. When GJK stopped with the origin on a
  // segment of support points (|v| = 0), a third support point off that segment makes the
  // triangle (the origin then lies on its edge, and EPA finds out whether that edge is on the
  // boundary: depth 0, touching, or a chord through the inside). The origin on a single support
  // point is a touching contact: core depth 0.
  std::vector<SVert> poly;
  if (g.s.n == 3) {
    poly.assign(g.s.v, g.s.v + 3);
  } else if (g.s.n == 2) {
    const Vec2 e = g.s.v[1].w - g.s.v[0].w;
    const Vec2 n(-e.y(), e.x());
    const double tol =
        1e-12 * std::max(1.0, std::max(g.s.v[0].w.norm(), g.s.v[1].w.norm())) * n.norm();
    for (const Vec2& d : {n, Vec2(-n)}) {
      const SVert w = P.support(d);
      if (d.dot(w.w - g.s.v[0].w) > tol) {
        poly = {g.s.v[0], g.s.v[1], w};
        break;
      }
    }
  }
  if (poly.size() == 3 && detail::cross(poly[1].w - poly[0].w, poly[2].w - poly[0].w) < 0)
    std::swap(poly[1], poly[2]);
  double depth = 0.0;
  Vec2 normal(1.0, 0.0);
  Vec2 pa = g.s.v[0].a, pb = g.s.v[0].b;
  if (poly.size() == 3) {
    double scale = 1.0;
    for (const SVert& p : poly) scale = std::max(scale, p.w.norm());
    for (int it = 0; it < 4 * options.max_iterations; ++it) {
      std::size_t best = 0;
      double bd = std::numeric_limits<double>::infinity();
      Vec2 bn = Vec2::Zero();
      for (std::size_t i = 0; i < poly.size(); ++i) {
        const Vec2 e = poly[(i + 1) % poly.size()].w - poly[i].w;
        const double len = e.norm();
        if (len <= 0.0) continue;
        const Vec2 n(e.y() / len, -e.x() / len);  // outward for a counter-clockwise loop
        const double d = n.dot(poly[i].w);
        if (d < bd) bd = d, best = i, bn = n;
      }
      const SVert w = P.support(bn);
      const double dw = bn.dot(w.w);
      depth = std::max(0.0, bd);
      normal = bn;
      const SVert& p0 = poly[best];
      const SVert& p1 = poly[(best + 1) % poly.size()];
      const Vec2 e = p1.w - p0.w;
      const double t = std::clamp((depth * bn - p0.w).dot(e) / e.squaredNorm(), 0.0, 1.0);
      pa = p0.a + t * (p1.a - p0.a);
      pb = p0.b + t * (p1.b - p0.b);
      if (dw - bd <= 1e-12 * scale) break;
      poly.insert(poly.begin() + static_cast<std::ptrdiff_t>(best + 1), w);
      scale = std::max(scale, w.w.norm());
    }
  }
  out.depth = depth + rsum;
  out.direction = normal;
  out.contact = 0.5 * (pa + sa.radius() * normal + pb - sb.radius() * normal);
  return out;
}

}  // namespace collision
}  // namespace harmonic_nav
