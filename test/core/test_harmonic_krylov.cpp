// Krylov-accelerated multigrid (SolverOptions::mg_krylov: FGMRES(m) right-preconditioned by one
// cycle, docs/harmonic.md "Multigrid convergence: what was tried"). Oracles: the relative
// residual recomputed here from logField() alone (the 5-point mean of u in log-differences, not
// the solver's w-space residual), the field of log-storage SOR (log-sum-exp sweeps) converged
// further, and the plain cycle's count on the same problem; plus the valid-descent fraction,
// anytime resumability, warm starts and option validation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "harmonic_nav/core/harmonic/descent.hpp"
#include "harmonic_nav/core/harmonic/solver.hpp"
#include "harmonic_test_maps.hpp"

using namespace harmonic_nav;
using namespace harmonic_nav::harmonic;

namespace {

using harmonic_nav_test::maxLogDiff;
using harmonic_nav_test::randomMap;
using harmonic_nav_test::rosCSpace;

// The largest relative residual |mean(u_n) / u_i - 1| (Dirichlet: the mean of the four
// neighbours, blocked cells and the border 0) over the finite cells of log u except the goal,
// from log u alone: u_n / u_i = exp(log u_n - log u_i).
double independentResidual(const Grid<double>& lu, Cell goal) {
  double res = 0.0;
  for (int y = 0; y < lu.height(); ++y)
    for (int x = 0; x < lu.width(); ++x) {
      if ((x == goal.x && y == goal.y) || lu(x, y) == kNegInf) continue;
      double s = 0.0;
      const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
      for (int k = 0; k < 4; ++k) {
        const int nx = x + dx[k], ny = y + dy[k];
        if (nx < 0 || ny < 0 || nx >= lu.width() || ny >= lu.height() || lu(nx, ny) == kNegInf)
          continue;
        s += std::exp(lu(nx, ny) - lu(x, y));
      }
      res = std::max(res, std::abs(0.25 * s - 1.0));
    }
  return res;
}

SolverOptions krylovOptions(double tol, int m = 8) {
  SolverOptions o;
  o.method = Method::kMultigrid;
  o.representation = Representation::kScaled;
  o.residual_tolerance = tol;
  o.mg_krylov = m;
  o.max_iterations = 300;
  return o;
}

SolverOptions logSor(double tol) {
  return harmonic_nav_test::residualOptions(Method::kSor, Representation::kLog, tol);
}

}  // namespace

// Real maps: the Krylov-accelerated cycle stops by the sound rule with the residual recomputed
// independently below the tolerance, in fewer cycles than the plain cycle, on the field
// log-storage SOR converges to; valid descent 1.0 (exhaustive).
TEST(HarmonicKrylov, RealMapsConvergeInFewerCyclesToTheSorField) {
  for (const char* yaml : {"lse_arena/lse_arena.yaml", "turtlebot3_world/map.yaml"}) {
    const Grid<std::uint8_t> cls = rosCSpace(yaml);
    const Cell goal = widestFreeCell(cls);
    HarmonicSolver k(cls, goal, krylovOptions(1e-9));
    const SolveResult rk = k.solve();
    ASSERT_TRUE(rk.converged()) << yaml << " " << rk.summary();
    EXPECT_TRUE(rk.descent_certified);
    const Grid<double> lu = k.logField();
    EXPECT_LE(independentResidual(lu, goal), 1e-9 * (1.0 + 1e-3)) << yaml;
    SolverOptions plain = krylovOptions(1e-9, 0);
    HarmonicSolver p(cls, goal, plain);
    const SolveResult rp = p.solve();
    ASSERT_TRUE(rp.converged()) << yaml;
    EXPECT_LT(rk.iterations, rp.iterations)
        << yaml << ": Krylov " << rk.iterations << " plain " << rp.iterations;
    HarmonicSolver oracle(cls, goal, logSor(1e-11));
    ASSERT_TRUE(oracle.solve().converged()) << yaml;
    EXPECT_LT(maxLogDiff(lu, oracle.logField()), 1e-6) << yaml;
    const ValidDescentResult vd = validDescent(lu, cls, goal);
    EXPECT_EQ(vd.fraction(), 1.0) << yaml << " " << vd.summary();
    EXPECT_EQ(vd.discreteFraction(), 1.0) << yaml << " " << vd.summary();
    std::printf("  %s: Krylov %d cycles, plain %d\n", yaml, rk.iterations, rp.iterations);
  }
}

// Random maps (several restarts of GMRES, rebases): the same field as log-storage SOR.
TEST(HarmonicKrylov, RandomMapsEqualLogStorage) {
  for (std::uint32_t seed : {1u, 2u, 5u}) {
    Grid<std::uint8_t> g = randomMap(90, 70, 0.22, seed);
    const Cell goal{45, 35};
    g[goal] = 0;
    HarmonicSolver oracle(g, goal, logSor(1e-11));
    ASSERT_TRUE(oracle.solve().converged());
    for (int m : {2, 8}) {
      HarmonicSolver k(g, goal, krylovOptions(1e-9, m));
      const SolveResult r = k.solve();
      ASSERT_TRUE(r.converged()) << "seed " << seed << " m " << m << " " << r.summary();
      EXPECT_LT(maxLogDiff(k.logField(), oracle.logField()), 1e-6) << "seed " << seed << " m " << m;
      EXPECT_LE(independentResidual(k.logField(), goal), 1e-9 * (1.0 + 1e-3)) << "seed " << seed;
    }
  }
}

// Anytime: the GMRES state carries over between solve() calls, so two half budgets give the
// field one budget gives, bit for bit (GMRES is active after the first few cycles here).
TEST(HarmonicKrylov, AnytimeBudgetsAreResumable) {
  Grid<std::uint8_t> g = randomMap(60, 50, 0.2, 3);
  const Cell goal{30, 25};
  g[goal] = 0;
  SolverOptions o = krylovOptions(1e-14, 5);
  HarmonicSolver a(g, goal, o), b(g, goal, o);
  Budget full, half;
  full.iterations = 12;
  half.iterations = 6;
  const SolveResult ra = a.solve(full);
  b.solve(half);
  b.solve(half);
  EXPECT_LT(ra.residual, 1e-6) << "GMRES should have taken over: " << ra.summary();
  const Grid<double> fa = a.logField(), fb = b.logField();
  for (std::size_t i = 0; i < fa.size(); ++i) ASSERT_EQ(fa[i], fb[i]) << "cell " << i;
}

// Warm start after a map change: plain cycles first, then GMRES again, to the changed map's field.
TEST(HarmonicKrylov, WarmStartAfterMapChange) {
  Grid<std::uint8_t> g = randomMap(90, 80, 0.18, 11);
  const Cell goal{45, 40};
  g[goal] = 0;
  HarmonicSolver s(g, goal, krylovOptions(1e-9));
  ASSERT_TRUE(s.solve().converged());
  Grid<std::uint8_t> g2;
  const std::vector<CellChange> ch = harmonic_nav_test::blockAndClear(g, s, false, g2);
  ASSERT_EQ(ch.size(), 1u);
  s.updateMap(ch);
  const SolveResult warm = s.solve();
  ASSERT_TRUE(warm.converged()) << warm.summary();
  HarmonicSolver oracle(g2, goal, logSor(1e-11));
  ASSERT_TRUE(oracle.solve().converged());
  EXPECT_LT(maxLogDiff(s.logField(), oracle.logField()), 1e-6);
}

// intel_lab (140k unknowns): converged by the sound rule in fewer cycles than the plain W-cycle,
// valid descent 1.0 on a sample. (Willow: 18 against 23 cycles, docs/harmonic.md; its plain
// solve is tested in test_harmonic_scaled.)
TEST(HarmonicKrylov, IntelLabConvergesInFewerCycles) {
  const Grid<std::uint8_t> cls = rosCSpace("intel_lab/intel.yaml");
  const Cell goal = widestFreeCell(cls);
  SolverOptions o = krylovOptions(1e-6);
  o.max_iterations = 150;
  HarmonicSolver s(cls, goal, o);
  const SolveResult r = s.solve();
  ASSERT_TRUE(r.converged()) << r.summary();
  EXPECT_TRUE(r.descent_certified);
  HarmonicSolver p(cls, goal, krylovOptions(1e-6, 0));
  const SolveResult rp = p.solve();
  ASSERT_TRUE(rp.converged()) << rp.summary();
  EXPECT_LT(r.iterations, rp.iterations) << r.summary() << " / plain " << rp.summary();
  ValidDescentOptions vo;
  vo.samples = 2000;
  vo.threads = 2;
  const ValidDescentResult vd = validDescent(s.logField(), cls, goal, vo);
  EXPECT_EQ(vd.fraction(), 1.0) << vd.summary();
  std::printf("  Krylov %d cycles, plain %d\n", r.iterations, rp.iterations);
}

TEST(HarmonicKrylov, OptionIsValidated) {
  Grid<std::uint8_t> g(12, 3, 1.0, 1);
  for (int x = 1; x <= 10; ++x) g(x, 1) = 0;
  for (int bad : {-1, 51}) {
    SolverOptions o = krylovOptions(1e-6, bad);
    try {
      HarmonicSolver s(g, Cell{1, 1}, o);
      FAIL() << "mg_krylov " << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("mg_krylov"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(SolverOptions{}.mg_krylov, 0);  // the default: plain cycles
}
