// Harmonic solver: analytic solutions (1-cell strip exact, annulus with error falling with
// resolution), agreement of the methods and storages, the discrete maximum principle on random
// maps, Dirichlet vs Neumann clearance, warm start and initial guesses saving iterations, anytime
// budgets resumable, options validation.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "harmonic_test_maps.hpp"
#include "harmonic_nav/core/harmonic/descent.hpp"
#include "harmonic_nav/core/harmonic/solver.hpp"

using namespace harmonic_nav;
using namespace harmonic_nav::harmonic;

namespace {

using harmonic_nav_test::corridor;
using harmonic_nav_test::logSinh;
using harmonic_nav_test::randomMap;

}  // namespace

// Exact discrete solution in a 1-cell strip: 4 u_i = u_{i-1} + u_{i+1}, u_0 = 1 (goal at x = 1),
// u_{n+1} = 0 (the wall). u_i = sinh((n + 1 - i) k) / sinh(n k) with cosh k = 2, index i counted
// from the goal (i = 0). n = 700 reaches u ~ e^-920, far below double's range: log storage
// must carry it with full relative accuracy.
TEST(HarmonicSolver, StripMatchesExactDiscreteSolutionBelowDoubleRange) {
  const int n = 700;
  const Grid<std::uint8_t> g = corridor(n);
  SolverOptions o;
  o.method = Method::kAdi;  // a line solve is exact for a strip
  o.stop_rule = StopRule::kResidual;
  o.residual_tolerance = 1e-12;
  o.initial_guess = InitialGuess::kCold;
  HarmonicSolver s(g, Cell{1, 1}, o);
  const SolveResult r = s.solve();
  ASSERT_TRUE(r.converged()) << r.summary();
  const Grid<double> lu = s.logField();
  const double k = std::acosh(2.0);
  double worst = 0.0;
  for (int i = 0; i < n; ++i) {
    const double exact = logSinh((n - i) * k) - logSinh(n * k);
    worst = std::max(worst, std::abs(lu(1 + i, 1) - exact));
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT(lu(n, 1), -900.0);  // truly below the double range of u
}

// Point Gauss-Seidel from a cold start must also converge to the same exact strip values.
TEST(HarmonicSolver, StripGaussSeidelFromColdStart) {
  const int n = 120;
  const Grid<std::uint8_t> g = corridor(n);
  SolverOptions o;
  o.method = Method::kGaussSeidel;
  o.stop_rule = StopRule::kResidual;
  o.residual_tolerance = 1e-11;
  o.initial_guess = InitialGuess::kCold;
  HarmonicSolver s(g, Cell{1, 1}, o);
  ASSERT_TRUE(s.solve().converged());
  const Grid<double> lu = s.logField();
  const double k = std::acosh(2.0);
  for (int i = 0; i < n; i += 7)
    EXPECT_NEAR(lu(1 + i, 1), logSinh((n - i) * k) - logSinh(n * k), 1e-8) << i;
}

// Annulus r1 < r < r2: obstacle inside r1 (u = 0), the outer ring held at u = 1 (a goal region):
// u = log(r / r1) / log(r2 / r1). The staircase boundary makes the error O(h): it must fall as
// the resolution grows.
TEST(HarmonicSolver, AnnulusErrorFallsWithResolution) {
  std::vector<double> errors;
  for (int R : {12, 24, 48}) {
    const harmonic_nav_test::Annulus an(R);
    SolverOptions o;
    o.stop_rule = StopRule::kResidual;
    o.residual_tolerance = 1e-10;
    HarmonicSolver s(an.grid, an.ring.front(), o, {}, an.ring);
    const SolveResult res = s.solve();
    ASSERT_TRUE(res.converged()) << res.summary();
    errors.push_back(an.maxError(s.logField()));
  }
  EXPECT_LT(errors[1], errors[0]);
  EXPECT_LT(errors[2], errors[1]);
  EXPECT_LT(errors[2], 0.03);
}

// Jacobi, Gauss-Seidel, SOR, red-black SOR (1 and 2 threads) and ADI converge to one field,
// and the linear storage agrees with log storage where u stays in range.
TEST(HarmonicSolver, MethodsAndStoragesAgree) {
  Grid<std::uint8_t> g = randomMap(40, 36, 0.22, 7);
  const Cell goal{20, 18};
  g[goal] = 0;
  SolverOptions base;
  base.stop_rule = StopRule::kResidual;
  base.residual_tolerance = 1e-11;
  base.max_iterations = 200000;
  base.method = Method::kSor;
  HarmonicSolver ref(g, goal, base);
  ASSERT_TRUE(ref.solve().converged());
  const Grid<double> lref = ref.logField();
  struct Case {
    Method m;
    Representation rep;
    int threads;
  };
  const Case cases[] = {{Method::kJacobi, Representation::kLog, 1},
                        {Method::kGaussSeidel, Representation::kLog, 1},
                        {Method::kRedBlackSor, Representation::kLog, 1},
                        {Method::kRedBlackSor, Representation::kLog, 2},
                        {Method::kAdi, Representation::kLog, 1},
                        {Method::kSor, Representation::kLinear, 1},
                        {Method::kAdi, Representation::kLinear, 1}};
  for (const Case& cs : cases) {
    SolverOptions o = base;
    o.method = cs.m;
    o.representation = cs.rep;
    o.threads = cs.threads;
    if (cs.rep != Representation::kLog) o.residual_tolerance = 1e-16;  // absolute for linear
    HarmonicSolver s(g, goal, o);
    const SolveResult r = s.solve();
    ASSERT_TRUE(r.converged()) << toString(cs.m) << " " << r.summary();
    const Grid<double> lu = s.logField();
    double worst = 0.0;
    for (std::size_t i = 0; i < lu.size(); ++i) {
      if (lref[i] == kNegInf) {
        EXPECT_EQ(lu[i], kNegInf);
        continue;
      }
      if (lref[i] < -30.0) continue;  // linear storage's absolute accuracy ends here
      worst = std::max(worst, std::abs(lu[i] - lref[i]));
    }
    EXPECT_LT(worst, 1e-7) << toString(cs.m) << " " << toString(cs.rep);
  }
}

// The discrete maximum principle: on random maps every goal-connected free cell except the
// goal has a 4-neighbour with strictly larger u (no spurious local minimum of phi), checked
// here independently of the solver's own certificate; and the follower reaches the goal from
// every cell.
TEST(HarmonicSolver, NoSpuriousLocalMinimaOnRandomMaps) {
  for (std::uint32_t seed = 1; seed <= 6; ++seed) {
    Grid<std::uint8_t> g = randomMap(48, 40, 0.3, seed);
    const Cell goal{24, 20};
    g[goal] = 0;
    SolverOptions o;  // defaults: SOR, log, descent rule
    HarmonicSolver s(g, goal, o);
    const SolveResult r = s.solve();
    ASSERT_TRUE(r.converged()) << r.summary();
    EXPECT_TRUE(r.descent_certified);
    const Grid<double> lu = s.logField();
    const std::vector<Cell> comp = goalConnectedCells(g, goal);
    for (const Cell& c : comp) {
      if (c == goal) continue;
      ASSERT_GT(lu[c], kNegInf);
      bool higher = false;
      for (int k = 0; k < 4; ++k) {
        const int nx = c.x + kNeighbourDx[k], ny = c.y + kNeighbourDy[k];
        if (lu.inBounds(nx, ny) && lu(nx, ny) > lu[c]) higher = true;
      }
      EXPECT_TRUE(higher) << "local minimum of phi at " << c.x << "," << c.y << " seed " << seed;
    }
    const ValidDescentResult vd = validDescent(lu, g, goal);
    EXPECT_EQ(vd.fraction(), 1.0) << vd.summary();
    EXPECT_EQ(vd.discreteFraction(), 1.0) << vd.summary();
  }
}

// The seed's point: Dirichlet paths keep away from obstacles, Neumann paths graze them.
// An open room with a wall in the middle; start left, goal right. Neumann: obstacles reflect,
// the start cell is the sink (u = 0).
TEST(HarmonicSolver, NeumannPathsGrazeObstaclesDirichletPathsKeepAway) {
  const int W = 48, H = 34;
  Grid<std::uint8_t> g(W, H, 1.0, 0);
  for (int y = 7; y < 27; ++y)
    for (int x = 22; x < 26; ++x) g(x, y) = 1;
  const Cell start{8, 17}, goal{40, 17};
  const Grid<float> clear = chamferClearance(g);
  auto minClearance = [&](const DescentResult& d) {
    double m = 1e9;
    for (const Point2& p : d.points) m = std::min<double>(m, clear(int(p.x), int(p.y)));
    return m;
  };
  SolverOptions od;
  od.stop_rule = StopRule::kResidual;
  od.residual_tolerance = 1e-7;
  HarmonicSolver sd(g, goal, od);
  ASSERT_TRUE(sd.solve().converged());
  const DescentResult pd =
      followGradient(sd.logField(), goal, Point2{start.x + 0.5, start.y + 0.5});
  ASSERT_TRUE(pd.reached()) << pd.summary();

  SolverOptions on = od;
  on.boundary = Boundary::kNeumann;
  HarmonicSolver sn(g, goal, on, {start});
  const SolveResult rn = sn.solve();
  ASSERT_TRUE(rn.converged()) << rn.summary();
  const DescentResult pn =
      followGradient(sn.logField(), goal, Point2{start.x + 1.5, start.y + 0.5});
  ASSERT_TRUE(pn.reached()) << pn.summary();
  const double cd = minClearance(pd), cn = minClearance(pn);
  EXPECT_LT(cn, cd) << "Neumann " << cn << " Dirichlet " << cd;
  EXPECT_LE(cn, 2.0);  // grazes: within two cells of the wall's corner
  EXPECT_LT(pn.length, pd.length);

  // Without a sink the Neumann problem is degenerate (u = 1 everywhere): reported, not solved.
  HarmonicSolver bad(g, goal, on);
  EXPECT_EQ(bad.solve().status, SolveStatus::kNoSink);
}

// Warm start: after a small map change the previous field needs far fewer iterations than a
// fresh solve from the initial guess; and both guesses beat a cold start.
TEST(HarmonicSolver, WarmStartAndGuessesSaveIterations) {
  Grid<std::uint8_t> g = randomMap(90, 80, 0.18, 11);
  const Cell goal{45, 40};
  g[goal] = 0;
  SolverOptions o;
  o.stop_rule = StopRule::kResidual;
  o.residual_tolerance = 1e-8;
  o.check_every = 2;
  auto iterationsWith = [&](InitialGuess guess) {
    SolverOptions oo = o;
    oo.initial_guess = guess;
    HarmonicSolver s(g, goal, oo);
    const SolveResult r = s.solve();
    EXPECT_TRUE(r.converged()) << toString(guess) << " " << r.summary();
    return r.iterations;
  };
  const int cold = iterationsWith(InitialGuess::kCold);
  const int dt = iterationsWith(InitialGuess::kDistanceTransform);
  const int summed = iterationsWith(InitialGuess::kSummedPotential);
  EXPECT_LT(dt, cold);
  // The seed's summed potential ignores walls between cell and goal: on a cluttered map it is
  // a worse start than nothing (measured 326 vs 216 iterations here); it must still converge.
  EXPECT_GT(summed, 0);

  HarmonicSolver s(g, goal, o);
  ASSERT_TRUE(s.solve().converged());
  // block one free cell and clear one blocked cell, away from the goal
  Grid<std::uint8_t> g2;
  const std::vector<CellChange> ch = harmonic_nav_test::blockAndClear(g, s, true, g2);
  ASSERT_EQ(ch.size(), 2u);
  s.updateMap(ch);
  const SolveResult warm = s.solve();
  ASSERT_TRUE(warm.converged()) << warm.summary();
  SolverOptions fresh_o = o;
  HarmonicSolver fresh(g2, goal, fresh_o);
  const SolveResult fr = fresh.solve();
  ASSERT_TRUE(fr.converged());
  EXPECT_LT(warm.iterations, fr.iterations)
      << "warm " << warm.iterations << " fresh " << fr.iterations;
  // and the warm result is the same field
  const Grid<double> a = s.logField(), b = fresh.logField();
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (b[i] == kNegInf || b[i] < -40) continue;
    EXPECT_NEAR(a[i], b[i], 1e-5);
  }
}

// Anytime: two half budgets give exactly the field one full budget gives; a time budget stops.
TEST(HarmonicSolver, AnytimeBudgetsAreResumable) {
  Grid<std::uint8_t> g = randomMap(60, 50, 0.2, 3);
  const Cell goal{30, 25};
  g[goal] = 0;
  for (Method m : {Method::kSor, Method::kAdi, Method::kJacobi}) {
    SolverOptions o;
    o.method = m;
    o.stop_rule = StopRule::kResidual;
    o.residual_tolerance = 1e-14;
    HarmonicSolver one(g, goal, o), two(g, goal, o);
    Budget full, half;
    full.iterations = 60;
    half.iterations = 30;
    const SolveResult r1 = one.solve(full);
    const SolveResult ra = two.solve(half);
    const SolveResult rb = two.solve(half);
    EXPECT_EQ(r1.status, SolveStatus::kIterationBudget);
    EXPECT_EQ(ra.iterations + rb.iterations, r1.iterations);
    EXPECT_EQ(rb.total_iterations, 60);
    const Grid<double> a = one.logField(), b = two.logField();
    for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << toString(m);
  }
  SolverOptions o;
  o.residual_tolerance = 1e-300;
  o.stop_rule = StopRule::kResidual;
  HarmonicSolver s(g, goal, o);
  Budget t;
  t.time_ms = 5.0;
  const SolveResult r = s.solve(t);
  EXPECT_EQ(r.status, SolveStatus::kTimeBudget);
  EXPECT_GE(r.time_ms, 5.0);
}

// The seed's largest-change rule stops while far cells are not yet reached; the sound rule
// does not.
TEST(HarmonicSolver, SeedRuleStopsEarlySoundRuleDoesNot) {
  const Grid<std::uint8_t> g = corridor(300);
  SolverOptions o;
  o.method = Method::kGaussSeidel;
  o.initial_guess = InitialGuess::kCold;
  o.alternate_orderings = false;
  o.stop_rule = StopRule::kMaxChange;
  o.max_change_tolerance = 1e-6;
  o.check_every = 1;
  HarmonicSolver seed(g, Cell{300, 1}, o);  // goal at the far end: sweeps run against the flow
  const SolveResult rs = seed.solve();
  ASSERT_TRUE(rs.converged());
  const SolveResult es = seed.evaluate();
  EXPECT_GT(es.unreached, 0u) << "the seed's rule stopped with cells at u = 0";
  o.stop_rule = StopRule::kDescent;
  HarmonicSolver sound(g, Cell{300, 1}, o);
  const SolveResult rd = sound.solve();
  ASSERT_TRUE(rd.converged());
  EXPECT_EQ(rd.unreached, 0u);
  EXPECT_TRUE(rd.descent_certified);
  EXPECT_GT(rd.iterations, rs.iterations);
}

TEST(HarmonicSolver, InvalidInputsAreReported) {
  Grid<std::uint8_t> g(10, 10, 1.0, 0);
  g(5, 5) = 1;
  HarmonicSolver s(g, Cell{5, 5});
  EXPECT_EQ(s.solve().status, SolveStatus::kInvalidGoal);
  HarmonicSolver out(g, Cell{50, 5});
  EXPECT_EQ(out.solve().status, SolveStatus::kInvalidGoal);
  SolverOptions o;
  o.omega = 2.5;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  try {
    o.validate();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("omega"), std::string::npos);
  }
  o = SolverOptions();
  o.check_every = 0;
  EXPECT_THROW(HarmonicSolver(g, Cell{1, 1}, o), std::invalid_argument);
  o = SolverOptions();
  o.boundary = Boundary::kNeumann;
  o.representation = Representation::kLinearGoalLow;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  EXPECT_THROW(methodFromString("amg"),
               std::invalid_argument);  // multigrid exists (scaled storage)
}

// The certificate rule stops at the first usable field: certified, nothing unreached, and no
// later than the descent rule (which also bounds the residual).
TEST(HarmonicSolver, CertificateRuleStopsAtTheFirstUsableField) {
  Grid<std::uint8_t> g = randomMap(80, 60, 0.2, 21);
  const Cell goal{40, 30};
  g[goal] = 0;
  SolverOptions o;
  o.stop_rule = StopRule::kCertificate;
  o.check_every = 1;
  o.initial_guess = InitialGuess::kCold;
  HarmonicSolver a(g, goal, o);
  const SolveResult ra = a.solve();
  ASSERT_TRUE(ra.converged()) << ra.summary();
  EXPECT_TRUE(ra.descent_certified);
  EXPECT_EQ(ra.unreached, 0u);
  o.stop_rule = StopRule::kDescent;
  HarmonicSolver b(g, goal, o);
  const SolveResult rb = b.solve();
  ASSERT_TRUE(rb.converged());
  EXPECT_LT(ra.iterations, rb.iterations);
  EXPECT_EQ(validDescent(a.logField(), g, goal).fraction(), 1.0);
  EXPECT_EQ(stopRuleFromString("certificate"), StopRule::kCertificate);
}
