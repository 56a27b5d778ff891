// The scaled representation (u = exp(-D) w, Representation::kScaled) and the aggregation
// multigrid on it (Method::kMultigrid): the same fields as log storage (the independent oracle:
// log-sum-exp sweeps, and the closed-form strip solution) on analytic problems, random maps and
// real maps; warm start; anytime resumability; the valid-descent fraction 1.0 on Willow with a
// converged field; options validation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "harmonic_test_maps.hpp"
#include "harmonic_nav/core/cspace.hpp"
#include "harmonic_nav/core/harmonic/descent.hpp"
#include "harmonic_nav/core/harmonic/solver.hpp"
#include "harmonic_nav/core/map_io.hpp"

using namespace harmonic_nav;
using namespace harmonic_nav::harmonic;

namespace {

using harmonic_nav_test::corridor;
using harmonic_nav_test::logSinh;
using harmonic_nav_test::maxLogDiff;
using harmonic_nav_test::randomMap;
using harmonic_nav_test::residualOptions;

using harmonic_nav_test::rosCSpace;

// The oracle: SOR in log storage (log-sum-exp sweeps), the pre-scaled default.
SolverOptions logOptions(double tol) {
  return residualOptions(Method::kSor, Representation::kLog, tol);
}

SolverOptions scaledOptions(Method m, double tol) {
  return residualOptions(m, Representation::kScaled, tol);
}

}  // namespace

// The exact strip solution down to u ~ e^-920 (below double's range): the scaled storage carries
// it like log storage does, by line solves from cold and by multigrid from the guess.
TEST(HarmonicScaled, StripMatchesExactSolutionBelowDoubleRange) {
  const int n = 700;
  const Grid<std::uint8_t> g = corridor(n);
  const double k = std::acosh(2.0);
  for (Method m : {Method::kAdi, Method::kMultigrid, Method::kGaussSeidel}) {
    SolverOptions o = scaledOptions(m, 1e-12);
    o.initial_guess = m == Method::kAdi ? InitialGuess::kCold : InitialGuess::kDistanceTransform;
    HarmonicSolver s(g, Cell{1, 1}, o);
    const SolveResult r = s.solve();
    ASSERT_TRUE(r.converged()) << toString(m) << " " << r.summary();
    const Grid<double> lu = s.logField();
    double worst = 0.0;
    for (int i = 0; i < n; ++i)
      worst = std::max(worst, std::abs(lu(1 + i, 1) - (logSinh((n - i) * k) - logSinh(n * k))));
    EXPECT_LT(worst, 1e-9) << toString(m);
    EXPECT_LT(lu(n, 1), -900.0);
  }
}

// Annulus with the outer ring as goal region: scaled multigrid gives the log-storage field.
TEST(HarmonicScaled, AnnulusEqualsLogStorage) {
  const harmonic_nav_test::Annulus an(24);
  HarmonicSolver log_s(an.grid, an.ring.front(), logOptions(1e-11), {}, an.ring);
  ASSERT_TRUE(log_s.solve().converged());
  HarmonicSolver mg(an.grid, an.ring.front(), scaledOptions(Method::kMultigrid, 1e-11), {},
                    an.ring);
  const SolveResult r = mg.solve();
  ASSERT_TRUE(r.converged()) << r.summary();
  EXPECT_LT(maxLogDiff(mg.logField(), log_s.logField()), 1e-8);
  // and the analytic solution as closely as the log solve does (the staircase boundary's O(h)
  // error: 0.03 at this resolution, test_harmonic_solver shows it falling with resolution)
  const double e_mg = an.maxError(mg.logField()), e_log = an.maxError(log_s.logField());
  EXPECT_NEAR(e_mg, e_log, 1e-7);
  EXPECT_LT(e_mg, 0.05);
}

// Every method in scaled storage converges to the log-storage field (Dirichlet and Neumann).
TEST(HarmonicScaled, MethodsEqualLogStorageOnRandomMaps) {
  Grid<std::uint8_t> g = randomMap(40, 36, 0.22, 7);
  const Cell goal{20, 18};
  g[goal] = 0;
  for (Boundary bc : {Boundary::kDirichlet, Boundary::kNeumann}) {
    SolverOptions base = logOptions(1e-11);
    base.boundary = bc;
    std::vector<Cell> sinks;
    if (bc == Boundary::kNeumann) sinks.push_back(Cell{3, 3});
    g[Cell{3, 3}] = 0;
    HarmonicSolver ref(g, goal, base, sinks);
    const SolveResult rr = ref.solve();
    ASSERT_TRUE(rr.converged()) << rr.summary();
    const Grid<double> lref = ref.logField();
    struct Case {
      Method m;
      int threads;
    };
    for (const Case& cs :
         {Case{Method::kJacobi, 1}, Case{Method::kGaussSeidel, 1}, Case{Method::kSor, 1},
          Case{Method::kRedBlackSor, 2}, Case{Method::kAdi, 1}, Case{Method::kMultigrid, 1}}) {
      SolverOptions o = scaledOptions(cs.m, 1e-11);
      o.boundary = bc;
      o.threads = cs.threads;
      HarmonicSolver s(g, goal, o, sinks);
      const SolveResult r = s.solve();
      ASSERT_TRUE(r.converged()) << toString(bc) << " " << toString(cs.m) << " " << r.summary();
      // both stop at a relative residual of 1e-11; the Neumann problem amplifies it more (its
      // smallest eigenvalue is set by the one sink cell)
      EXPECT_LT(maxLogDiff(s.logField(), lref), bc == Boundary::kNeumann ? 1e-7 : 1e-8)
          << toString(bc) << " " << toString(cs.m);
    }
  }
}

// A real map (lse_arena after C-space inflation): multigrid in scaled storage converges in a
// few dozen cycles to the field log-storage SOR converges to in hundreds of sweeps; the
// initial guess is certified exactly as in log storage; valid descent 1.0 (exhaustive).
TEST(HarmonicScaled, RealMapEqualsLogStorage) {
  const Grid<std::uint8_t> cls = rosCSpace("lse_arena/lse_arena.yaml");
  const Cell goal = widestFreeCell(cls);
  HarmonicSolver log_s(cls, goal, logOptions(1e-9));
  const SolveResult rl = log_s.solve();
  ASSERT_TRUE(rl.converged()) << rl.summary();
  SolverOptions om = scaledOptions(Method::kMultigrid, 1e-9);
  om.stop_rule = StopRule::kDescent;
  HarmonicSolver mg(cls, goal, om);
  EXPECT_TRUE(mg.evaluate().descent_certified);  // the guess itself, as in log storage
  const SolveResult r = mg.solve();
  ASSERT_TRUE(r.converged()) << r.summary();
  EXPECT_TRUE(r.descent_certified);
  EXPECT_LT(r.iterations, rl.iterations / 5) << "multigrid cycles vs SOR sweeps";
  EXPECT_LT(maxLogDiff(mg.logField(), log_s.logField()), 1e-5);
  const ValidDescentResult vd = validDescent(mg.logField(), cls, goal);
  EXPECT_EQ(vd.fraction(), 1.0) << vd.summary();
  EXPECT_EQ(vd.discreteFraction(), 1.0) << vd.summary();
}

// Warm start: after blocking and clearing cells the previous field re-converges in fewer cycles
// than a fresh multigrid solve, to the field of the changed map.
TEST(HarmonicScaled, WarmStartAfterMapChange) {
  Grid<std::uint8_t> g = randomMap(90, 80, 0.18, 11);
  const Cell goal{45, 40};
  g[goal] = 0;
  for (Method m : {Method::kMultigrid, Method::kSor}) {
    SolverOptions o = scaledOptions(m, 1e-9);
    HarmonicSolver s(g, goal, o);
    ASSERT_TRUE(s.solve().converged());
    Grid<std::uint8_t> g2;
    const std::vector<CellChange> ch = harmonic_nav_test::blockAndClear(g, s, true, g2);
    ASSERT_EQ(ch.size(), 2u);
    s.updateMap(ch);
    const SolveResult warm = s.solve();
    ASSERT_TRUE(warm.converged()) << toString(m) << " " << warm.summary();
    HarmonicSolver fresh(g2, goal, o);
    const SolveResult fr = fresh.solve();
    ASSERT_TRUE(fr.converged());
    EXPECT_LT(warm.iterations, fr.iterations) << toString(m);
    HarmonicSolver oracle(g2, goal, logOptions(1e-10));
    ASSERT_TRUE(oracle.solve().converged());
    EXPECT_LT(maxLogDiff(s.logField(), oracle.logField()), 1e-5) << toString(m);
  }
}

// Anytime: two half budgets give bit-identical fields to one budget (multigrid and SOR).
TEST(HarmonicScaled, AnytimeBudgetsAreResumable) {
  Grid<std::uint8_t> g = randomMap(60, 50, 0.2, 3);
  const Cell goal{30, 25};
  g[goal] = 0;
  for (Method m : {Method::kMultigrid, Method::kSor}) {
    SolverOptions o = scaledOptions(m, 1e-14);
    HarmonicSolver a(g, goal, o), b(g, goal, o);
    Budget full, half;
    full.iterations = 12;
    half.iterations = 6;
    a.solve(full);
    b.solve(half);
    b.solve(half);
    const Grid<double> fa = a.logField(), fb = b.logField();
    for (std::size_t i = 0; i < fa.size(); ++i)
      ASSERT_EQ(fa[i], fb[i]) << toString(m) << " cell " << i;
  }
}

// The full Willow Garage map: multigrid converges (relative residual 1e-6 and the certificate,
// the sound rule) within 150 cycles, and the follower reaches the goal from every sampled cell.
TEST(HarmonicScaled, WillowConvergesWithMultigrid) {
  const Grid<std::uint8_t> cls = rosCSpace("willow_full/willow-full-0.05.yaml");
  const Cell goal = widestFreeCell(cls);
  SolverOptions o;
  o.method = Method::kMultigrid;
  o.representation = Representation::kScaled;
  o.max_iterations = 150;
  HarmonicSolver s(cls, goal, o);
  const SolveResult r = s.solve();
  ASSERT_TRUE(r.converged()) << r.summary();
  EXPECT_LE(r.residual, 1e-6);
  EXPECT_TRUE(r.descent_certified);
  ValidDescentOptions vo;
  vo.samples = 3000;
  vo.threads = 2;
  const ValidDescentResult vd = validDescent(s.logField(), cls, goal, vo);
  EXPECT_EQ(vd.fraction(), 1.0) << vd.summary();
  EXPECT_EQ(vd.discreteFraction(), 1.0) << vd.summary();
  std::printf("  %s\n  %s\n", r.summary().c_str(), vd.summary().c_str());
}

// Local windows of the planner node (crops around the widest cell): the defaults (multigrid,
// scaled) converge by the sound rule in a few dozen cycles. Regression: the 128^2 intel_lab crop
// once settled into a 2-cycle of the limited coarse correction (residual stuck at 2.4e-2) until
// the stagnation guard rebased it.
TEST(HarmonicScaled, LocalWindowsConverge) {
  for (const char* yaml : {"intel_lab/intel.yaml", "willow_full/willow-full-0.05.yaml"}) {
    const Grid<std::uint8_t> cls = rosCSpace(yaml);
    const Cell g = widestFreeCell(cls);
    for (int side : {128, 256}) {
      const int x0 = std::clamp(g.x - side / 2, 0, cls.width() - side);
      const int y0 = std::clamp(g.y - side / 2, 0, cls.height() - side);
      Grid<std::uint8_t> w(side, side, cls.resolution(), 1);
      for (int y = 0; y < side; ++y)
        for (int x = 0; x < side; ++x) w(x, y) = cls(x0 + x, y0 + y);
      SolverOptions o;
      o.max_iterations = 150;
      HarmonicSolver s(w, Cell{g.x - x0, g.y - y0}, o);
      const SolveResult r = s.solve();
      EXPECT_TRUE(r.converged()) << yaml << " " << side << ": " << r.summary();
      EXPECT_LT(r.iterations, 60) << yaml << " " << side;
    }
  }
}

TEST(HarmonicScaled, OptionsAreValidated) {
  const Grid<std::uint8_t> g = corridor(10);
  SolverOptions o;
  o.method = Method::kMultigrid;
  o.representation = Representation::kLog;
  try {
    HarmonicSolver s(g, Cell{1, 1}, o);
    FAIL() << "multigrid with log storage accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("multigrid"), std::string::npos) << e.what();
  }
  o.representation = Representation::kScaled;
  o.mg_correction = 2.5;
  EXPECT_THROW(HarmonicSolver(g, Cell{1, 1}, o), std::invalid_argument);
  o.mg_correction = 1.5;
  o.mg_smoothing = 0;
  EXPECT_THROW(HarmonicSolver(g, Cell{1, 1}, o), std::invalid_argument);
  EXPECT_EQ(representationFromString("scaled"), Representation::kScaled);
  EXPECT_EQ(methodFromString("multigrid"), Method::kMultigrid);
  EXPECT_THROW(representationFromString("scaledx"), std::invalid_argument);
  // the default: scaled storage, kAuto = multigrid there, SOR on the other storages
  const SolverOptions d;
  EXPECT_EQ(d.representation, Representation::kScaled);
  EXPECT_EQ(HarmonicSolver(g, Cell{1, 1}, d).options().method, Method::kMultigrid);
  SolverOptions dl;
  dl.representation = Representation::kLog;
  EXPECT_EQ(HarmonicSolver(g, Cell{1, 1}, dl).options().method, Method::kSor);
}
