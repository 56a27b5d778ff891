// Convex shapes: construction checks, orientation, hull, support functions, footprints, poses
// and the Minkowski difference of seed 003's worked example.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "harmonic_nav/core/collision/shapes.hpp"

using namespace harmonic_nav;
using namespace harmonic_nav::collision;

namespace {

template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

}  // namespace

TEST(ConvexPolygon, StoresCounterClockwiseAndReportsInputOrientation) {
  const ConvexPolygon ccw({{0, 0}, {2, 0}, {2, 1}, {0, 1}});
  EXPECT_EQ(ccw.inputOrientation(), Orientation::kCounterClockwise);
  EXPECT_DOUBLE_EQ(ccw.area(), 2.0);
  const ConvexPolygon cw({{0, 0}, {0, 1}, {2, 1}, {2, 0}});
  EXPECT_EQ(cw.inputOrientation(), Orientation::kClockwise);
  EXPECT_DOUBLE_EQ(cw.area(), 2.0);  // reversed to counter-clockwise
  EXPECT_NEAR(cw.centroid().x(), 1.0, 1e-15);
  EXPECT_NEAR(cw.centroid().y(), 0.5, 1e-15);
  EXPECT_TRUE(cw.contains({1.0, 0.5}));
  EXPECT_TRUE(cw.contains({2.0, 1.0}));
  EXPECT_FALSE(cw.contains({2.0001, 0.5}));
}

TEST(ConvexPolygon, RejectsBadInputNamingTheProblem) {
  EXPECT_TRUE(contains(errorOf([] { ConvexPolygon({{0, 0}, {1, 0}}, "robot"); }),
                       "robot: a convex polygon needs at least 3"));
  EXPECT_TRUE(contains(errorOf([] { ConvexPolygon({{0, 0}, {1, 0}, {0.5, 0.2}, {1, 1}, {0, 1}}); }),
                       "reflex"));
  EXPECT_TRUE(
      contains(errorOf([] { ConvexPolygon({{0, 0}, {1, 0}, {2, 0}, {1, 1}}); }), "collinear"));
  EXPECT_TRUE(
      contains(errorOf([] { ConvexPolygon({{0, 0}, {1, 0}, {1, 0}, {1, 1}}); }), "coincide"));
  EXPECT_TRUE(contains(errorOf([] { ConvexPolygon({{0, 0}, {1, 0}, {2, 0}}); }), "no area"));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(contains(errorOf([&] { ConvexPolygon({{0, 0}, {nan, 0}, {1, 1}}); }),
                       "vertex 1 must be finite"));
  EXPECT_TRUE(contains(errorOf([] {
                         ConvexPolygon(
                             {{0, 0}, {std::numeric_limits<double>::infinity(), 0}, {1, 1}});
                       }),
                       "finite"));
  // A pentagram: every corner turns left, but the loop winds twice.
  std::vector<Vec2> star;
  for (int i = 0; i < 5; ++i)
    star.emplace_back(std::cos(4.0 * kPi * i / 5), std::sin(4.0 * kPi * i / 5));
  EXPECT_TRUE(contains(errorOf([&] { ConvexPolygon p(star); }), "self-intersecting"));
  // The seed's obstacle vertex order (3,2),(4,1),(3,4),(5,3) is a bow tie, not a polygon loop.
  EXPECT_FALSE(errorOf([] { ConvexPolygon({{3, 2}, {4, 1}, {3, 4}, {5, 3}}); }).empty());
}

TEST(ConvexPolygon, HullOfRandomPointsContainsThemAndIsConvex) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int t = 0; t < 200; ++t) {
    std::vector<Vec2> pts;
    const int n = 3 + t % 20;
    for (int i = 0; i < n; ++i) pts.emplace_back(u(rng), u(rng));
    const ConvexPolygon h = ConvexPolygon::hullOf(pts);
    for (const Vec2& p : pts) EXPECT_TRUE(h.contains(p, 1e-12));
    // Every hull vertex is one of the input points.
    for (const Vec2& v : h.vertices()) {
      bool found = false;
      for (const Vec2& p : pts) found = found || p == v;
      EXPECT_TRUE(found);
    }
  }
  EXPECT_TRUE(contains(errorOf([] { ConvexPolygon::hullOf({{0, 0}, {1, 1}, {2, 2}, {1, 1}}); }),
                       "collinear"));
  EXPECT_TRUE(
      contains(errorOf([] { ConvexPolygon::hullOf({{0, 0}, {0, 0}}); }), "3 distinct points"));
}

TEST(Shape, SupportFunctionsMatchBruteForceOverTheBoundary) {
  const std::vector<Shape> shapes = {Shape::disc(0.7), Shape::box(2.0, 0.5),
                                     Shape::capsule(1.5, 0.25),
                                     Shape::polygon({{0, 0}, {1, -0.5}, {1.5, 0.5}, {0.2, 1.0}})};
  const Pose2D pose{0.3, -1.2, 0.9};
  const Transform2D T(pose);
  for (const Shape& s : shapes) {
    const auto outline = s.outline(pose, 20000);  // dense boundary samples
    for (int k = 0; k < 36; ++k) {
      const Vec2 d(std::cos(0.17 + k * kPi / 18), std::sin(0.17 + k * kPi / 18));
      const Vec2 p = support(s, T, d);
      double best = -1e300;
      for (const Vec2& q : outline) best = std::max(best, q.dot(d));
      EXPECT_NEAR(p.dot(d), best, 1e-7) << toString(s.kind());
      EXPECT_GE(p.dot(d), best - 1e-12) << toString(s.kind());
    }
  }
  EXPECT_DOUBLE_EQ(Shape::box(2.0, 0.5).boundingRadius(), std::hypot(1.0, 0.25));
  EXPECT_DOUBLE_EQ(Shape::capsule(1.5, 0.25).boundingRadius(), 1.0);
}

TEST(Shape, PrimitivesRejectBadSizes) {
  EXPECT_TRUE(contains(errorOf([] { Shape::disc(0.0); }), "disc.radius"));
  EXPECT_TRUE(contains(errorOf([] { Shape::disc(std::nan("")); }), "disc.radius"));
  EXPECT_TRUE(contains(errorOf([] { Shape::box(1.0, -1.0); }), "box.width"));
  EXPECT_TRUE(contains(errorOf([] { Shape::box(std::numeric_limits<double>::infinity(), 1.0); }),
                       "box.length"));
  EXPECT_TRUE(contains(errorOf([] { Shape::capsule(0.0, 1.0); }), "capsule.length"));
  EXPECT_TRUE(contains(errorOf([] { Shape::capsule(1.0, 0.0); }), "capsule.radius"));
}

TEST(Footprint, ParsesRosFootprintStrings) {
  // The footprint of a TurtleBot-like base as written in costmap_common_params.yaml.
  const Shape s =
      footprintFromString("[[-0.105, -0.105], [-0.105, 0.105], [0.041, 0.105], [0.041, -0.105]]");
  ASSERT_EQ(s.kind(), ShapeKind::kPolygon);
  ASSERT_EQ(s.core().size(), 4u);
  EXPECT_DOUBLE_EQ(ConvexPolygon(s.core()).area(), 0.146 * 0.21);
  EXPECT_EQ(footprintFromString("[[0,0],[1,0],[0,1]]").core().size(), 3u);
  EXPECT_EQ(footprintShape("", 0.2).kind(), ShapeKind::kDisc);
  EXPECT_DOUBLE_EQ(footprintShape("[]", 0.2).radius(), 0.2);
  EXPECT_EQ(footprintShape("[[0,0],[1,0],[0,1]]", 0.2).kind(), ShapeKind::kPolygon);
}

TEST(Footprint, RejectsMalformedEmptyAndNonConvexFootprints) {
  EXPECT_TRUE(contains(errorOf([] { footprintFromString("[]"); }), "empty footprint"));
  EXPECT_TRUE(contains(errorOf([] { footprintFromString(""); }), "empty footprint"));
  EXPECT_TRUE(contains(errorOf([] { footprintFromString("[[0,0],[1,0]]"); }), "at least 3 points"));
  EXPECT_TRUE(
      contains(errorOf([] { footprintFromString("[[0,0,1],[1,0],[0,1]]"); }), "3 coordinates"));
  EXPECT_TRUE(contains(errorOf([] { footprintFromString("[[0,0],[1,x],[0,1]]"); }), "bad number"));
  EXPECT_TRUE(contains(errorOf([] { footprintFromString("[[0,0],[1,0],[0,1]"); }), "unbalanced"));
  EXPECT_TRUE(contains(errorOf([] { footprintFromString("[[0,0],[1,0],[0.2,0.2],[1,1],[0,1]]"); }),
                       "not convex"));
  EXPECT_TRUE(contains(errorOf([] { footprintFromString("[[0,0],[nan,0],[0,1]]"); }), "footprint"));
  EXPECT_TRUE(contains(errorOf([] { footprintShape("", 0.0); }), "robot_radius"));
  EXPECT_TRUE(contains(errorOf([] { footprintShape("  ", -1.0); }), "robot_radius"));
}

TEST(Pose, ComposeAndInverseAndValidation) {
  const Pose2D a{1.0, 2.0, 0.7}, b{-0.5, 0.25, -1.9};
  const Pose2D ab = compose(a, b);
  const Transform2D Ta(a), Tb(b), Tab(ab);
  const Vec2 q(0.3, -0.8);
  const Vec2 viaBoth = Ta.apply(Tb.apply(q)), direct = Tab.apply(q);
  EXPECT_NEAR((viaBoth - direct).norm(), 0.0, 1e-14);
  const Pose2D id = compose(a, inverse(a));
  EXPECT_NEAR(id.x, 0.0, 1e-15);
  EXPECT_NEAR(id.y, 0.0, 1e-15);
  EXPECT_NEAR(id.yaw, 0.0, 1e-15);
  EXPECT_NEAR((Ta.inverseApply(Ta.apply(q)) - q).norm(), 0.0, 1e-15);
  EXPECT_NO_THROW(validatePose(a));
  EXPECT_TRUE(contains(errorOf([] { validatePose(Pose2D{0, std::nan(""), 0}, "robot pose"); }),
                       "robot pose must be finite"));
  EXPECT_TRUE(
      contains(errorOf([] { validatePose(Pose2D{0, 0, std::numeric_limits<double>::infinity()}); }),
               "finite"));
}

// Seed 003, section 5.1: triangle robot (1,2),(0,3),(2,3) moved by the DT step to
// (2,2),(3,3),(1,3); quadrilateral obstacle (3,2),(4,1),(3,4),(5,3) that may move to
// (2,2),(3,1),(4,3),(2,4). The seed lists the 12 "minkowski points" robot_i - obstacle_j.
TEST(Minkowski, SeedWorkedExamplePoints) {
  const std::vector<Vec2> robot = {{2, 2}, {3, 3}, {1, 3}};
  const std::vector<Vec2> obstacle = {{2, 2}, {3, 1}, {4, 3}, {2, 4}};
  const std::vector<Vec2> pts = minkowskiDifferencePoints(robot, obstacle);
  // The list as printed in the seed (OCR text), in the seed's order.
  const std::vector<Vec2> seed = {{0, 0}, {-1, 1}, {-2, 1}, {0, -2}, {1, 1},   {0, -2},
                                  {-1, 0}, {1, -1}, {-1, 1}, {-2, -2}, {-3, 0}, {-1, -1}};
  ASSERT_EQ(pts.size(), seed.size());
  // Nine of the twelve agree exactly. Three printed points differ from robot_i - obstacle_j in
  // one sign: (2,2)-(4,3) = (-2,-1) is printed "(-2 1)" (comma and minus lost in the OCR),
  // (3,3)-(3,1) = (0,2) is printed (0,-2) and (1,3)-(3,1) = (-2,2) is printed (-2,-2): misprints
  // in the source, checked by hand. They do not change the seed's verdict (below).
  const std::vector<int> misprinted = {2, 5, 9};
  const std::vector<Vec2> corrected = {{-2, -1}, {0, 2}, {-2, 2}};
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const auto it = std::find(misprinted.begin(), misprinted.end(), static_cast<int>(k));
    if (it == misprinted.end()) {
      EXPECT_EQ(pts[k], seed[k]) << "point " << k;
    } else {
      EXPECT_EQ(pts[k], corrected[static_cast<std::size_t>(it - misprinted.begin())])
          << "point " << k;
      EXPECT_NE(pts[k], seed[k]) << "point " << k;
    }
  }
  // "The shape that encloses these points would also enclose the origin": it does, strictly,
  // both for the computed points and for the points exactly as printed.
  const ConvexPolygon diff = ConvexPolygon::hullOf(pts);
  EXPECT_TRUE(diff.contains(Vec2::Zero(), -1e-9));
  EXPECT_TRUE(ConvexPolygon::hullOf(seed).contains(Vec2::Zero(), -1e-9));
  // The same hull from the polygon-level Minkowski difference (obstacle as a point set).
  const ConvexPolygon d2 =
      minkowskiDifference(ConvexPolygon(robot), ConvexPolygon::hullOf(obstacle));
  EXPECT_EQ(d2.vertices(), diff.vertices());
  EXPECT_NEAR(d2.area(), diff.area(), 1e-12);
  // Before the move (robot at its start, obstacle at its start) the hull does not hold the origin.
  const std::vector<Vec2> robot0 = {{1, 2}, {0, 3}, {2, 3}};
  const std::vector<Vec2> obstacle0 = {{3, 2}, {4, 1}, {3, 4}, {5, 3}};
  EXPECT_FALSE(
      ConvexPolygon::hullOf(minkowskiDifferencePoints(robot0, obstacle0)).contains(Vec2::Zero()));
}
