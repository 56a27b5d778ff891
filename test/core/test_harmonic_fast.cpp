// The fast usable field (InitialGuess::kFastDistance, docs/harmonic.md "Target (a)"): log u =
// -c D with D the 5/7 chamfer geodesic distance over moves without corner cutting, found in the
// same pass as the unknowns, with the refinement setup deferred to the first solve(). Checked
// on real maps against independent oracles: the project's Dijkstra (planning/dijkstra.hpp) for
// D and the reached set, the exhaustive discrete certificate of the full (non-deferred) solver,
// and the follower's valid-descent fraction.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "harmonic_test_maps.hpp"
#include "harmonic_nav/core/cspace.hpp"
#include "harmonic_nav/core/harmonic/descent.hpp"
#include "harmonic_nav/core/harmonic/solver.hpp"
#include "harmonic_nav/core/map_io.hpp"
#include "harmonic_nav/core/movingai.hpp"
#include "harmonic_nav/core/planning/dijkstra.hpp"

using namespace harmonic_nav;
using namespace harmonic_nav::harmonic;

namespace {

using harmonic_nav_test::movingAi;
using harmonic_nav_test::rosCSpace;

// The fast field on a real map: deferred, certified by construction (checked exhaustively by
// the certificate pass and by the full solver's evaluate() on the same field), the same
// unknowns as the eager setup, D within the 5/7 chamfer's bounds of the project's Dijkstra
// (straight 1, diagonal 1.4 against sqrt 2: 0.98995 D_dij <= D <= D_dij), valid descent 1.0.
void checkFast(const Grid<std::uint8_t>& cls, Cell goal, long samples) {
  SolverOptions o;
  o.initial_guess = InitialGuess::kFastDistance;
  HarmonicSolver fast(cls, goal, o);
  ASSERT_TRUE(fast.setupDeferred());
  const SolveResult c = fast.certificate();
  EXPECT_TRUE(c.descent_certified) << c.no_descent << " cells without descent";
  EXPECT_EQ(c.unreached, 0u);
  EXPECT_TRUE(fast.setupDeferred());  // the certificate does not need the setup
  const Grid<double> lu = fast.logField();

  SolverOptions eo;  // the eager solver (default guess): unknowns and the certificate of lu
  HarmonicSolver eager(cls, goal, eo);
  ASSERT_EQ(fast.unknowns(), eager.unknowns());
  eager.setLogField(lu);
  const SolveResult e = eager.evaluate();
  EXPECT_TRUE(e.descent_certified) << e.no_descent << " cells without descent (eager check)";
  EXPECT_EQ(e.unreached, 0u);

  Grid<std::uint8_t> mask(cls.info(), 0);
  for (std::size_t i = 0; i < mask.size(); ++i) mask[i] = cls[i] == 0 ? 1 : 0;
  planning::GridSearch gs(mask);
  gs.potential(goal);
  const Grid<double> dj = gs.field();
  std::size_t reached = 0;
  for (int y = 0; y < cls.height(); ++y)
    for (int x = 0; x < cls.width(); ++x) {
      const bool in = fast.connected(Cell{x, y});
      ASSERT_EQ(in, eager.connected(Cell{x, y})) << x << "," << y;
      ASSERT_EQ(in || (x == goal.x && y == goal.y), std::isfinite(dj(x, y))) << x << "," << y;
      if (!in) continue;
      ++reached;
      const double D = -lu(x, y) / HarmonicSolver::kFastDecay;
      ASSERT_LE(D, dj(x, y) * (1 + 1e-9) + 1e-9) << x << "," << y;
      ASSERT_GE(D, dj(x, y) * (1.4 / std::sqrt(2.0)) * (1 - 1e-9) - 1e-9) << x << "," << y;
    }
  EXPECT_EQ(reached, fast.unknowns());

  ValidDescentOptions vo;
  vo.samples = samples;
  vo.threads = 2;
  const ValidDescentResult vd = validDescent(lu, cls, goal, vo);
  EXPECT_EQ(vd.fraction(), 1.0) << vd.summary();
  EXPECT_EQ(vd.discreteFraction(), 1.0) << vd.summary();
  std::printf("  fast field: %s\n", vd.summary().c_str());

  // refinement: the first solve() runs the deferred setup and restarts from the
  // distance-transform guess, so it converges exactly as the eager default solver does
  const SolveResult r = fast.solve();
  EXPECT_FALSE(fast.setupDeferred());
  ASSERT_TRUE(r.converged()) << r.summary();
  HarmonicSolver ref(cls, goal, eo);
  const SolveResult rr = ref.solve();
  ASSERT_TRUE(rr.converged()) << rr.summary();
  EXPECT_EQ(r.total_iterations, rr.total_iterations);
  EXPECT_TRUE(r.descent_certified);
}

}  // namespace

TEST(HarmonicFast, LseArenaExhaustive) {
  const Grid<std::uint8_t> cls = rosCSpace("lse_arena/lse_arena.yaml");
  checkFast(cls, widestFreeCell(cls), 0);
}

TEST(HarmonicFast, Turtlebot3WorldExhaustive) {
  const Grid<std::uint8_t> cls = rosCSpace("turtlebot3_world/map.yaml");
  checkFast(cls, widestFreeCell(cls), 0);
}

TEST(HarmonicFast, Maze512FullSize) {
  const Grid<std::uint8_t> cls = movingAi("maze512-4-0.map");
  checkFast(cls, widestFreeCell(cls), 3000);
}

TEST(HarmonicFast, WillowFullSize) {
  const Grid<std::uint8_t> cls = rosCSpace("willow_full/willow-full-0.05.yaml");
  checkFast(cls, widestFreeCell(cls), 2000);
}

// The fast guess after an eager setup (applyInitialGuess): certified at iteration 0, and the
// multigrid from it (its own scale) converges by the sound rule.
TEST(HarmonicFast, AppliedAfterSetupIsCertifiedAndRefines) {
  const Grid<std::uint8_t> cls = rosCSpace("turtlebot3_world/map.yaml");
  const Cell goal = widestFreeCell(cls);
  HarmonicSolver s(cls, goal, SolverOptions{});
  s.applyInitialGuess(InitialGuess::kFastDistance);
  const SolveResult e = s.evaluate();
  EXPECT_TRUE(e.descent_certified);
  EXPECT_EQ(e.unreached, 0u);
  const SolveResult r = s.solve();
  EXPECT_TRUE(r.converged()) << r.summary();
}

// Other storages and methods keep the fast field too; an invalid goal gives a clear status.
TEST(HarmonicFast, LogStorageAndInvalidGoal) {
  const Grid<std::uint8_t> cls = rosCSpace("lse_arena/lse_arena.yaml");
  SolverOptions o;
  o.initial_guess = InitialGuess::kFastDistance;
  o.representation = Representation::kLog;
  o.method = Method::kSor;
  HarmonicSolver s(cls, widestFreeCell(cls), o);
  EXPECT_TRUE(s.certificate().descent_certified);
  const SolveResult r = s.solve();
  EXPECT_TRUE(r.converged()) << r.summary();
  Cell blocked{0, 0};
  ASSERT_NE(cls(0, 0), 0);
  HarmonicSolver bad(cls, blocked, o);
  EXPECT_EQ(bad.solve().status, SolveStatus::kInvalidGoal);
  EXPECT_EQ(bad.certificate().status, SolveStatus::kInvalidGoal);
  EXPECT_EQ(initialGuessFromString("fast_distance"), InitialGuess::kFastDistance);
  EXPECT_STREQ(toString(InitialGuess::kFastDistance), "fast_distance");
  try {
    initialGuessFromString("fastest");
    FAIL();
  } catch (const std::invalid_argument& ex) {
    EXPECT_NE(std::string(ex.what()).find("fastest"), std::string::npos);
  }
}

// Random maps (pockets not connected to the goal), sinks and a goal region, Dirichlet and
// Neumann, scaled and log storage: the fast solver finds exactly the eager solver's unknowns and
// connected sinks, its field is certified, and after solve() it is the eager solver's field.
TEST(HarmonicFast, RandomMapsSinksGoalRegionMatchEagerSetup) {
  for (std::uint32_t seed = 1; seed <= 12; ++seed) {
    std::mt19937 rng(seed);
    std::bernoulli_distribution blocked(0.15 + 0.02 * (seed % 5));
    Grid<std::uint8_t> g(40 + static_cast<int>(seed), 30, 1.0, 0);
    for (auto& c : g) c = blocked(rng) ? 1 : 0;
    const Cell goal{5, 5};
    g(goal.x, goal.y) = 0;
    const std::vector<Cell> sinks = {Cell{30, 20}, Cell{35, 25}, Cell{2, 28}};
    const std::vector<Cell> region = {Cell{6, 5}, Cell{20, 10}};
    for (const Cell& c : sinks) g(c.x, c.y) = 0;
    for (const Cell& c : region) g(c.x, c.y) = 0;
    for (Boundary b : {Boundary::kDirichlet, Boundary::kNeumann}) {
      for (Representation rep : {Representation::kScaled, Representation::kLog}) {
        SolverOptions o;
        o.boundary = b;
        o.representation = rep;
        o.max_iterations = 400;  // converged or not, the two must agree step by step
        SolverOptions of = o;
        of.initial_guess = InitialGuess::kFastDistance;
        HarmonicSolver eager(g, goal, o, sinks, region);
        HarmonicSolver fast(g, goal, of, sinks, region);
        const std::string what =
            "seed " + std::to_string(seed) + " " + toString(b) + " " + toString(rep);
        ASSERT_EQ(fast.unknowns(), eager.unknowns()) << what;
        for (int y = 0; y < g.height(); ++y)
          for (int x = 0; x < g.width(); ++x)
            ASSERT_EQ(fast.connected(Cell{x, y}), eager.connected(Cell{x, y}))
                << what << " " << x << "," << y;
        const SolveResult c = fast.certificate();
        EXPECT_TRUE(c.descent_certified) << what;
        EXPECT_EQ(c.unreached, 0u) << what;
        const SolveResult rf = fast.solve(), re = eager.solve();
        ASSERT_EQ(rf.status, re.status) << what << ": " << rf.summary() << " / " << re.summary();
        EXPECT_EQ(rf.total_iterations, re.total_iterations) << what;
        const Grid<double> lf = fast.logField(), le = eager.logField();
        for (std::size_t i = 0; i < lf.size(); ++i)
          ASSERT_EQ(lf[i], le[i]) << what << " cell " << i;
      }
    }
  }
}
