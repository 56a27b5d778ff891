// libccd's C API for the queries of collision.hpp (collision_warm.cpp has the warm-started GJK of
// gjk_warm.hpp, the only other user). 2D shapes become thin prisms: libccd works in
// 3D, so each shape is extruded along z (A to [-h, h], B to [-h/2, h/2]). h is larger than any
// planar penetration of the pair, so that EPA and MPR never prefer the z direction.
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
    throw std::invalid_argument("CcdOptions.epa_tolerance must be a finite number > 0 (got " +
                                detail::fmt(epa_tolerance) + ")");
  if (!(mpr_tolerance > 0.0) || !std::isfinite(mpr_tolerance))
    throw std::invalid_argument("CcdOptions.mpr_tolerance must be a finite number > 0 (got " +
                                detail::fmt(mpr_tolerance) + ")");
  if (!(dist_tolerance > 0.0) || !std::isfinite(dist_tolerance))
    throw std::invalid_argument("CcdOptions.dist_tolerance must be a finite number > 0 (got " +
                                detail::fmt(dist_tolerance) + ")");
}

std::string Penetration::summary() const {
  std::ostringstream s;
  s << toString(status) << " (" << toString(algorithm) << ")";
  if (status == CollisionStatus::kIntersecting)
    s << ": depth " << depth << " m along (" << direction.x() << ", " << direction.y()
      << "), contact (" << contact.x() << ", " << contact.y() << ")";
  return s.str();
}

namespace {

struct Prism {
  double c, s, tx, ty;  // rotation and translation
  const Vec2* v;        // core vertices (body frame)
  std::size_t n;
  double r;             // radius swept around the core
  double h;             // prism half height
  double cx, cy;        // a point inside (world)
};

void prismSupport(const void* obj, const ccd_vec3_t* dir, ccd_vec3_t* out) {
  // Shape::support written out in scalars (this is libccd's inner loop).
  const Prism& p = *static_cast<const Prism*>(obj);
  const double lx = p.c * dir->v[0] + p.s * dir->v[1], ly = -p.s * dir->v[0] + p.c * dir->v[1];
  std::size_t best = 0;
  double bd = p.v[0].x() * lx + p.v[0].y() * ly;
  for (std::size_t i = 1; i < p.n; ++i) {
    const double d = p.v[i].x() * lx + p.v[i].y() * ly;
    if (d > bd) bd = d, best = i;
  }
  double qx = p.v[best].x(), qy = p.v[best].y();
  if (p.r > 0.0) {
    const double len = std::sqrt(lx * lx + ly * ly);
    if (len > 0.0) qx += p.r * lx / len, qy += p.r * ly / len;
  }
  out->v[0] = p.c * qx - p.s * qy + p.tx;
  out->v[1] = p.s * qx + p.c * qy + p.ty;
  out->v[2] = dir->v[2] >= 0.0 ? p.h : -p.h;  // h differs between A and B (see makePrisms)
}

void prismCentre(const void* obj, ccd_vec3_t* out) {
  const Prism& p = *static_cast<const Prism*>(obj);
  out->v[0] = p.cx;
  out->v[1] = p.cy;
  out->v[2] = 0.0;
}

void checkPlaced(const PlacedShape& s, const char* which) {
  if (s.shape() == nullptr)
    throw std::invalid_argument(std::string("collision query: shape ") + which + " is null");
  if (!s.finite()) validatePose(s.pose(), std::string("collision query: pose of shape ") + which);
}

void fillPrism(const PlacedShape& a, double h, Prism& p) {
  const Transform2D& T = a.transform();
  p.c = T.c;
  p.s = T.s;
  p.tx = T.t.x();
  p.ty = T.t.y();
  p.v = a.coreData();
  p.n = a.coreSize();
  p.r = a.radius();
  p.h = h;
  p.cx = a.worldCentre().x();
  p.cy = a.worldCentre().y();
}

void makePrisms(const PlacedShape& a, const PlacedShape& b, Prism& pa, Prism& pb) {
  checkPlaced(a, "A");
  checkPlaced(b, "B");
  // A spans z in [-h, h] and B in [-h/2, h/2]: with equal heights every support point taken
  // with dir.z == 0 would lie at z = 0, the origin's level, and EPA then stops on a face
  // through the origin (depth 0, "touching"). The z penetration, 1.5 h, exceeds any planar one.
  const double h = 2.0 * (a.boundingRadius() + b.boundingRadius()) + 1.0;
  fillPrism(a, h, pa);
  fillPrism(b, 0.5 * h, pb);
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

CollisionStatus intersectWith(const PlacedShape& a, const PlacedShape& b, const ccd_t& ccd,
                              Algorithm algorithm) {
  Prism pa, pb;
  makePrisms(a, b, pa, pb);
  const int hit = algorithm == Algorithm::kGJK ? ccdGJKIntersect(&pa, &pb, &ccd)
                                               : ccdMPRIntersect(&pa, &pb, &ccd);
  return hit ? CollisionStatus::kIntersecting : CollisionStatus::kSeparated;
}

// libccd's settings for the default options, built once at load time (no per-query setup).
const ccd_t kDefaultCcd = [] {
  ccd_t c;
  initCcd(c, CcdOptions());
  return c;
}();

}  // namespace

CollisionStatus intersect(const PlacedShape& a, const PlacedShape& b, const CcdOptions& options) {
  options.validate();
  ccd_t ccd;
  initCcd(ccd, options);
  return intersectWith(a, b, ccd, options.algorithm);
}

CollisionStatus intersect(const PlacedShape& a, const PlacedShape& b, Algorithm algorithm) {
  return intersectWith(a, b, kDefaultCcd, algorithm);
}

Penetration penetration(const PlacedShape& a, const PlacedShape& b, const CcdOptions& options) {
  options.validate();
  if (options.algorithm == Algorithm::kGJK) return penetrationEpa2D(a, b);
  Prism pa, pb;
  makePrisms(a, b, pa, pb);
  const CcdOptions def;
  ccd_t local;
  const bool is_default =
      options.max_iterations == def.max_iterations && options.epa_tolerance == def.epa_tolerance &&
      options.mpr_tolerance == def.mpr_tolerance && options.dist_tolerance == def.dist_tolerance;
  if (!is_default) initCcd(local, options);
  const ccd_t& ccd = is_default ? kDefaultCcd : local;
  ccd_real_t depth = 0.0;
  ccd_vec3_t dir, pos;
  ccdVec3Set(&dir, 0, 0, 0);
  ccdVec3Set(&pos, 0, 0, 0);
  const int rc = ccdMPRPenetration(&pa, &pb, &ccd, &depth, &dir, &pos);
  Penetration r;
  r.algorithm = options.algorithm;
  if (rc == -2)
    throw std::runtime_error("collision: libccd ran out of memory in the penetration query");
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
