// Analytic fields against central differences, distances against brute force, and the grid
// field against analytic potentials sampled on a grid.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "harmonic_nav/core/fields/apf.hpp"
#include "harmonic_nav/core/fields/field.hpp"
#include "harmonic_nav/core/fields/gaussian.hpp"
#include "harmonic_nav/core/fields/grid_field.hpp"

using namespace harmonic_nav;
using namespace harmonic_nav::fields;

namespace {

// Central differences with h = 1e-5 m have truncation error ~h^2 |f'''| ~ 1e-10 and rounding
// error ~eps |f| / h ~ 1e-11 for the O(1)-scaled fields below; we allow 1e-6 relative to the
// size of the derivative (plus 1e-7 absolute).
void expectDerivativesMatch(const Field& f, const Vec2& q, const char* what) {
  const FieldSample s = f.sample(q);
  EXPECT_NEAR(s.value, f.value(q), 1e-12 * (1 + std::abs(s.value))) << what;
  const Vec2 gn = numericGradient(f, q);
  const double gscale = 1.0 + s.gradient.norm();
  EXPECT_LE((gn - s.gradient).norm(), 1e-6 * gscale + 1e-7)
      << what << " at (" << q.transpose() << "): analytic " << s.gradient.transpose() << " numeric "
      << gn.transpose();
  const Mat2 Hn = numericHessian(f, q);
  const double hscale = 1.0 + s.hessian.norm();
  EXPECT_LE((Hn - s.hessian).norm(), 1e-6 * hscale + 1e-7)
      << what << " at (" << q.transpose() << "):\nanalytic\n" << s.hessian << "\nnumeric\n" << Hn;
  EXPECT_NEAR(s.hessian(0, 1), s.hessian(1, 0), 1e-12 * hscale) << what;
}

std::vector<Vec2> randomPoints(int n, double lo, double hi, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  std::vector<Vec2> p;
  for (int i = 0; i < n; ++i) p.emplace_back(u(rng), u(rng));
  return p;
}

}  // namespace

TEST(GaussianFields, AttractorMatchesDefinitionAndDerivatives) {
  const GaussianAttractor a(Vec2(1.0, -0.5), 0.8, 1.5);
  EXPECT_DOUBLE_EQ(a.value(Vec2(1.0, -0.5)), 0.0);
  const Vec2 q(2.0, 0.3);
  const double d2 = (q - Vec2(1.0, -0.5)).squaredNorm();
  EXPECT_NEAR(a.value(q), 1.5 * (1 - std::exp(-d2 / (2 * 0.64))), 1e-15);
  for (const Vec2& p : randomPoints(50, -2, 4, 1)) expectDerivativesMatch(a, p, "attractor");
}

TEST(GaussianFields, RepulsorMatchesDefinitionAndDerivativesForEachSteepness) {
  for (int C : {1, 2, 3, 5}) {
    const GaussianRepulsor r(Vec2(-0.5, 0.5), 0.7, C, 0.8);
    EXPECT_DOUBLE_EQ(r.value(Vec2(-0.5, 0.5)), 0.8);
    const Vec2 q(0.1, 0.2);
    const double u = (q - Vec2(-0.5, 0.5)).squaredNorm() / 0.49;
    EXPECT_NEAR(r.value(q), 0.8 * std::exp(-std::pow(u, C)), 1e-15);
    for (const Vec2& p : randomPoints(50, -2, 1.5, 2 + C)) expectDerivativesMatch(r, p, "repulsor");
  }
}

TEST(GaussianFields, RejectsBadParametersNamingTheField) {
  EXPECT_THROW(GaussianAttractor(Vec2(0, 0), 0.0), std::invalid_argument);
  try {
    GaussianRepulsor(Vec2(0, 0), 1.0, 0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("steepness"), std::string::npos);
  }
}

TEST(ApfFields, WellsMatchDefinitionsAndDerivatives) {
  const Vec2 g(0.5, 0.25);
  const AttractiveWell para(WellKind::kParabolic, g, 2.0), cone(WellKind::kConic, g, 1.5),
      comb(WellKind::kCombined, g, 2.0, 1.2);
  const Vec2 q(2.5, -1.0);
  const double r = (q - g).norm();
  EXPECT_NEAR(para.value(q), 0.5 * 2.0 * r * r, 1e-14);
  EXPECT_NEAR(cone.value(q), 1.5 * r, 1e-14);
  EXPECT_NEAR(comb.value(q), 2.0 * 1.2 * r - 0.5 * 2.0 * 1.44, 1e-14);  // r > d*
  // The combined well is continuous in value and gradient across the switch distance.
  const Vec2 u = (q - g) / r;
  const Vec2 in = g + (1.2 - 1e-9) * u, out = g + (1.2 + 1e-9) * u;
  EXPECT_NEAR(comb.value(in), comb.value(out), 1e-8);
  EXPECT_LE((comb.gradient(in) - comb.gradient(out)).norm(), 1e-8);
  for (const Vec2& p : randomPoints(60, -3, 3, 7)) {
    if (std::abs((p - g).norm() - 1.2) < 1e-3) continue;  // the kink of the Hessian
    expectDerivativesMatch(para, p, "parabolic");
    expectDerivativesMatch(cone, p, "conic");
    expectDerivativesMatch(comb, p, "combined");
  }
}

TEST(ApfFields, PolygonDistanceMatchesBruteForceBoundarySampling) {
  const ConvexObstacle poly =
      ConvexObstacle::polygon({Vec2(0, 0), Vec2(2, 0.3), Vec2(2.5, 1.8), Vec2(0.4, 2.2)});
  // Oracle: the boundary sampled every 1e-4 of each edge; inside by the winding of the edges.
  std::vector<Vec2> boundary;
  const auto& v = poly.vertices();
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int k = 0; k < 10000; ++k)
      boundary.push_back(v[i] + (v[(i + 1) % v.size()] - v[i]) * (k / 10000.0));
  for (const Vec2& q : randomPoints(40, -1.5, 4, 11)) {
    double best = 1e9;
    for (const Vec2& b : boundary) best = std::min(best, (q - b).norm());
    bool inside = true;
    for (std::size_t i = 0; i < v.size(); ++i) {
      const Vec2 e = v[(i + 1) % v.size()] - v[i], w = q - v[i];
      if (e.x() * w.y() - e.y() * w.x() < 0) inside = false;
    }
    const DistanceSample ds = poly.distance(q);
    EXPECT_NEAR(ds.distance, inside ? -best : best, 5e-4) << q.transpose();
    EXPECT_NEAR(ds.gradient.norm(), 1.0, 1e-12);
  }
  EXPECT_THROW(ConvexObstacle::polygon({Vec2(0, 0), Vec2(1, 0), Vec2(1, 0), Vec2(0, 1)}),
               std::invalid_argument);
  // Clockwise input is accepted; a non-convex one names the vertex.
  EXPECT_NO_THROW(ConvexObstacle::polygon({Vec2(0, 0), Vec2(0, 1), Vec2(1, 1), Vec2(1, 0)}));
  try {
    ConvexObstacle::polygon({Vec2(0, 0), Vec2(2, 0), Vec2(1, 0.5), Vec2(2, 2), Vec2(0, 2)});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("not convex at vertex 2"), std::string::npos) << e.what();
  }
}

TEST(ApfFields, KhatibRepulsionMatchesDefinitionAndDerivatives) {
  KhatibRepulsion::Options o;
  o.zeta = 0.5;
  o.rho0 = 1.0;
  const KhatibRepulsion disc(ConvexObstacle::disc(Vec2(0, 0), 0.5), o);
  const Vec2 q(0.8, 0.0);  // rho = 0.3
  EXPECT_NEAR(disc.value(q), 0.5 * 0.5 * std::pow(1 / 0.3 - 1.0, 2), 1e-13);
  EXPECT_DOUBLE_EQ(disc.value(Vec2(1.6, 0)), 0.0);  // beyond rho0
  const KhatibRepulsion box(ConvexObstacle::box(-1, -0.5, 1, 0.5), o);
  int checked = 0;
  for (const Vec2& p : randomPoints(200, -2.2, 2.2, 5)) {
    for (const KhatibRepulsion* f : {&disc, &box}) {
      const double rho = f->obstacle().distance(p).distance;
      if (rho < 0.02 || std::abs(rho - o.rho0) < 1e-3) continue;
      // Skip points within 1e-3 of a vertex region boundary (Hessian jumps there).
      expectDerivativesMatch(*f, p, f == &disc ? "khatib disc" : "khatib box");
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
  // Inside the obstacle the potential is finite and descent (-gradient) leads out through the
  // nearest edge (x = -1, so toward -x).
  const FieldSample in = box.sample(Vec2(-0.9, 0.0));
  EXPECT_TRUE(std::isfinite(in.value));
  EXPECT_LT(-in.gradient.x(), 0.0);
  EXPECT_NEAR(in.gradient.y(), 0.0, 1e-12);
}

TEST(ApfFields, GnronRepulsionMatchesDefinitionAndDerivativesAndVanishesAtGoal) {
  for (double n : {1.0, 2.0, 3.0}) {
    KhatibRepulsion::Options o;
    o.zeta = 0.3;
    o.rho0 = 1.2;
    o.gnron = true;
    o.n = n;
    o.goal = Vec2(0.9, 0.2);
    const KhatibRepulsion f(ConvexObstacle::box(1.2, -1, 1.6, 1), o);
    EXPECT_DOUBLE_EQ(f.value(o.goal), 0.0);
    const Vec2 q(0.5, 0.6);
    const double rho = 1.2 - 0.5;
    EXPECT_NEAR(f.value(q),
                0.5 * 0.3 * std::pow(1 / rho - 1 / 1.2, 2) * std::pow((q - o.goal).norm(), n),
                1e-13);
    for (const Vec2& p : randomPoints(80, -0.5, 1.15, 9)) {
      if ((p - o.goal).norm() < 1e-2) continue;
      expectDerivativesMatch(f, p, "gnron");
    }
  }
}

TEST(ApfFields, SumAndApfFieldAddTheirParts) {
  ApfOptions ao;
  ao.repulsion.rho0 = 0.8;
  const ApfField f(Vec2(3, 0),
                   {ConvexObstacle::disc(Vec2(1.5, 0.2), 0.4), ConvexObstacle::box(0, 1, 3, 1.3)},
                   ao);
  for (const Vec2& p : randomPoints(40, -0.5, 3.5, 13)) {
    if (f.clearance(p) < 0.05) continue;
    EXPECT_NEAR(f.value(p), f.attractive().value(p) + f.repulsive().value(p), 1e-12);
    expectDerivativesMatch(f, p, "apf");
  }
  try {
    ApfOptions bad;
    bad.repulsion.rho0 = -1;
    bad.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rho0"), std::string::npos);
  }
}

TEST(GridField, QuadraticIsExactInsideAndRotatedFramesAreHandled) {
  GridInfo info;
  info.width = 40;
  info.height = 30;
  info.resolution = 0.1;
  info.origin = Pose2D{-1.0, 0.5, 0.4};
  Grid<double> g(info, 0.0);
  auto phi = [](const Vec2& q) {
    return 0.7 * q.x() * q.x() - 0.4 * q.x() * q.y() + 1.3 * q.y() * q.y() + q.x() - 2 * q.y();
  };
  for (int y = 0; y < info.height; ++y)
    for (int x = 0; x < info.width; ++x) {
      double wx, wy;
      info.cellToWorld(Cell{x, y}, wx, wy);
      g(x, y) = phi(Vec2(wx, wy));
    }
  const GridField f(g);
  const Mat2 H = (Mat2() << 1.4, -0.4, -0.4, 2.6).finished();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(3, 37), uy(3, 27);  // away from the border
  for (int i = 0; i < 50; ++i) {
    double wx, wy;
    info.gridToWorld(ux(rng), uy(rng), wx, wy);
    const Vec2 q(wx, wy);
    const FieldSample s = f.sample(q);
    const Vec2 grad(1.4 * q.x() - 0.4 * q.y() + 1, -0.4 * q.x() + 2.6 * q.y() - 2);
    // Bilinear interpolation of a quadratic is not exact in value: its error is at most
    // h^2 (|H'xx| + |H'yy|) / 8 with H' the Hessian in the grid frame; trace H = 4, so 0.005...
    EXPECT_NEAR(s.value, phi(q), 0.005 + 1e-12);
    // ...but central differences of a quadratic are exact and vary linearly, so the gradient is
    // exact, and the second differences are constant.
    EXPECT_LE((s.gradient - grad).norm(), 1e-9);
    EXPECT_LE((s.hessian - H).norm(), 1e-8);
  }
}

TEST(GridField, SmoothFieldConvergesAtSecondOrder) {
  auto phi = [](const Vec2& q) { return std::sin(q.x()) * std::cos(0.7 * q.y()); };
  auto grad = [](const Vec2& q) {
    return Vec2(std::cos(q.x()) * std::cos(0.7 * q.y()),
                -0.7 * std::sin(q.x()) * std::sin(0.7 * q.y()));
  };
  double err_prev = 0.0;
  for (double h : {0.1, 0.05, 0.025}) {
    GridInfo info;
    info.resolution = h;
    info.width = static_cast<int>(std::lround(4.0 / h));
    info.height = info.width;
    Grid<double> g(info, 0.0);
    for (int y = 0; y < info.height; ++y)
      for (int x = 0; x < info.width; ++x) g(x, y) = phi(Vec2((x + 0.5) * h, (y + 0.5) * h));
    const GridField f(g);
    double err = 0.0;
    for (const Vec2& q : randomPoints(100, 0.5, 3.5, 17))
      err = std::max(err, (f.gradient(q) - grad(q)).norm());
    if (err_prev > 0) {
      EXPECT_LT(err, err_prev / 3.0) << "h " << h;  // ~4x per halving
    }
    err_prev = err;
  }
  EXPECT_LT(err_prev, 1e-3);
}

TEST(GridField, NonFiniteNeighboursFallBackToOneSidedDifferences) {
  Grid<double> g(5, 1, 1.0, 0.0);
  for (int x = 0; x < 5; ++x) g(x, 0) = 2.0 * x;
  g(4, 0) = std::numeric_limits<double>::infinity();
  const GridField f(g);
  // At the centre of cell 3 the right neighbour is infinite: one-sided (left) difference = 2.
  EXPECT_NEAR(f.gradient(Vec2(3.5, 0.5)).x(), 2.0, 1e-12);
  EXPECT_THROW(GridField(Grid<double>()), std::invalid_argument);
}
