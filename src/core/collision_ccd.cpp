// The only place where libccd's C API is used. 2D shapes become thin prisms: libccd works in
// 3D, so each shape is extruded along z (A to [-h, h], B to [-h/2, h/2]). h is larger than any planar
// penetration of the pair, so that EPA and MPR never prefer the z direction.
#include <ccd/ccd.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "harmonic_nav/core/collision/collision.hpp"

namespace harmonic_nav {
namespace collision {

const char* toString(CollisionStatus s) {
  return s == CollisionStatus::kIntersecting ? "intersecting" : "separated";
}
const char* toString(Algorithm a) { return a == Algorithm::kGJK ? "gjk" : "mpr"; }
Algorithm algorithmFromString(const std::string& s) {
  if (s == "gjk" || s == "GJK") return Algorithm::kGJK;
  if (s == "mpr" || s == "MPR") return Algorithm::kMPR;
  throw std::invalid_argument("collision algorithm must be 'gjk' or 'mpr' (got '" + s + "')");
}

void CcdOptions::validate() const {
  if (max_iterations < 1) throw std::invalid_argument("CcdOptions.max_iterations must be >= 1");
  if (!(epa_tolerance > 0.0) || !std::isfinite(epa_tolerance))
    throw std::invalid_argument("CcdOptions.epa_tolerance must be a finite number > 0 (got " + detail::fmt(epa_tolerance) + ")");
  if (!(mpr_tolerance > 0.0) || !std::isfinite(mpr_tolerance))
    throw std::invalid_argument("CcdOptions.mpr_tolerance must be a finite number > 0 (got " + detail::fmt(mpr_tolerance) + ")");
  if (!(dist_tolerance > 0.0) || !std::isfinite(dist_tolerance))
    throw std::invalid_argument("CcdOptions.dist_tolerance must be a finite number > 0 (got " + detail::fmt(dist_tolerance) + ")");
}

std::string Penetration::summary() const {
  std::ostringstream s;
  s << toString(status) << " (" << toString(algorithm) << ")";
  if (status == CollisionStatus::kIntersecting)
    s << ": depth " << depth << " m along (" << direction.x() << ", " << direction.y() << "), contact ("
      << contact.x() << ", " << contact.y() << ")";
  return s.str();
}

namespace {

struct Prism {
  const Shape* shape;
  Transform2D T;
  Vec2 centre;
  double h;
};

void prismSupport(const void* obj, const ccd_vec3_t* dir, ccd_vec3_t* out) {
  const Prism& p = *static_cast<const Prism*>(obj);
  const Vec2 d(dir->v[0], dir->v[1]);
  const Vec2 q = p.T.apply(p.shape->support(p.T.inverseRotate(d)));
  out->v[0] = q.x();
  out->v[1] = q.y();
  out->v[2] = dir->v[2] >= 0.0 ? p.h : -p.h;  // h differs between A and B (see makePrisms)
}

void prismCentre(const void* obj, ccd_vec3_t* out) {
  const Prism& p = *static_cast<const Prism*>(obj);
  out->v[0] = p.centre.x();
  out->v[1] = p.centre.y();
  out->v[2] = 0.0;
}

Vec2 coreCentre(const Shape& s) {
  Vec2 c = Vec2::Zero();
  for (const Vec2& v : s.core()) c += v;
  return c / static_cast<double>(s.core().size());
}

void makePrisms(const PlacedShape& a, const PlacedShape& b, Prism& pa, Prism& pb) {
  if (a.shape == nullptr || b.shape == nullptr) throw std::invalid_argument("collision query: shape is null");
  validatePose(a.pose, "collision query: pose of shape A");
  validatePose(b.pose, "collision query: pose of shape B");
  // A spans z in [-h, h] and B in [-h/2, h/2]: with equal heights every support point taken
  // with dir.z == 0 would lie at z = 0, the origin's level, and EPA then stops on a face
  // through the origin (depth 0, "touching"). The z penetration, 1.5 h, exceeds any planar one.
  const double h = 2.0 * (a.shape->boundingRadius() + b.shape->boundingRadius()) + 1.0;
  pa.shape = a.shape;
  pa.T = Transform2D(a.pose);
  pa.centre = pa.T.apply(coreCentre(*a.shape));
  pa.h = h;
  pb.shape = b.shape;
  pb.T = Transform2D(b.pose);
  pb.centre = pb.T.apply(coreCentre(*b.shape));
  pb.h = 0.5 * h;
}

void initCcd(ccd_t& ccd, const CcdOptions& o) {
  CCD_INIT(&ccd);
  ccd.support1 = prismSupport;
  ccd.support2 = prismSupport;
  ccd.center1 = prismCentre;
  ccd.center2 = prismCentre;
  ccd.max_iterations = o.max_iterations;
  ccd.epa_tolerance = o.epa_tolerance;
  ccd.mpr_tolerance = o.mpr_tolerance;
  ccd.dist_tolerance = o.dist_tolerance;
}

}  // namespace

CollisionStatus intersect(const PlacedShape& a, const PlacedShape& b, const CcdOptions& options) {
  options.validate();
  Prism pa, pb;
  makePrisms(a, b, pa, pb);
  ccd_t ccd;
  initCcd(ccd, options);
  const int hit = options.algorithm == Algorithm::kGJK ? ccdGJKIntersect(&pa, &pb, &ccd) : ccdMPRIntersect(&pa, &pb, &ccd);
  return hit ? CollisionStatus::kIntersecting : CollisionStatus::kSeparated;
}

CollisionStatus intersect(const PlacedShape& a, const PlacedShape& b, Algorithm algorithm) {
  static const CcdOptions gjk = [] {
    CcdOptions o;
    o.algorithm = Algorithm::kGJK;
    return o;
  }();
  static const CcdOptions mpr = [] {
    CcdOptions o;
    o.algorithm = Algorithm::kMPR;
    return o;
  }();
  return intersect(a, b, algorithm == Algorithm::kGJK ? gjk : mpr);
}

Penetration penetration(const PlacedShape& a, const PlacedShape& b, const CcdOptions& options) {
  options.validate();
  if (options.algorithm == Algorithm::kGJK) return penetrationEpa2D(a, b);
  Prism pa, pb;
  makePrisms(a, b, pa, pb);
  ccd_t ccd;
  initCcd(ccd, options);
  ccd_real_t depth = 0.0;
  ccd_vec3_t dir, pos;
  ccdVec3Set(&dir, 0, 0, 0);
  ccdVec3Set(&pos, 0, 0, 0);
  const int rc = ccdMPRPenetration(&pa, &pb, &ccd, &depth, &dir, &pos);
  Penetration r;
  r.algorithm = options.algorithm;
  if (rc == -2) throw std::runtime_error("collision: libccd ran out of memory in the penetration query");
  if (rc != 0) return r;
  r.status = CollisionStatus::kIntersecting;
  r.depth = depth;
  Vec2 d(dir.v[0], dir.v[1]);
  const double n = d.norm();
  r.direction = n > 0.0 ? Vec2(d / n) : Vec2(Vec2::Zero());
  r.contact = Vec2(pos.v[0], pos.v[1]);
  return r;
}

}  // namespace collision
}  // namespace harmonic_nav
