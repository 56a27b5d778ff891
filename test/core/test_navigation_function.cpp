// Rimon-Koditschek navigation functions on sphere worlds: the value against the definition, the
// gradient against differences, the k search, descent from 100 sampled starts, and a k too
// small leaving a spurious minimum that an independent grid scan finds too.
#include <gtest/gtest.h>

#include <Eigen/LU>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "harmonic_nav/core/error.hpp"
#include "harmonic_nav/core/fields/navigation_function.hpp"
#include "harmonic_nav/core/fields/sphere_world_io.hpp"

using namespace harmonic_nav;
using namespace harmonic_nav::fields;

namespace {

// The definition, written out independently of navigation_function.hpp.
double betaOf(const SphereWorld& w, const Vec2& q) {
  double b = w.boundary.radius * w.boundary.radius - (q - w.boundary.centre).squaredNorm();
  for (const Sphere& s : w.obstacles) b *= (q - s.centre).squaredNorm() - s.radius * s.radius;
  return b;
}
double phiDirect(const SphereWorld& w, const Vec2& goal, double k, const Vec2& q) {
  const double g = (q - goal).squaredNorm();
  return g / std::pow(std::pow(g, k) + betaOf(w, q), 1.0 / k);
}
// k log gamma - sum log beta_i: increasing in phi, +inf outside free space.
double psiDirect(const SphereWorld& w, const Vec2& goal, double k, const Vec2& q) {
  const double b0 = w.boundary.radius * w.boundary.radius - (q - w.boundary.centre).squaredNorm();
  if (!(b0 > 0)) return std::numeric_limits<double>::infinity();
  double s = -std::log(b0);
  for (const Sphere& o : w.obstacles) {
    const double b = (q - o.centre).squaredNorm() - o.radius * o.radius;
    if (!(b > 0)) return std::numeric_limits<double>::infinity();
    s -= std::log(b);
  }
  return k * std::log((q - goal).squaredNorm()) + s;
}

// Grid points strictly below all 8 neighbours (all in free space), farther than 0.2 m from the
// goal.
std::vector<Vec2> gridMinima(const SphereWorld& w, const Vec2& goal, double k, double h) {
  std::vector<Vec2> out;
  const double R = w.boundary.radius;
  for (double y = -R; y <= R; y += h)
    for (double x = -R; x <= R; x += h) {
      const Vec2 q = w.boundary.centre + Vec2(x, y);
      const double p = psiDirect(w, goal, k, q);
      if (!std::isfinite(p) || (q - goal).norm() < 0.2) continue;
      bool m = true;
      for (int dy = -1; dy <= 1 && m; ++dy)
        for (int dx = -1; dx <= 1 && m; ++dx)
          if (dx || dy) m = p < psiDirect(w, goal, k, q + Vec2(dx * h, dy * h));
      if (m) out.push_back(q);
    }
  return out;
}

// The grid minima refined by Newton's method on psi (central differences of the own formula)
// to critical points; kept when the Hessian there is positive definite (a minimum, not a saddle
// the grid happened to straddle). Duplicates within 1e-3 m merged.
std::vector<Vec2> refinedMinima(const SphereWorld& w, const Vec2& goal, double k, double h) {
  auto f = [&](const Vec2& q) { return psiDirect(w, goal, k, q); };
  const double e = 1e-4;
  auto grad = [&](const Vec2& q) {
    return Vec2((f(q + Vec2(e, 0)) - f(q - Vec2(e, 0))) / (2 * e),
                (f(q + Vec2(0, e)) - f(q - Vec2(0, e))) / (2 * e));
  };
  auto hess = [&](const Vec2& q) {
    Mat2 H;
    H(0, 0) = (f(q + Vec2(e, 0)) - 2 * f(q) + f(q - Vec2(e, 0))) / (e * e);
    H(1, 1) = (f(q + Vec2(0, e)) - 2 * f(q) + f(q - Vec2(0, e))) / (e * e);
    H(0, 1) = H(1, 0) =
        (f(q + Vec2(e, e)) - f(q + Vec2(e, -e)) - f(q + Vec2(-e, e)) + f(q + Vec2(-e, -e))) /
        (4 * e * e);
    return H;
  };
  std::vector<Vec2> out;
  for (Vec2 q : gridMinima(w, goal, k, h)) {
    for (int it = 0; it < 30 && w.isFree(q); ++it) {
      const Mat2 H = hess(q);
      if (std::abs(H.determinant()) < 1e-300) break;
      const Vec2 dq = H.inverse() * grad(q);
      q -= dq;
      if (dq.norm() < 1e-10) break;
    }
    if (!w.isFree(q) || grad(q).norm() > 1e-5) continue;
    const Mat2 H = hess(q);
    if (!(H(0, 0) > 0 && H.determinant() > 0)) continue;
    bool dup = false;
    for (const Vec2& m : out) dup = dup || (m - q).norm() < 1e-3;
    if (!dup) out.push_back(q);
  }
  return out;
}

// One obstacle off-centre, the goal close to the boundary behind it: k = 1 has a spurious
// minimum in the obstacle's shadow on the far side of the world, k = 2 none.
SphereWorld constructedWorld() {
  SphereWorld w;
  w.boundary = Sphere{Vec2(0, 0), 10.0};
  w.obstacles = {Sphere{Vec2(3, 0), 2.0}};
  return w;
}
const Vec2 kConstructedGoal(8, 0);

}  // namespace

TEST(NavigationFunction, ValueMatchesDefinitionAndGradientMatchesDifferences) {
  RandomSphereWorldOptions ro;
  ro.seed = 5;
  const SphereWorld w = randomSphereWorld(ro);
  const Vec2 goal(0.3, -0.2);
  ASSERT_TRUE(w.isFree(goal));
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-9.5, 9.5);
  int checked = 0;
  for (double k : {1.0, 2.0, 3.0, 5.0}) {
    const NavigationFunction nf(w, goal, k);
    for (int i = 0; i < 200; ++i) {
      const Vec2 q(u(rng), u(rng));
      if (!w.isFree(q) || (q - goal).norm() < 0.5) {
        if (!w.isFree(q)) {
          EXPECT_EQ(nf.value(q), 1.0);
        }
        continue;
      }
      const double v = phiDirect(w, goal, k, q);
      EXPECT_NEAR(nf.value(q), v, 1e-12 + 1e-10 * v);
      EXPECT_GE(nf.value(q), 0.0);
      EXPECT_LE(nf.value(q), 1.0);
      const double h = 1e-6;
      const Vec2 gd(
          (phiDirect(w, goal, k, q + Vec2(h, 0)) - phiDirect(w, goal, k, q - Vec2(h, 0))) / (2 * h),
          (phiDirect(w, goal, k, q + Vec2(0, h)) - phiDirect(w, goal, k, q - Vec2(0, h))) /
              (2 * h));
      const Vec2 g = nf.gradient(q);
      EXPECT_LT((g - gd).norm(), 1e-6 * (1.0 + gd.norm())) << "k " << k << " at " << q.transpose();
      // psi and its gradient: same critical points, same direction
      Vec2 gp;
      EXPECT_NEAR(nf.psi(q, &gp), psiDirect(w, goal, k, q), 1e-9);
      if (g.norm() > 1e-12) {
        EXPECT_GT(g.normalized().dot(gp.normalized()), 1.0 - 1e-9);
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 300);
  EXPECT_EQ(NavigationFunction(w, goal, 2).value(goal), 0.0);
}

TEST(NavigationFunction, SearchedKReachesTheGoalFromEverySampledStart) {
  RandomSphereWorldOptions ro;
  ro.seed = 3;
  const SphereWorld w = randomSphereWorld(ro);
  const Vec2 goal(0, 0);
  ASSERT_TRUE(w.isFree(goal));
  KSearchOptions ko;
  ko.starts = 100;
  const KSearchResult ks = searchK(w, goal, ko);
  ASSERT_TRUE(ks.found) << ks.summary();
  EXPECT_GT(ks.k, 1) << "this world needs k > 1 (k = 1 leaves minima)";
  EXPECT_LT(ks.trials.front().reached, ks.trials.front().tried);
  // 100 other starts, drawn with another seed, at the chosen k: every descent reaches the goal,
  // every path point is in free space and psi decreases along the path.
  const NavigationFunction nf(w, goal, ks.k);
  const std::vector<Vec2> starts = sampleFreeStarts(w, goal, 100, 777);
  ASSERT_EQ(starts.size(), 100u);
  for (const Vec2& s : starts) {
    const NavDescentResult d = descend(nf, s, ko.descent);
    ASSERT_TRUE(d.reached()) << "from " << s.transpose() << ": " << d.summary();
    for (std::size_t i = 1; i < d.path.size(); ++i) {
      ASSERT_TRUE(w.isFree(d.path[i]));
      ASSERT_LT(psiDirect(w, goal, ks.k, d.path[i]), psiDirect(w, goal, ks.k, d.path[i - 1]));
    }
  }
  // Independent check of the chosen k: no minimum but the goal's (grid scan + Newton).
  EXPECT_TRUE(refinedMinima(w, goal, ks.k, 0.05).empty());
}

TEST(NavigationFunction, TooSmallKLeavesASpuriousMinimumFoundByAnIndependentScan) {
  const SphereWorld w = constructedWorld();
  const Vec2 goal = kConstructedGoal;
  // The scan (own formula, refined by Newton) finds a true minimum of phi_1 away from the goal ...
  const std::vector<Vec2> minima = refinedMinima(w, goal, 1.0, 0.05);
  ASSERT_FALSE(minima.empty());
  const NavigationFunction nf1(w, goal, 1.0);
  NavDescentOptions o;
  for (const Vec2& m : minima) {
    EXPECT_LT(m.x(), 0.0) << "expected in the obstacle's shadow, at " << m.transpose();
    EXPECT_LT(nf1.gradient(m).norm(), 1e-6);
    // ... and descent started beside it gets stuck there, not at the goal.
    const NavDescentResult d = descend(nf1, m + Vec2(0.1, 0.07), o);
    EXPECT_EQ(d.status, NavDescentStatus::kStuck) << d.summary();
    EXPECT_LT((d.path.back() - m).norm(), 0.05) << d.summary();
  }
  // The k search rejects k = 1 (some of 100 sampled descents fail) and settles on k = 2, where
  // the scan finds no spurious minimum.
  KSearchOptions ko;
  const KSearchResult ks = searchK(w, goal, ko);
  ASSERT_TRUE(ks.found);
  EXPECT_EQ(ks.k, 2);
  EXPECT_LT(ks.trials[0].reached, ks.trials[0].tried);
  EXPECT_FALSE(ks.trials[0].stuck_at.empty());
  for (const Vec2& s : ks.trials[0].stuck_at) {
    double best = std::numeric_limits<double>::infinity();
    for (const Vec2& m : minima) best = std::min(best, (s - m).norm());
    EXPECT_LT(best, 0.1) << "a failed descent ended at " << s.transpose()
                         << ", not at a scanned minimum";
  }
  EXPECT_TRUE(refinedMinima(w, goal, 2.0, 0.05).empty());
}

TEST(NavigationFunction, OptionsAndWorldsAreValidated) {
  SphereWorld w = constructedWorld();
  w.obstacles.push_back(Sphere{Vec2(4, 0), 1.0});  // overlaps obstacle 0
  EXPECT_THROW(w.validate(), std::invalid_argument);
  w = constructedWorld();
  w.obstacles.push_back(Sphere{Vec2(9.5, 0), 1.0});  // crosses the boundary
  EXPECT_THROW(w.validate(), std::invalid_argument);
  EXPECT_THROW(NavigationFunction(constructedWorld(), Vec2(3, 0), 2),
               std::invalid_argument);  // goal in obstacle
  EXPECT_THROW(NavigationFunction(constructedWorld(), Vec2(8, 0), 0.5), std::invalid_argument);
  NavDescentOptions o;
  o.step = 0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  const NavDescentResult d = descend(NavigationFunction(constructedWorld(), kConstructedGoal, 2),
                                     Vec2(3, 0), NavDescentOptions());
  EXPECT_EQ(d.status, NavDescentStatus::kInvalidStart);
}

TEST(SphereWorldIo, ParsesTheDocumentedFormatAndNamesBadKeys) {
  const SphereWorldFile f = parseSphereWorld(
      "boundary: {centre: [0, 0], radius: 10}\n"
      "obstacles:\n"
      "  - {centre: [3, 1], radius: 1.5}\n"
      "  - {centre: [-4, 2], radius: 1}\n"
      "start: [-8, 0]\n"
      "goal: [7, 0]\n",
      "w.yaml");
  EXPECT_EQ(f.world.boundary.radius, 10.0);
  ASSERT_EQ(f.world.obstacles.size(), 2u);
  EXPECT_EQ(f.world.obstacles[1].centre, Vec2(-4, 2));
  ASSERT_TRUE(f.start && f.goal);
  EXPECT_EQ(*f.goal, Vec2(7, 0));
  auto message = [](const std::string& text) {
    try {
      parseSphereWorld(text, "w.yaml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("boundary: {centre: [0, 0], radius: x}\n").find("boundary.radius"),
            std::string::npos);
  EXPECT_NE(
      message("boundary: {centre: [0, 0], radius: 5}\nobstacles: [{centre: [1, 0], radius: 9}]\n")
          .find("not strictly inside"),
      std::string::npos);
  EXPECT_NE(message("boundary: {centre: [0, 0], radius: 5}\nwalls: []\n").find("walls"),
            std::string::npos);
  EXPECT_NE(message("obstacles: []\n").find("boundary"), std::string::npos);
  EXPECT_NE(message("boundary: {centre: [0, 0], radius: 5}\ngoal: [1]\n").find("goal"),
            std::string::npos);
  EXPECT_NE(
      message(
          "boundary: {centre: [0, 0], radius: 5}\nobstacles: [{centre: [1, 0], radius: 1, r: 2}]\n")
          .find("obstacles[0].r"),
      std::string::npos);
}

TEST(NavigationFunction, CriticalPointsObeyTheMorseCountAndTheSearchedKLeavesSaddlesOnly) {
  // Morse theory on the disc with M holes: minima - saddles + maxima = 1 - M (Euler
  // characteristic), the goal counted as a minimum; a navigation function has M saddles.
  RandomSphereWorldOptions ro;
  ro.seed = 3;
  const SphereWorld w = randomSphereWorld(ro);
  const int M = static_cast<int>(w.obstacles.size());
  const Vec2 goal(0, 0);
  const KSearchResult ks = searchK(w, goal, KSearchOptions());
  ASSERT_TRUE(ks.found) << ks.summary();
  for (const KTrial& t : ks.trials) {
    ASSERT_TRUE(t.checked);
    EXPECT_EQ(t.critical.eulerSum(), 1 - M) << "k " << t.k;
    EXPECT_TRUE(t.critical.degenerate.empty());
    // the independent scan agrees on the spurious minima
    const std::vector<Vec2> own = refinedMinima(w, goal, t.k, 0.05);
    EXPECT_EQ(own.size(), t.critical.minima.size()) << "k " << t.k;
    for (const Vec2& m : t.critical.minima) {
      double best = std::numeric_limits<double>::infinity();
      for (const Vec2& q : own) best = std::min(best, (q - m).norm());
      EXPECT_LT(best, 1e-3);
    }
  }
  const KTrial& last = ks.trials.back();
  EXPECT_TRUE(last.critical.minima.empty());
  EXPECT_EQ(static_cast<int>(last.critical.saddles.size()), M);
  EXPECT_FALSE(ks.trials.front().critical.minima.empty());  // k = 1 is not enough here

  // The shadow world at k = 1: one spurious minimum (the test's own scan finds it too) and two
  // saddles; at k = 2 one saddle and no minimum.
  const SphereWorld sw = constructedWorld();
  const CriticalPoints c1 = findCriticalPoints(NavigationFunction(sw, kConstructedGoal, 1), 0.05);
  ASSERT_EQ(c1.minima.size(), 1u);
  EXPECT_EQ(c1.saddles.size(), 2u);
  const std::vector<Vec2> own1 = refinedMinima(sw, kConstructedGoal, 1.0, 0.05);
  ASSERT_EQ(own1.size(), 1u);
  EXPECT_LT((own1[0] - c1.minima[0]).norm(), 1e-3);
  const CriticalPoints c2 = findCriticalPoints(NavigationFunction(sw, kConstructedGoal, 2), 0.05);
  EXPECT_TRUE(c2.minima.empty());
  EXPECT_EQ(c2.saddles.size(), 1u);
  EXPECT_EQ(c2.eulerSum(), 0);
}
