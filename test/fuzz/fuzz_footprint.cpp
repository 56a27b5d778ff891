// libFuzzer target: ROS footprint strings (collision/shapes.hpp footprintFromString) and the
// collision queries on what parses. Bad text must throw std::invalid_argument, never crash;
// a parsed footprint must be a valid convex polygon whose queries agree with each other.
// Seeds in test/fuzz/corpus/fuzz_footprint/.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "harmonic_nav/core/collision/collision.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace harmonic_nav;
  using namespace harmonic_nav::collision;
  const std::string text(reinterpret_cast<const char*>(data), size);
  Shape s;
  try {
    s = footprintFromString(text);
  } catch (const std::invalid_argument&) {
    return 0;
  }
  const ConvexPolygon poly(s.core());  // stored CCW and convex: must re-validate
  if (!(poly.area() > 0.0)) std::abort();
  // Queries against a unit box placed from the input's length, far and near.
  const Shape box = Shape::box(1.0, 1.0);
  double scale = 0.0;
  for (const Vec2& v : s.core()) scale = std::max(scale, v.cwiseAbs().maxCoeff());
  if (!std::isfinite(scale) || scale > 1e6) return 0;  // huge coordinates: precision is moot
  for (double dx : {0.0, 0.3 * scale, 3.0 * scale + 2.0}) {
    const PlacedShape a(s, Pose2D{0.0, 0.0, 0.1 * static_cast<double>(size % 7)});
    const PlacedShape b(box, Pose2D{dx, 0.0, 0.0});
    const Separation d = distance(a, b);
    if (!(d.distance >= 0.0)) std::abort();
    const Penetration p = penetration(a, b);
    if ((p.status == CollisionStatus::kIntersecting) != (d.status == CollisionStatus::kIntersecting)) std::abort();
    if (p.status == CollisionStatus::kIntersecting && !(p.depth >= 0.0)) std::abort();
    (void)intersect(a, b, Algorithm::kGJK);
    (void)intersect(a, b, Algorithm::kMPR);
  }
  return 0;
}
