// Steering laws: the closed-form eigenvalues against Eigen, the modified Newton direction against
// its definition and limits, path figures on hand-made polylines, and the paper's comparison.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <memory>
#include <random>

#include "harmonic_nav/core/fields/gaussian.hpp"
#include "harmonic_nav/core/steering/modified_newton.hpp"
#include "harmonic_nav/core/steering/rollout.hpp"
#include "harmonic_nav/core/steering/steepest_descent.hpp"

using namespace harmonic_nav;
using namespace harmonic_nav::steering;
using harmonic_nav::fields::FieldSample;
using harmonic_nav::fields::LambdaField;

TEST(Eigenvalues2, ClosedFormMatchesSelfAdjointEigenSolver) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-5, 5), e(-12, 12);
  for (int i = 0; i < 2000; ++i) {
    const double scale = std::pow(10.0, e(rng));
    Mat2 H;
    H << u(rng), u(rng), 0, u(rng);
    H(1, 0) = H(0, 1);
    if (i % 10 == 0) H(0, 1) = H(1, 0) = 0.0;  // diagonal
    if (i % 10 == 1) H(1, 1) = H(0, 0);        // equal diagonal
    H *= scale;
    const Eigen::SelfAdjointEigenSolver<Mat2> es(H);
    const SymmetricEigenvalues2 ev = eigenvalues2(H);
    const double tol = 1e-13 * std::max(1e-300, H.norm());
    EXPECT_NEAR(ev.min, es.eigenvalues()(0), tol) << H;
    EXPECT_NEAR(ev.max, es.eigenvalues()(1), tol) << H;
  }
}

TEST(ModifiedNewton, ShiftMakesEveryEigenvalueAtLeastDelta) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3, 3);
  for (int i = 0; i < 500; ++i) {
    Mat2 H;
    H << u(rng), u(rng), 0, u(rng);
    H(1, 0) = H(0, 1);
    const double delta = 0.05 + std::abs(u(rng));
    const double eps = newtonShift(H, delta);
    EXPECT_GE(eps, 0.0);
    const Eigen::SelfAdjointEigenSolver<Mat2> es(eps * Mat2::Identity() + H);
    EXPECT_GE(es.eigenvalues()(0), delta - 1e-12);
    // eps is the smallest such shift: either zero or it puts lambda_min exactly on delta.
    if (eps > 0) {
      EXPECT_NEAR(es.eigenvalues()(0), delta, 1e-12);
    }
    // B is positive definite, so -B g is a descent direction for every g.
    const Vec2 g(u(rng), u(rng));
    const Vec2 d = modifiedNewtonDirection(g, H, ModifiedNewtonOptions{delta});
    EXPECT_NEAR(d.norm(), 1.0, 1e-12);
    EXPECT_LT(d.dot(g), 0.0);
  }
}

TEST(ModifiedNewton, LimitsAreNewtonAndSteepestDescent) {
  const Mat2 H = (Mat2() << 4.0, 1.0, 1.0, 0.5).finished();  // positive definite, ill-conditioned
  const Vec2 g(1.0, -2.0);
  // Small delta below lambda_min: eps = 0, the pure Newton direction -H^-1 g.
  const Vec2 newton = -(H.inverse() * g).normalized();
  EXPECT_LE((modifiedNewtonDirection(g, H, ModifiedNewtonOptions{1e-6}) - newton).norm(), 1e-12);
  // Huge delta: B ~ I / eps, the steepest-descent direction.
  EXPECT_LE(
      (modifiedNewtonDirection(g, H, ModifiedNewtonOptions{1e9}) - steepestDescentDirection(g))
          .norm(),
      1e-8);
  // Zero gradient: no direction.
  EXPECT_EQ(modifiedNewtonDirection(Vec2::Zero(), H).norm(), 0.0);
  EXPECT_EQ(steepestDescentDirection(Vec2(NAN, 0)).norm(), 0.0);
  try {
    ModifiedNewtonOptions{0.0}.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("delta"), std::string::npos);
  }
}

TEST(PathMetrics, SquareAndZigzagPolylines) {
  // Three quarter turns to the left: 270 degrees of turning, no sign change.
  const std::vector<Vec2> square = {Vec2(0, 0), Vec2(1, 0), Vec2(1, 1), Vec2(0, 1), Vec2(0, 0)};
  const PathMetrics m = measurePath(square);
  EXPECT_EQ(m.steps, 4);
  EXPECT_DOUBLE_EQ(m.length, 4.0);
  EXPECT_NEAR(m.total_turning, 1.5 * kPi, 1e-12);
  EXPECT_EQ(m.zigzag, 0);
  // A saw-tooth of 6 segments alternating +-45 deg: heading rates -90, +90, -90, +90, -90 deg.
  std::vector<Vec2> saw = {Vec2(0, 0)};
  for (int i = 0; i < 6; ++i) saw.push_back(saw.back() + Vec2(1, i % 2 == 0 ? 1 : -1));
  const PathMetrics z = measurePath(saw);
  EXPECT_EQ(z.zigzag, 4);
  EXPECT_NEAR(z.total_turning, 5 * kPi / 2, 1e-12);
  EXPECT_NEAR(z.length, 6 * std::sqrt(2.0), 1e-12);
  // A straight line with rounding noise below the deadband scores no zig-zag.
  std::vector<Vec2> line;
  for (int i = 0; i < 20; ++i) line.emplace_back(i, (i % 2) * 1e-9);
  EXPECT_EQ(measurePath(line).zigzag, 0);
}

TEST(Rollout, NewtonGoesStraightDownAnElongatedBowlWhereSteepestDescentZigzags) {
  // phi = 1/2 (x^2 + 400 y^2): a long narrow valley along x. Analytic oracle: the Newton direction
  // of a quadratic points at the minimum, so the Newton path is the straight segment.
  LambdaField f([](const Vec2& q) { return 0.5 * (q.x() * q.x() + 400 * q.y() * q.y()); },
                [](const Vec2& q) { return Vec2(q.x(), 400 * q.y()); },
                [](const Vec2&) { return Mat2((Mat2() << 1, 0, 0, 400).finished()); });
  RolloutOptions o;
  o.step = 0.05;
  o.goal_tolerance = 0.05;
  o.newton.delta = 0.1;
  o.law = Law::kModifiedNewton;
  const Vec2 start(4.0, 0.6), goal(0, 0);
  const RolloutResult n = rollout(f, start, goal, o);
  o.law = Law::kSteepestDescent;
  const RolloutResult s = rollout(f, start, goal, o);
  ASSERT_EQ(n.status, RolloutStatus::kReached) << n.summary();
  ASSERT_EQ(s.status, RolloutStatus::kReached) << s.summary();
  // Newton: the straight segment, |start| / step steps (rounded up, within one step), no turns.
  EXPECT_NEAR(n.metrics.steps, std::ceil((start.norm() - o.goal_tolerance) / o.step), 1.0);
  EXPECT_LT(n.metrics.total_turning, 1e-6);
  EXPECT_EQ(n.metrics.zigzag, 0);
  // Steepest descent dives into the valley floor and then dithers across it.
  EXPECT_GT(s.metrics.zigzag, 10);
  EXPECT_GT(s.metrics.steps, n.metrics.steps) << n.summary() << " / " << s.summary();
}

TEST(Rollout, PaperSettingNewtonNeedsFarFewerControlIntervals) {
  // Seed 002, Fig. 2: one target and three obstacles on a 9 x 6 field, the same control interval
  // for both laws (geometry assumed; docs/steering.md states it). The paper: 115 vs 335 intervals.
  const Vec2 start(0.5, 0.5), goal(8.0, 4.75);
  fields::SumField f;
  f.add(std::make_shared<fields::GaussianAttractor>(goal, 5.0));
  const Vec2 u = (goal - start).normalized(), nrm(-u.y(), u.x());
  const Vec2 mid = start + 0.45 * (goal - start);
  for (const Vec2& c : {Vec2(mid + 0.6 * nrm), Vec2(mid - 0.6 * nrm),
                        Vec2(start + 0.75 * (goal - start) - 0.6 * nrm)})
    f.add(std::make_shared<fields::GaussianRepulsor>(c, 1.0, 1, 0.4));
  RolloutOptions o;
  o.step = 0.1;
  o.goal_tolerance = 0.15;
  o.max_steps = 3000;
  o.newton.delta = 0.01;
  o.law = Law::kModifiedNewton;
  const RolloutResult n = rollout(f, start, goal, o);
  o.law = Law::kSteepestDescent;
  const RolloutResult s = rollout(f, start, goal, o);
  ASSERT_EQ(n.status, RolloutStatus::kReached) << n.summary();
  ASSERT_EQ(s.status, RolloutStatus::kReached) << s.summary();
  // The property the paper reports: Newton reaches the goal in well under half the intervals,
  // with far less turning and zig-zag.
  EXPECT_LT(2 * n.metrics.steps, s.metrics.steps) << n.summary() << " / " << s.summary();
  EXPECT_LT(3 * n.metrics.total_turning, s.metrics.total_turning);
  EXPECT_LT(3 * n.metrics.zigzag, s.metrics.zigzag);
  // Every step of both laws went downhill in the sense of the directional derivative.
  for (const auto* r : {&n, &s})
    for (std::size_t i = 1; i < r->path.size(); ++i)
      EXPECT_LT((r->path[i] - r->path[i - 1]).dot(f.gradient(r->path[i - 1])), 0.0);
}

TEST(Rollout, StopsOnFlatFieldsBlockedStepsAndBadOptions) {
  LambdaField flat([](const Vec2&) { return 1.0; }, [](const Vec2&) { return Vec2(0, 0); });
  RolloutOptions o;
  EXPECT_EQ(rollout(flat, Vec2(1, 1), Vec2(0, 0), o).status, RolloutStatus::kFlat);
  LambdaField bowl([](const Vec2& q) { return q.squaredNorm(); });
  const RolloutResult b =
      rollout(bowl, Vec2(2, 0), Vec2(0, 0), o, [](const Vec2& q) { return q.x() > 1.0; });
  EXPECT_EQ(b.status, RolloutStatus::kBlocked);
  EXPECT_GT(b.path.back().x(), 1.0);
  o.step = -1;
  try {
    rollout(bowl, Vec2(2, 0), Vec2(0, 0), o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("step"), std::string::npos);
  }
  EXPECT_EQ(parseLaw("newton"), Law::kModifiedNewton);
  EXPECT_THROW(parseLaw("newtn"), std::invalid_argument);
}
