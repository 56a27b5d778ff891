// The valid-descent fraction on real maps at full size (ROS maps after C-space inflation with a
// 0.2 m robot radius, MovingAI maps as they are): 1.0 for the follower and for the discrete
// descent. Small maps exhaustively, large ones on sampled start cells; the exhaustive figures
// for every map come from bench_harmonic (docs/harmonic.md).
#include <gtest/gtest.h>

#include <string>

#include "harmonic_test_maps.hpp"
#include "harmonic_nav/core/cspace.hpp"
#include "harmonic_nav/core/harmonic/descent.hpp"
#include "harmonic_nav/core/harmonic/solver.hpp"
#include "harmonic_nav/core/map_io.hpp"
#include "harmonic_nav/core/movingai.hpp"

using namespace harmonic_nav;
using namespace harmonic_nav::harmonic;

namespace {

using harmonic_nav_test::movingAi;
using harmonic_nav_test::rosCSpace;

// Solves with the defaults (SOR, log storage, distance-transform guess) for at most `budget`
// iterations (the sound rule may stop it earlier), then asserts the discrete descent certificate
// and a valid-descent fraction of exactly 1.0 for the follower and the discrete descent.
void expectFullDescent(const Grid<std::uint8_t>& cls, Cell goal, long samples, int budget,
                       std::size_t min_connected) {
  SolverOptions o;
  HarmonicSolver s(cls, goal, o);
  Budget b;
  b.iterations = budget;
  const SolveResult r = s.solve(b);
  const SolveResult e = s.evaluate();
  ASSERT_TRUE(e.descent_certified) << e.summary();
  ASSERT_EQ(e.unreached, 0u);
  ASSERT_GE(s.unknowns(), min_connected);
  ValidDescentOptions vo;
  vo.samples = samples;
  vo.threads = 2;
  const ValidDescentResult vd = validDescent(s.logField(), cls, goal, vo);
  EXPECT_EQ(vd.fraction(), 1.0) << vd.summary();
  EXPECT_EQ(vd.discreteFraction(), 1.0) << vd.summary();
  ::testing::Test::RecordProperty("valid_descent", vd.summary());
  std::printf("  %s\n  residual now %g\n  %s\n", r.summary().c_str(), e.residual,
              vd.summary().c_str());
}

}  // namespace

TEST(HarmonicMaps, LseArenaExhaustive) {
  const Grid<std::uint8_t> cls = rosCSpace("lse_arena/lse_arena.yaml");
  expectFullDescent(cls, widestFreeCell(cls), 0, 400, 2000);
}

TEST(HarmonicMaps, Turtlebot3WorldExhaustive) {
  const Grid<std::uint8_t> cls = rosCSpace("turtlebot3_world/map.yaml");
  expectFullDescent(cls, widestFreeCell(cls), 0, 400, 5000);
}

// den520d (a Dragon Age map, 256x257) at full size; sampled start cells.
TEST(HarmonicMaps, Den520dFullSizeSampled) {
  const Grid<std::uint8_t> cls = movingAi("den520d.map");
  expectFullDescent(cls, widestFreeCell(cls), 3000, 100, 20000);
}

// A MovingAI maze at full size (512x512, 4-cell corridors): u falls to about e^-1000 at the far
// end, beyond double's range, so only the log storage can carry it; sampled start cells.
TEST(HarmonicMaps, Maze512FullSizeSampled) {
  const Grid<std::uint8_t> cls = movingAi("maze512-4-0.map");
  expectFullDescent(cls, widestFreeCell(cls), 1500, 100, 100000);
}

// The Willow Garage office (1165 x 945, 5 cm) at full size: the map on which u = 1 - (obstacles 1,
// goal 0) storage is exactly flat and goal-high linear storage stalls; sampled start cells.
TEST(HarmonicMaps, WillowFullSizeSampled) {
  const Grid<std::uint8_t> cls = rosCSpace("willow_full/willow-full-0.05.yaml");
  expectFullDescent(cls, widestFreeCell(cls), 400, 100, 400000);
}
