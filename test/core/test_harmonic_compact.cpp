// The compact layout of the finest scaled level (harmonic/detail/compact.hpp): its sweeps against
// the solver's own padded sweeps (the oracle: HarmonicSolver's scaled Gauss-Seidel and red-black
// sweeps, k sweeps from the same distance-transform start) on real maps, two threads against
// one, and the error of float coefficients against double.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "harmonic_test_maps.hpp"
#include "harmonic_nav/core/harmonic/detail/compact.hpp"
#include "harmonic_nav/core/harmonic/solver.hpp"

using namespace harmonic_nav;
using namespace harmonic_nav::harmonic;
using harmonic_nav::harmonic::detail::CompactOrder;
using harmonic_nav::harmonic::detail::CompactScaled;
using harmonic_nav::harmonic::detail::ScaledView;

namespace {

const char* const kMaps[] = {"lse_arena/lse_arena.yaml", "turtlebot3_world/map.yaml"};

SolverOptions sweepOptions(Method m) {
  SolverOptions o;
  o.method = m;
  o.representation = Representation::kScaled;
  o.alternate_orderings = false;  // forward in x and y every sweep, as the compact sweep
  o.omega = m == Method::kRedBlackSor ? 1.0 : 0.0;
  o.check_every = 1000000;  // no statistics pass (and so no rebase) within the k sweeps
  o.max_iterations = 1000000;
  o.threads = 1;
  return o;
}

// w of the unknowns (kind 1) in ascending padded order, the order of unknownValues().
std::vector<double> paddedUnknowns(const ScaledView& v) {
  std::vector<double> out;
  const std::size_t n = v.stride * (static_cast<std::size_t>(v.height) + 2);
  for (std::size_t p = 0; p < n; ++p)
    if (v.kind[p] == 1) out.push_back(v.v[p]);
  return out;
}

// The largest relative difference max |a - b| / |b| (b > 0), or |a - b| where b = 0.
double maxRelDiff(const std::vector<double>& a, const std::vector<double>& b) {
  EXPECT_EQ(a.size(), b.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
    const double d = std::abs(a[i] - b[i]);
    worst = std::max(worst, b[i] > 0.0 ? d / b[i] : d);
  }
  return worst;
}

}  // namespace

// k lexicographic sweeps on the compact layout = k forward padded Gauss-Seidel sweeps.
TEST(HarmonicCompact, GaussSeidelMatchesPaddedSweep) {
  for (const char* yaml : kMaps) {
    const Grid<std::uint8_t> cls = harmonic_nav_test::rosCSpace(yaml);
    HarmonicSolver s(cls, widestFreeCell(cls), sweepOptions(Method::kGaussSeidel));
    ASSERT_GT(s.unknowns(), 1000u) << yaml;
    CompactScaled<double> c(s.scaledView(), CompactOrder::kLexicographic);
    EXPECT_EQ(c.unknowns(), s.unknowns());
    EXPECT_EQ(c.cells(), s.unknowns() + 1);  // + the goal
    const std::vector<double> w0 = c.unknownValues();
    EXPECT_EQ(maxRelDiff(w0, paddedUnknowns(s.scaledView())), 0.0) << yaml;
    const int k = 25;
    Budget b;
    b.iterations = k;
    const SolveResult r = s.solve(b);
    ASSERT_EQ(r.iterations, k) << r.summary();
    ASSERT_EQ(r.rebases, 0) << yaml;  // the same scale on both sides
    for (int i = 0; i < k; ++i) c.gaussSeidel();
    const std::vector<double> ref = paddedUnknowns(s.scaledView());
    EXPECT_LE(maxRelDiff(c.unknownValues(), ref), 1e-12) << yaml;
    // the sweeps did move w (the comparison is not of two untouched copies)
    EXPECT_GT(maxRelDiff(w0, ref), 1e-6) << yaml;
    if (CompactScaled<double>::fusedAvailable()) {  // the fused sweep: the same to rounding
      CompactScaled<double> fz(HarmonicSolver(cls, widestFreeCell(cls),
                                              sweepOptions(Method::kGaussSeidel))
                                   .scaledView(),
                               CompactOrder::kLexicographic);
      for (int i = 0; i < k; ++i) fz.gaussSeidelFused();
      EXPECT_LE(maxRelDiff(fz.unknownValues(), ref), 1e-12) << yaml;
    }
  }
}

// One red-black sweep (omega 1 and 1.5) on the compact layout = the padded red-black sweep at the
// same constant omega, by segments and by per-cell indices; two threads give the bits of one.
TEST(HarmonicCompact, RedBlackMatchesPaddedSweepOneAndTwoThreads) {
  // Willow: more than 20000 cells per colour, so that the two threads do split each pass
  for (const char* yaml : {kMaps[0], kMaps[1], "willow_full/willow-full-0.05.yaml"}) {
    const bool willow = std::string(yaml).find("willow") != std::string::npos;
    for (double omega : {1.0, 1.5}) {
      if (willow && omega == 1.0) continue;  // one setup of Willow (~0.4 s)
      const Grid<std::uint8_t> cls = harmonic_nav_test::rosCSpace(yaml);
      SolverOptions o = sweepOptions(Method::kRedBlackSor);
      o.omega = omega;
      HarmonicSolver s(cls, widestFreeCell(cls), o);
      CompactScaled<double> c1(s.scaledView(), CompactOrder::kRedBlack);
      CompactScaled<double> c2(s.scaledView(), CompactOrder::kRedBlack);
      CompactScaled<double> ci(s.scaledView(), CompactOrder::kRedBlack);
      EXPECT_LT(c1.segments(), c1.cells() / 2) << yaml;  // segments of several cells
      const std::vector<double> w0 = c1.unknownValues();
      const int k = 25;
      Budget b;
      b.iterations = k;
      const SolveResult r = s.solve(b);
      ASSERT_EQ(r.rebases, 0) << yaml;
      if (willow) {
        EXPECT_GT(c1.cells(), 40000u);
      }
      for (int i = 0; i < k; ++i) {
        c1.redBlack(omega, 1);
        c2.redBlack(omega, 2);
        ci.redBlack(omega, 2, true);  // by the per-cell indices
      }
      const std::vector<double> ref = paddedUnknowns(s.scaledView());
      EXPECT_LE(maxRelDiff(c1.unknownValues(), ref), 1e-12) << yaml << " omega " << omega;
      EXPECT_EQ(c1.unknownValues(), c2.unknownValues()) << yaml << " omega " << omega;
      EXPECT_LE(maxRelDiff(ci.unknownValues(), ref), 1e-12) << yaml << " omega " << omega;
      EXPECT_GT(maxRelDiff(w0, ref), 1e-6) << yaml;
    }
  }
}

// Float coefficients: the relative error of w against the double-coefficient sweeps from the
// same start stays at a few float epsilons (6e-8) per sweep's worth of rounding; the bound is
// the measured worst (docs/harmonic.md "Compact layout") with a margin.
TEST(HarmonicCompact, FloatCoefficientErrorAgainstDoubleIsBounded) {
  for (const char* yaml : kMaps) {
    const Grid<std::uint8_t> cls = harmonic_nav_test::rosCSpace(yaml);
    HarmonicSolver s(cls, widestFreeCell(cls), sweepOptions(Method::kGaussSeidel));
    CompactScaled<double> d(s.scaledView(), CompactOrder::kLexicographic);
    CompactScaled<float> f(s.scaledView(), CompactOrder::kLexicographic);
    CompactScaled<double> rd(s.scaledView(), CompactOrder::kRedBlack);
    CompactScaled<float> rf(s.scaledView(), CompactOrder::kRedBlack);
    for (int i = 0; i < 200; ++i) {
      d.gaussSeidel();
      f.gaussSeidel();
      rd.redBlack(1.0, 1);
      rf.redBlack(1.0, 1);
    }
    const double e_gs = maxRelDiff(f.unknownValues(), d.unknownValues());
    const double e_rb = maxRelDiff(rf.unknownValues(), rd.unknownValues());
    std::printf("%s: float vs double after 200 sweeps: GS %.3e, red-black %.3e\n", yaml, e_gs,
                e_rb);
    EXPECT_GT(e_gs, 0.0) << yaml;  // float coefficients do round
    EXPECT_LT(e_gs, 1e-5) << yaml;
    EXPECT_LT(e_rb, 1e-5) << yaml;
  }
}

TEST(HarmonicCompact, NeedsTheScaledState) {
  const Grid<std::uint8_t> cls = harmonic_nav_test::corridor(20);
  SolverOptions o = sweepOptions(Method::kSor);
  o.representation = Representation::kLog;
  HarmonicSolver s(cls, Cell{1, 1}, o);
  EXPECT_EQ(s.scaledView().kind, nullptr);
  EXPECT_THROW(CompactScaled<double>(s.scaledView(), CompactOrder::kLexicographic),
               std::invalid_argument);
}

// SolverOptions::mg_compact: the multigrid's finest-level smoothing on the compact layout gives
// the padded cycles' field (the same operations in the same order) and the same cycle count,
// also after a map change (the layout rebuilt on the new coefficients).
TEST(HarmonicCompact, MultigridWithCompactSmootherGivesThePaddedField) {
  for (const char* yaml : kMaps) {
    const Grid<std::uint8_t> cls = harmonic_nav_test::rosCSpace(yaml);
    SolverOptions o = harmonic_nav_test::residualOptions(Method::kMultigrid,
                                                         Representation::kScaled, 1e-8);
    HarmonicSolver a(cls, widestFreeCell(cls), o);
    o.mg_compact = true;
    HarmonicSolver b(cls, widestFreeCell(cls), o);
    const SolveResult ra = a.solve(), rb = b.solve();
    ASSERT_TRUE(ra.converged()) << ra.summary();
    ASSERT_TRUE(rb.converged()) << rb.summary();
    EXPECT_EQ(ra.iterations, rb.iterations) << yaml;
    EXPECT_EQ(ra.rebases, rb.rebases) << yaml;
    EXPECT_LE(harmonic_nav_test::maxLogDiff(a.logField(), b.logField()), 1e-12) << yaml;
    // a map change rebuilds the coefficients: the compact layout must follow (warm re-solve)
    std::vector<CellChange> ch;  // block the first goal-connected cell from a third of the map
    const Cell goal = widestFreeCell(cls);
    for (int y = cls.height() / 3; y < cls.height() && ch.empty(); ++y)
      for (int x = cls.width() / 3; x < cls.width() && ch.empty(); ++x)
        if (a.connected(Cell{x, y}) && !(x == goal.x && y == goal.y))
          ch.push_back({Cell{x, y}, true});
    ASSERT_FALSE(ch.empty()) << yaml;
    a.updateMap(ch);
    b.updateMap(ch);
    const SolveResult wa = a.solve(), wb = b.solve();
    ASSERT_TRUE(wa.converged()) << wa.summary();
    ASSERT_TRUE(wb.converged()) << wb.summary();
    EXPECT_GT(wa.iterations, 0) << yaml;
    EXPECT_EQ(wa.iterations, wb.iterations) << yaml;
    EXPECT_LE(harmonic_nav_test::maxLogDiff(a.logField(), b.logField()), 1e-12) << yaml;
  }
}

TEST(HarmonicCompact, MgCompactOptionIsValidated) {
  SolverOptions o;
  o.mg_compact = true;
  EXPECT_NO_THROW(o.validate());  // kAuto on scaled storage = multigrid
  o.method = Method::kSor;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o.method = Method::kMultigrid;
  o.mg_krylov = 8;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o.mg_krylov = 0;
  o.kernel = Kernel::kQuadtree;
  EXPECT_THROW(o.validate(), std::invalid_argument);
}
