// Collision queries between convex 2D shapes (shapes.hpp):
//   intersect()   -- GJK or MPR through libccd (2D shapes as thin prisms),
//   penetration() -- depth, direction and contact point by MPR through libccd, or by the
//                    project's own 2D GJK+EPA (libccd 2.1's EPA fails on thin prisms),
//   distance()    -- separation distance and closest points by the project's own 2D GJK
//                    (libccd 2.1 has no distance query; tests check it against libccd's
//                    intersection verdict and an exact polygon-polygon distance oracle).
//
// libccd's C API is used only in src/core/collision_ccd.cpp and collision_warm.cpp; this header
// uses the standard library and Eigen only. Non-finite poses throw std::invalid_argument naming the
// pose.
#pragma once

#include <string>

#include "harmonic_nav/core/collision/shapes.hpp"

namespace harmonic_nav {
namespace collision {

/// Verdict of a query. Touching shapes (distance 0) count as intersecting.
enum class CollisionStatus { kSeparated, kIntersecting };
const char* toString(CollisionStatus s);

/// The narrow-phase algorithm of libccd.
enum class Algorithm {
  kGJK,  ///< Gilbert-Johnson-Keerthi (intersection), with EPA for the penetration depth
  kMPR,  ///< Minkowski Portal Refinement (XenoCollide)
};
const char* toString(Algorithm a);
/// "gjk" or "mpr"; throws std::invalid_argument otherwise.
Algorithm algorithmFromString(const std::string& s);

/// Options of libccd's queries.
struct CcdOptions {
  Algorithm algorithm = Algorithm::kGJK;
  unsigned long max_iterations = 1000;  ///< iterations of GJK/EPA/MPR, >= 1
  double epa_tolerance = 1e-4;  ///< [m] EPA stops when the depth changes less (libccd's default)
  double mpr_tolerance = 1e-4;          ///< [m] MPR's portal boundary tolerance (libccd's default)
  double dist_tolerance = 1e-6;         ///< [m] GJK's distance tolerance (libccd's default)
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// Penetration of B into A: translating B by depth * direction leaves the shapes touching.
struct Penetration {
  CollisionStatus status = CollisionStatus::kSeparated;
  Algorithm algorithm = Algorithm::kGJK;
  double depth = 0.0;               ///< [m] >= 0; 0 when separated
  Vec2 direction = Vec2::Zero();    ///< unit vector (world frame); zero when separated
  Vec2 contact = Vec2::Zero();      ///< [m] a point of contact (world frame)
  std::string summary() const;
};

/// Options of the project's 2D GJK distance.
struct DistanceOptions {
  int max_iterations = 64;            ///< GJK iterations, >= 1
  double relative_tolerance = 1e-14;  ///< stop when |v|^2 - v.w <= tol * |v|^2, in (0, 1)
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// Result of a distance query.
struct Separation {
  CollisionStatus status = CollisionStatus::kSeparated;
  double distance = 0.0;          ///< [m] > 0 when separated, 0 when intersecting or touching
  Vec2 point_a = Vec2::Zero();    ///< closest point on A (world frame); meaningful when separated
  Vec2 point_b = Vec2::Zero();    ///< closest point on B (world frame)
  int iterations = 0;             ///< GJK iterations used
  bool converged = true;          ///< false when max_iterations was reached
  std::string summary() const;
};

/// Do A and B intersect (touching included)? libccd GJK or MPR as `algorithm` says.
CollisionStatus intersect(const PlacedShape& a, const PlacedShape& b,
                          Algorithm algorithm = Algorithm::kGJK);
CollisionStatus intersect(const PlacedShape& a, const PlacedShape& b, const CcdOptions& options);

/// Penetration depth and direction.
///  - Algorithm::kMPR: libccd's ccdMPRPenetration. MPR's depth is the depth along the portal
///    through the centres: a valid separating translation, >= the minimum depth.
///  - Algorithm::kGJK: the project's own 2D GJK + EPA on the shapes' cores (plus the radii),
///    which converges to the minimum translation distance. libccd 2.1's ccdGJKPenetration
///    (EPA) is not used: on the thin prisms it returned depths up to 0.36 m too small for about
///    3% of random polygon pairs (test/core/test_collision.cpp, docs/collision.md); FCL ships
///    a patched copy of that EPA for the same reason.
Penetration penetration(const PlacedShape& a, const PlacedShape& b,
                        const CcdOptions& options = CcdOptions());

/// The project's 2D GJK + EPA penetration (what penetration() uses for Algorithm::kGJK).
Penetration penetrationEpa2D(const PlacedShape& a, const PlacedShape& b,
                             const DistanceOptions& options = DistanceOptions());

/// Separation distance and closest points by the project's own 2D GJK on the shapes' cores,
/// reduced by their radii (exact for discs and capsules as well as polygons).
Separation distance(const PlacedShape& a, const PlacedShape& b,
                    const DistanceOptions& options = DistanceOptions());

/// Convenience: the world-frame support point of a placed shape along d.
inline Vec2 support(const PlacedShape& s, const Vec2& d) {
  return support(*s.shape(), s.transform(), d);
}

}  // namespace collision
}  // namespace harmonic_nav
