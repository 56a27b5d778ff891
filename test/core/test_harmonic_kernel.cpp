// SolverOptions::kernel = Kernel::kQuadtree (seed 000's Eq. 3 on quadtree leaves, on the solver
// path): against the uniform 5-point solver as the oracle. With 1x1 leaves the leaf problem is
// the 5-point stencil, so the fields agree to the solver tolerance; with leaves up to 32 cells
// the fields agree within a stated tolerance on log u; the converged leaf field carries the
// descent certificate and the follower reaches the goal from every cell; options are checked;
// warm starts after a map change and the uniform-guess scale reach the same field as a cold solve.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "harmonic_nav/core/harmonic/descent.hpp"
#include "harmonic_nav/core/harmonic/solver.hpp"
#include "harmonic_test_maps.hpp"

using namespace harmonic_nav;
using namespace harmonic_nav::harmonic;

namespace {

using harmonic_nav_test::office;

SolverOptions quadtree(int max_level = 5) {
  SolverOptions o;
  o.kernel = Kernel::kQuadtree;
  o.quadtree_max_level = max_level;
  o.max_iterations = 300;
  return o;
}

template <class F>
std::string thrown(F f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(HarmonicKernel, OptionsAreValidated) {
  EXPECT_EQ(SolverOptions{}.kernel, Kernel::kUniform);
  EXPECT_EQ(kernelFromString("quadtree"), Kernel::kQuadtree);
  EXPECT_EQ(kernelFromString("uniform"), Kernel::kUniform);
  EXPECT_NE(thrown([] { kernelFromString("octree"); }).find("octree"), std::string::npos);
  SolverOptions o = quadtree();
  EXPECT_NO_THROW(o.validate());
  o.representation = Representation::kLog;
  EXPECT_NE(thrown([&] { o.validate(); }).find("kernel quadtree"), std::string::npos);
  o = quadtree();
  o.boundary = Boundary::kNeumann;
  EXPECT_NE(thrown([&] { o.validate(); }).find("boundary"), std::string::npos);
  o = quadtree();
  o.method = Method::kAdi;
  EXPECT_NE(thrown([&] { o.validate(); }).find("adi"), std::string::npos);
  o = quadtree(13);
  EXPECT_NE(thrown([&] { o.validate(); }).find("quadtree_max_level"), std::string::npos);
  o = quadtree();
  o.quadtree_margin = -1.0;
  EXPECT_NE(thrown([&] { o.validate(); }).find("quadtree_margin"), std::string::npos);
  // the solver refuses a warm start by field with the quadtree kernel
  const Grid<std::uint8_t> g = office();
  HarmonicSolver s(g, Cell{20, 20}, quadtree());
  EXPECT_NE(thrown([&] { s.setLogField(s.logField()); }).find("quadtree"), std::string::npos);
}

TEST(HarmonicKernel, UnitLeavesGiveTheUniformField) {
  const Grid<std::uint8_t> g = harmonic_nav_test::randomMap(48, 40, 0.2, 7);
  const Cell goal = widestFreeCell(g);
  for (const Method m : {Method::kMultigrid, Method::kGaussSeidel}) {
    SolverOptions q = quadtree(0);
    q.method = m;
    q.max_iterations = m == Method::kMultigrid ? 300 : 200000;
    q.residual_tolerance = 1e-10;
    HarmonicSolver sq(g, goal, q);
    const SolveResult rq = sq.solve();
    ASSERT_TRUE(rq.converged()) << rq.summary();
    EXPECT_EQ(sq.leaves(), sq.unknowns());
    SolverOptions u;
    u.residual_tolerance = 1e-10;
    HarmonicSolver su(g, goal, u);
    ASSERT_TRUE(su.solve().converged());
    const Grid<double> a = sq.logField(), b = su.logField();
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(std::isfinite(a[i]), std::isfinite(b[i])) << i;
      if (std::isfinite(a[i])) {
        ASSERT_NEAR(a[i], b[i], 1e-6 * (1.0 + std::abs(b[i]))) << i;
      }
    }
  }
}

// The leaf field against the uniform field on the office: >= 3.5x fewer unknowns (measured
// 3.9); log u within 50% (relative to the uniform log u, plus 0.1 absolute) on every connected
// cell: Eq. 3 is another discretisation, whose level near the goal differs most; paths from the
// far rooms within 5%; certified, and the follower reaches the goal from every cell.
TEST(HarmonicKernel, LeafFieldAgreesWithTheUniformFieldAndDescends) {
  const Grid<std::uint8_t> g = office();
  const Cell goal{20, 20};
  HarmonicSolver sq(g, goal, quadtree());
  const SolveResult rq = sq.solve();
  ASSERT_TRUE(rq.converged()) << rq.summary();
  EXPECT_TRUE(rq.descent_certified);
  EXPECT_GE(static_cast<double>(sq.unknowns()) / static_cast<double>(sq.leaves()), 3.5)
      << sq.leaves() << " leaves for " << sq.unknowns() << " cells";
  HarmonicSolver su(g, goal, SolverOptions{});
  ASSERT_TRUE(su.solve().converged());
  const Grid<double> a = sq.logField(), b = su.logField();
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(std::isfinite(a[i]), std::isfinite(b[i])) << i;
    if (!std::isfinite(a[i])) continue;
    worst = std::max(worst, std::abs(a[i] - b[i]) / (0.1 + std::abs(b[i])));
  }
  EXPECT_LE(worst, 0.5);  // measured 0.42, a few cells from the goal (the far field is closer)
  // the follower's paths from the far rooms: within 5% of the uniform field's
  for (const Point2 p : {Point2{120.5, 90.5}, Point2{120.5, 5.5}, Point2{5.5, 90.5}}) {
    const DescentResult dq = followGradient(a, goal, p, {}), du = followGradient(b, goal, p, {});
    ASSERT_TRUE(dq.reached() && du.reached()) << dq.summary() << " / " << du.summary();
    const double lq = pathMetrics(dq.points, 1.0).length_m,
                 lu = pathMetrics(du.points, 1.0).length_m;
    EXPECT_NEAR(lq / lu, 1.0, 0.05) << p.x << "," << p.y << ": " << lq << " against " << lu;
  }
  ValidDescentOptions vo;
  const ValidDescentResult vd = validDescent(a, g, goal, vo);
  EXPECT_EQ(vd.fraction(), 1.0);
  EXPECT_EQ(vd.discreteFraction(), 1.0);
}

// updateMap rebuilds the leaves and starts the new leaf problem from the old field (a leaf of
// the old tree its old value, others the old cell field's mean): with no change it is converged
// at once; after a one-cell change converged and certified, the field a cold solve's on the
// changed map (to the solver tolerance), in no more cycles than the cold solve.
TEST(HarmonicKernel, WarmStartAfterAMapChangeRebuildsTheLeaves) {
  const Grid<std::uint8_t> g = office();
  const Cell goal{20, 20};
  {  // no change: the rebuilt leaves start at the converged field (measured 1 cycle, cold 14)
    SolverOptions o = quadtree();
    o.residual_tolerance = 1e-9;
    HarmonicSolver s(g, goal, o);
    ASSERT_TRUE(s.solve().converged());
    s.updateMap({});
    const SolveResult r = s.solve();
    ASSERT_TRUE(r.converged()) << r.summary();
    EXPECT_LE(r.iterations, 2);
  }
  for (const Cell c : {Cell{64, 30}, Cell{100, 70}}) {
    SolverOptions o = quadtree();
    o.residual_tolerance = 1e-9;
    HarmonicSolver s(g, goal, o);
    ASSERT_TRUE(s.solve().converged());
    const std::size_t before = s.unknowns();
    s.updateMap({{c, true}});
    const SolveResult r = s.solve();
    ASSERT_TRUE(r.converged()) << r.summary();
    EXPECT_EQ(s.unknowns(), before - 1);
    EXPECT_FALSE(std::isfinite(s.logField()(c.x, c.y)));
    EXPECT_TRUE(r.descent_certified);
    Grid<std::uint8_t> changed = g;
    changed(c.x, c.y) = 1;
    HarmonicSolver cold(changed, goal, o);
    const SolveResult rc = cold.solve();
    ASSERT_TRUE(rc.converged()) << rc.summary();
    EXPECT_EQ(cold.leaves(), s.leaves());
    const Grid<double> a = s.logField(), b = cold.logField();
    double worst = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(std::isfinite(a[i]), std::isfinite(b[i])) << i;
      if (std::isfinite(a[i])) worst = std::max(worst, std::abs(a[i] - b[i]));
    }
    std::printf("change at %d,%d: warm %d cycles, cold %d, largest |log u difference| %.2e\n", c.x,
                c.y, r.iterations, rc.iterations, worst);
    EXPECT_LE(worst, 1e-6);
    // measured 14 / 14 and 13 / 14: the cells around the change are re-split into new leaves
    // and the relative residual there starts at O(1), from which the cycles take as long as
    // from the cold start's; the warm start is no slower
    EXPECT_LE(r.iterations, rc.iterations);
  }
}

// quadtree_uniform_scale starts the same leaf problem from another scale (the uniform guess's
// mean over each leaf): the same leaves, converged and certified, the same field to the
// solver tolerance.
TEST(HarmonicKernel, UniformScaleConvergesToTheSameLeafField) {
  const Grid<std::uint8_t> g = office();
  const Cell goal{20, 20};
  SolverOptions o = quadtree();
  o.residual_tolerance = 1e-9;
  HarmonicSolver sd(g, goal, o);
  const SolveResult rd = sd.solve();
  o.quadtree_uniform_scale = true;
  HarmonicSolver su(g, goal, o);
  const SolveResult ru = su.solve();
  ASSERT_TRUE(rd.converged() && ru.converged()) << rd.summary() << " / " << ru.summary();
  EXPECT_TRUE(ru.descent_certified);
  EXPECT_EQ(su.leaves(), sd.leaves());
  const Grid<double> a = su.logField(), b = sd.logField();
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(std::isfinite(a[i]), std::isfinite(b[i])) << i;
    if (std::isfinite(a[i])) worst = std::max(worst, std::abs(a[i] - b[i]));
  }
  std::printf("default scale %d cycles, uniform scale %d, largest |log u difference| %.2e\n",
              rd.iterations, ru.iterations, worst);
  EXPECT_LE(worst, 1e-6);
}
