// libccd's GJK intersection with a chosen first direction and a count of support calls
// (collision/gjk_warm.hpp). The second place that uses libccd's C API, beside collision_ccd.cpp:
// it needs its own callbacks (first direction, counting support), and reads the shapes only
// through the public collision::support().
#include <ccd/ccd.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "harmonic_nav/core/collision/gjk_warm.hpp"

namespace harmonic_nav {
namespace collision {

namespace {

struct Body {
  const PlacedShape* s;
  double h;                     // prism half height
  std::array<double, 3> first;  // first direction (A only)
  mutable int calls = 0;        // support calls (A only: one per support of A - B)
  mutable std::array<double, 3> last{1, 0, 0};
};

void bodySupport(const void* obj, const ccd_vec3_t* dir, ccd_vec3_t* out) {
  const Body& b = *static_cast<const Body*>(obj);
  const Vec2 p = support(*b.s, Vec2(dir->v[0], dir->v[1]));
  out->v[0] = p.x();
  out->v[1] = p.y();
  out->v[2] = dir->v[2] >= 0.0 ? b.h : -b.h;
}
// Support of A, counting and remembering the direction (libccd asks A along dir, B along -dir).
void bodySupportA(const void* obj, const ccd_vec3_t* dir, ccd_vec3_t* out) {
  const Body& b = *static_cast<const Body*>(obj);
  ++b.calls;
  b.last = {dir->v[0], dir->v[1], dir->v[2]};
  bodySupport(obj, dir, out);
}
void bodyFirstDir(const void* obj1, const void*, ccd_vec3_t* dir) {
  const Body& a = *static_cast<const Body*>(obj1);
  ccdVec3Set(dir, a.first[0], a.first[1], a.first[2]);
}

}  // namespace

GjkTrace intersectGjkTraced(const PlacedShape& a, const PlacedShape& b, GjkStart start,
                            const std::array<double, 3>& dir) {
  if (a.shape() == nullptr || b.shape() == nullptr)
    throw std::invalid_argument("intersectGjkTraced: shape is null");
  if (!a.finite() || !b.finite())
    throw std::invalid_argument("intersectGjkTraced: pose is not finite");
  const double h = 2.0 * (a.boundingRadius() + b.boundingRadius()) + 1.0;
  Body A{&a, h, {1, 0, 0}}, B{&b, 0.5 * h, {1, 0, 0}};
  if (start == GjkStart::kCentres) {
    const Vec2 d = b.worldCentre() - a.worldCentre();
    if (d.squaredNorm() > 0.0) A.first = {d.x(), d.y(), 0.0};
  } else if (start == GjkStart::kGiven) {
    const double n = dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2];
    if (n > 0.0 && std::isfinite(n)) A.first = dir;
  }
  ccd_t ccd;
  CCD_INIT(&ccd);
  ccd.support1 = bodySupportA;
  ccd.support2 = bodySupport;
  ccd.first_dir = bodyFirstDir;
  ccd.max_iterations = 1000;
  GjkTrace t;
  t.status =
      ccdGJKIntersect(&A, &B, &ccd) ? CollisionStatus::kIntersecting : CollisionStatus::kSeparated;
  t.support_calls = A.calls;
  t.last_dir = A.last;
  return t;
}

}  // namespace collision
}  // namespace harmonic_nav
