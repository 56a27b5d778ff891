// Collision queries against independent oracles: a separating-axis test, the exact
// polygon-polygon distance (minimum over vertex-edge distances), analytic disc and capsule
// distances, and seed 003's worked example.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "harmonic_nav/core/collision/collision.hpp"
#include "harmonic_nav/core/collision/sat.hpp"

using namespace harmonic_nav;
using namespace harmonic_nav::collision;

namespace {

// ---- Oracles (written independently of the library's GJK) ----------------------------------

std::vector<Vec2> world(const Shape& s, const Pose2D& p) { return s.worldCore(p); }

/// Separating-axis test on closed convex polygons: true when they overlap or touch.
bool satIntersect(const std::vector<Vec2>& a, const std::vector<Vec2>& b, double* mtd = nullptr) {
  return satOverlap(a, b, mtd);
}

double pointSegment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 e = b - a;
  const double t = std::clamp((p - a).dot(e) / e.squaredNorm(), 0.0, 1.0);
  return (a + t * e - p).norm();
}

/// Exact distance between disjoint convex polygons: min over vertex-edge distances both ways.
double polygonDistance(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  if (satIntersect(a, b)) return 0.0;
  double d = std::numeric_limits<double>::infinity();
  for (int pass = 0; pass < 2; ++pass) {
    const auto& p = pass == 0 ? a : b;
    const auto& q = pass == 0 ? b : a;
    for (const Vec2& v : p)
      for (std::size_t i = 0; i < q.size(); ++i)
        d = std::min(d, pointSegment(v, q[i], q[(i + 1) % q.size()]));
  }
  return d;
}

/// Distance between a point set's hull edges/points for cores of 1 or 2 points (discs, capsules).
double coreDistance(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  auto edges = [](const std::vector<Vec2>& p) {
    std::vector<std::pair<Vec2, Vec2>> e;
    if (p.size() == 1) e.emplace_back(p[0], p[0]);
    else if (p.size() == 2) e.emplace_back(p[0], p[1]);
    else for (std::size_t i = 0; i < p.size(); ++i) e.emplace_back(p[i], p[(i + 1) % p.size()]);
    return e;
  };
  if (a.size() >= 3 && b.size() >= 3) return polygonDistance(a, b);
  double d = std::numeric_limits<double>::infinity();
  for (const auto& ea : edges(a))
    for (const auto& eb : edges(b)) {
      // Segment-segment distance: 0 when they cross, else the least endpoint-segment distance.
      auto psd = [](const Vec2& p, const Vec2& s0, const Vec2& s1) {
        return (s1 - s0).squaredNorm() == 0.0 ? (p - s0).norm() : pointSegment(p, s0, s1);
      };
      auto orient = [](const Vec2& p, const Vec2& q, const Vec2& r) {
        const double c = (q - p).x() * (r - p).y() - (q - p).y() * (r - p).x();
        return (c > 0) - (c < 0);
      };
      if (orient(ea.first, ea.second, eb.first) * orient(ea.first, ea.second, eb.second) < 0 &&
          orient(eb.first, eb.second, ea.first) * orient(eb.first, eb.second, ea.second) < 0)
        return 0.0;  // proper crossing
      d = std::min({d, psd(ea.first, eb.first, eb.second), psd(ea.second, eb.first, eb.second),
                    psd(eb.first, ea.first, ea.second), psd(eb.second, ea.first, ea.second)});
    }
  if (a.size() >= 3) {  // a point or segment inside a polygon
    const ConvexPolygon pa(a);
    for (const Vec2& q : b)
      if (pa.contains(q)) return 0.0;
  }
  if (b.size() >= 3) {
    const ConvexPolygon pb(b);
    for (const Vec2& q : a)
      if (pb.contains(q)) return 0.0;
  }
  return d;
}

Shape randomPolygon(std::mt19937& rng, double size) {
  std::uniform_real_distribution<double> u(-size, size);
  std::uniform_int_distribution<int> n(3, 12);
  std::vector<Vec2> pts;
  const int k = n(rng);
  for (int i = 0; i < k; ++i) pts.emplace_back(u(rng), u(rng));
  return Shape::polygon(ConvexPolygon::hullOf(pts));
}

Pose2D randomPose(std::mt19937& rng, double range) {
  std::uniform_real_distribution<double> u(-range, range), a(-kPi, kPi);
  return Pose2D{u(rng), u(rng), a(rng)};
}

}  // namespace

TEST(Collision, SeedWorkedExampleMoveCollides) {
  // Seed 003: the robot's DT step to (2,2),(3,3),(1,3) collides with the obstacle's possible
  // move to (2,2),(3,1),(4,3),(2,4); before the move they are apart.
  const Shape robot1 = Shape::polygon({{2, 2}, {3, 3}, {1, 3}});
  const Shape obstacle1 = Shape::polygon(ConvexPolygon::hullOf({{2, 2}, {3, 1}, {4, 3}, {2, 4}}));
  const Shape robot0 = Shape::polygon({{1, 2}, {0, 3}, {2, 3}});
  const Shape obstacle0 = Shape::polygon(ConvexPolygon::hullOf({{3, 2}, {4, 1}, {3, 4}, {5, 3}}));
  const Pose2D origin;
  for (Algorithm alg : {Algorithm::kGJK, Algorithm::kMPR}) {
    EXPECT_EQ(intersect({robot1, origin}, {obstacle1, origin}, alg), CollisionStatus::kIntersecting)
        << toString(alg);
    EXPECT_EQ(intersect({robot0, origin}, {obstacle0, origin}, alg), CollisionStatus::kSeparated)
        << toString(alg);
  }
  EXPECT_EQ(distance({robot1, origin}, {obstacle1, origin}).status, CollisionStatus::kIntersecting);
  const Separation s0 = distance({robot0, origin}, {obstacle0, origin});
  EXPECT_EQ(s0.status, CollisionStatus::kSeparated);
  EXPECT_NEAR(s0.distance, polygonDistance(robot0.core(), obstacle0.core()), 1e-12);
  // The closest points: robot vertex (2,3) to the obstacle edge (3,2)-(3,4): distance 1.
  EXPECT_NEAR(s0.distance, 1.0, 1e-12);
  EXPECT_NEAR((s0.point_a - Vec2(2, 3)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((s0.point_b - Vec2(3, 3)).norm(), 0.0, 1e-12);
  // Moving the robot by translation instead of re-listing vertices gives the same verdict.
  EXPECT_EQ(intersect({robot0, Pose2D{1, 0, 0}}, {obstacle0, Pose2D{-1, 0, 0}}),
            CollisionStatus::kIntersecting);
}

TEST(Collision, RandomConvexPairsAgreeWithSeparatingAxisAndExactDistance) {
  std::mt19937 rng(20261213);
  int n_int = 0, n_sep = 0, gjk_ok = 0, mpr_ok = 0, own_ok = 0;
  double worst = 0.0;
  const int kPairs = 20000;
  for (int t = 0; t < kPairs; ++t) {
    const Shape a = randomPolygon(rng, 1.0), b = randomPolygon(rng, 1.0);
    const Pose2D pa = randomPose(rng, 1.5), pb = randomPose(rng, 1.5);
    const bool truth = satIntersect(world(a, pa), world(b, pb));
    (truth ? n_int : n_sep)++;
    const auto want = truth ? CollisionStatus::kIntersecting : CollisionStatus::kSeparated;
    gjk_ok += intersect({a, pa}, {b, pb}, Algorithm::kGJK) == want;
    mpr_ok += intersect({a, pa}, {b, pb}, Algorithm::kMPR) == want;
    const Separation s = distance({a, pa}, {b, pb});
    own_ok += s.status == want;
    EXPECT_TRUE(s.converged);
    const double exact = polygonDistance(world(a, pa), world(b, pb));
    worst = std::max(worst, std::fabs(s.distance - exact));
    if (s.status == CollisionStatus::kSeparated) {
      // The closest points lie on the shapes and are `distance` apart.
      EXPECT_NEAR((s.point_a - s.point_b).norm(), s.distance, 1e-9);
      EXPECT_TRUE(ConvexPolygon(world(a, pa)).contains(s.point_a, 1e-9));
      EXPECT_TRUE(ConvexPolygon(world(b, pb)).contains(s.point_b, 1e-9));
    }
  }
  EXPECT_GT(n_int, kPairs / 5);  // both classes well represented
  EXPECT_GT(n_sep, kPairs / 5);
  EXPECT_EQ(gjk_ok, kPairs);
  EXPECT_EQ(mpr_ok, kPairs);
  EXPECT_EQ(own_ok, kPairs);
  EXPECT_LE(worst, 1e-9);
  std::printf("random pairs: %d intersecting, %d separated; max |distance - exact| = %.3g m\n",
              n_int, n_sep, worst);
}

TEST(Collision, PenetrationDepthMatchesSeparatingAxisMinimum) {
  std::mt19937 rng(5);
  CcdOptions gjk;
  gjk.epa_tolerance = 1e-10;
  CcdOptions mpr;
  mpr.algorithm = Algorithm::kMPR;
  mpr.mpr_tolerance = 1e-10;
  int tested = 0;
  while (tested < 2000) {
    const Shape a = randomPolygon(rng, 1.0), b = randomPolygon(rng, 1.0);
    const Pose2D pa = randomPose(rng, 0.6), pb = randomPose(rng, 0.6);
    double mtd = 0.0;
    if (!satIntersect(world(a, pa), world(b, pb), &mtd)) continue;
    ++tested;
    const Penetration e = penetration({a, pa}, {b, pb}, gjk);
    ASSERT_EQ(e.status, CollisionStatus::kIntersecting);
    EXPECT_NEAR(e.depth, mtd, 1e-6);
    EXPECT_NEAR(e.direction.norm(), 1.0, 1e-12);
    // Translating B by depth along the direction leaves them touching: a little more separates,
    // a little less still overlaps.
    auto moved = [&](double by) {
      return Pose2D{pb.x + by * e.direction.x(), pb.y + by * e.direction.y(), pb.yaw};
    };
    EXPECT_FALSE(satIntersect(world(a, pa), world(b, moved(e.depth + 1e-6))));
    if (e.depth > 1e-5) {
      EXPECT_TRUE(satIntersect(world(a, pa), world(b, moved(e.depth - 1e-5))));
    }
    // MPR: a valid separating translation, never shorter than the minimum.
    const Penetration m = penetration({a, pa}, {b, pb}, mpr);
    ASSERT_EQ(m.status, CollisionStatus::kIntersecting);
    EXPECT_GE(m.depth, mtd - 1e-7);
    EXPECT_FALSE(satIntersect(world(a, pa),
                              world(b, Pose2D{pb.x + (m.depth + 1e-6) * m.direction.x(),
                                              pb.y + (m.depth + 1e-6) * m.direction.y(), pb.yaw})));
  }
  const Shape a = Shape::box(1, 1);
  EXPECT_EQ(penetration({a, Pose2D{}}, {a, Pose2D{3, 0, 0}}).status, CollisionStatus::kSeparated);
  // Grid-aligned boxes and triangles at grid offsets (the planner's situation): touching,
  // coincident and overlapping placements, where GJK's simplex is often degenerate.
  const std::vector<Shape> grid_shapes = {Shape::box(1, 1), Shape::box(2, 1),
                                          Shape::polygon({{0, 0}, {1, 0}, {0, 1}}),
                                          Shape::polygon({{-1, -1}, {0, 0}, {-2, 0}})};
  int checked = 0;
  for (const Shape& s1 : grid_shapes)
    for (const Shape& s2 : grid_shapes)
      for (int dx = -3; dx <= 3; ++dx)
        for (int dy = -3; dy <= 3; ++dy) {
          const Pose2D p1{0.5, 0.5, 0.0}, p2{0.5 + 0.5 * dx, 0.5 + 0.5 * dy, 0.0};
          double want = 0.0;
          const bool hit = satIntersect(world(s1, p1), world(s2, p2), &want);
          const Penetration e = penetration({s1, p1}, {s2, p2});
          ASSERT_EQ(e.status == CollisionStatus::kIntersecting, hit) << dx << "," << dy;
          EXPECT_EQ(distance({s1, p1}, {s2, p2}).status == CollisionStatus::kIntersecting, hit)
              << dx << "," << dy;
          if (!hit) continue;
          ++checked;
          EXPECT_NEAR(e.depth, want, 1e-9) << dx << "," << dy;
          if (want > 1e-9) {
            EXPECT_FALSE(satIntersect(
                world(s1, p1), world(s2, Pose2D{p2.x + (e.depth + 1e-7) * e.direction.x(),
                                                p2.y + (e.depth + 1e-7) * e.direction.y(), 0.0})))
                << dx << "," << dy;
          }
        }
  EXPECT_GT(checked, 200);
}

TEST(Collision, DiscsAndCapsulesAgainstAnalyticDistances) {
  const Shape d1 = Shape::disc(0.5), d2 = Shape::disc(0.25);
  const Separation s = distance({d1, Pose2D{0, 0, 0}}, {d2, Pose2D{3, 4, 0}});
  EXPECT_EQ(s.status, CollisionStatus::kSeparated);
  EXPECT_NEAR(s.distance, 5.0 - 0.75, 1e-12);
  EXPECT_NEAR((s.point_a - Vec2(0.3, 0.4)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((s.point_b - Vec2(3 - 0.15, 4 - 0.2)).norm(), 0.0, 1e-12);
  // Capsules: two parallel capsules 1 m apart (axis to axis), radii 0.2 and 0.1.
  const Shape c1 = Shape::capsule(2.0, 0.2), c2 = Shape::capsule(1.0, 0.1);
  EXPECT_NEAR(distance({c1, Pose2D{0, 0, 0}}, {c2, Pose2D{0.3, 1.0, 0}}).distance, 0.7, 1e-12);
  // End to end: caps 0.5 apart along the axis.
  EXPECT_NEAR(distance({c1, Pose2D{0, 0, 0}}, {c2, Pose2D{1.5 + 0.2 + 0.1 + 0.5, 0, 0}}).distance,
              0.5, 1e-12);

  // Overlapping discs: depth r1 + r2 - d along the centre line (B pushed away from A).
  const Penetration pd = penetration({d1, Pose2D{0, 0, 0}}, {d2, Pose2D{0.3, 0.4, 0}});
  ASSERT_EQ(pd.status, CollisionStatus::kIntersecting);
  EXPECT_NEAR(pd.depth, 0.75 - 0.5, 1e-12);
  EXPECT_NEAR((pd.direction - Vec2(0.6, 0.8)).norm(), 0.0, 1e-12);
  // A disc whose centre is inside a box: depth = distance to the nearest side + radius.
  const Penetration pbox = penetration({Shape::box(2.0, 1.0), Pose2D{}}, {d2, Pose2D{0.1, 0.3, 0}});
  ASSERT_EQ(pbox.status, CollisionStatus::kIntersecting);
  EXPECT_NEAR(pbox.depth, 0.2 + 0.25, 1e-12);
  EXPECT_NEAR((pbox.direction - Vec2(0, 1)).norm(), 0.0, 1e-12);

  std::mt19937 rng(11);
  std::uniform_real_distribution<double> r(0.05, 0.5), l(0.1, 1.5);
  int agree = 0, n = 0;
  for (int t = 0; t < 4000; ++t) {
    const Shape a = t % 3 == 0   ? Shape::disc(r(rng))
                    : t % 3 == 1 ? Shape::capsule(l(rng), r(rng))
                                 : randomPolygon(rng, 0.7);
    const Shape b = t % 2 == 0 ? Shape::capsule(l(rng), r(rng)) : Shape::disc(r(rng));
    const Pose2D pa = randomPose(rng, 1.2), pb = randomPose(rng, 1.2);
    const double exact =
        std::max(0.0, coreDistance(a.worldCore(pa), b.worldCore(pb)) - a.radius() - b.radius());
    const Separation sep = distance({a, pa}, {b, pb});
    EXPECT_NEAR(sep.distance, exact, 1e-9);
    const auto want = exact > 0.0 ? CollisionStatus::kSeparated : CollisionStatus::kIntersecting;
    // libccd's GJK works on the rounded support directly and stops within its tolerance, so
    // near-touching pairs are left out of the verdict comparison.
    if (std::fabs(coreDistance(a.worldCore(pa), b.worldCore(pb)) - a.radius() - b.radius()) >
        1e-4) {
      ++n;
      agree += intersect({a, pa}, {b, pb}, Algorithm::kGJK) == want &&
               intersect({a, pa}, {b, pb}, Algorithm::kMPR) == want;
    }
  }
  EXPECT_EQ(agree, n);
}

TEST(Collision, BadInputThrowsNamingThePose) {
  const Shape a = Shape::disc(1.0);
  const Pose2D nan{std::nan(""), 0, 0};
  try {
    intersect({a, Pose2D{}}, {a, nan});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("pose of shape B must be finite"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(
      penetration({a, Pose2D{0, 0, std::numeric_limits<double>::infinity()}}, {a, Pose2D{}}),
      std::invalid_argument);
  EXPECT_THROW(distance({a, nan}, {a, Pose2D{}}), std::invalid_argument);
  EXPECT_THROW(intersect(PlacedShape(), {a, Pose2D{}}), std::invalid_argument);
  CcdOptions o;
  o.epa_tolerance = 0.0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  DistanceOptions d;
  d.max_iterations = 0;
  EXPECT_THROW(d.validate(), std::invalid_argument);
  EXPECT_EQ(algorithmFromString("mpr"), Algorithm::kMPR);
  EXPECT_THROW(algorithmFromString("epa"), std::invalid_argument);
}
