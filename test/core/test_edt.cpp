// Exact Euclidean distance transform against a brute-force oracle (every cell against every
// obstacle cell), on random grids and on the real ROS maps of maps/.
#include "harmonic_nav/core/edt.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using harmonic_nav::Cell;
using harmonic_nav::Grid;
using harmonic_nav::GridInfo;
using harmonic_nav::OccupancyGrid;

namespace {

GridInfo makeInfo(int w, int h, double res = 1.0) {
  GridInfo info;
  info.width = w;
  info.height = h;
  info.resolution = res;
  return info;
}

std::vector<std::uint8_t> randomMask(int w, int h, double density, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::bernoulli_distribution b(density);
  std::vector<std::uint8_t> m(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  for (auto& v : m) v = b(rng) ? 1 : 0;
  return m;
}

// Brute force: minimum of dx^2 + dy^2 over all obstacle cells (exact in int64); -1 when none.
std::int64_t bruteSquared(const GridInfo& info, const std::vector<Cell>& obstacles, int x, int y) {
  std::int64_t best = -1;
  for (const Cell& o : obstacles) {
    const std::int64_t dx = x - o.x, dy = y - o.y;
    const std::int64_t d = dx * dx + dy * dy;
    if (best < 0 || d < best) best = d;
  }
  (void)info;
  return best;
}

std::vector<Cell> obstacleCells(const GridInfo& info, const std::vector<std::uint8_t>& mask) {
  std::vector<Cell> out;
  for (std::size_t i = 0; i < mask.size(); ++i)
    if (mask[i]) out.push_back(info.cellOf(i));
  return out;
}

// Checks distances and nearest indices of one cell against the oracle.
void expectCell(const GridInfo& info, const std::vector<Cell>& obstacles, const Grid<float>& dist,
                const Grid<std::int32_t>& nearest, int x, int y, const std::string& what) {
  const std::int64_t sq = bruteSquared(info, obstacles, x, y);
  if (sq < 0) {
    ASSERT_TRUE(std::isinf(dist(x, y)) && dist(x, y) > 0) << what << " cell " << x << "," << y;
    ASSERT_EQ(nearest(x, y), harmonic_nav::edt::kNoObstacle) << what;
    return;
  }
  const float expected = static_cast<float>(std::sqrt(static_cast<double>(sq)) * info.resolution);
  ASSERT_EQ(dist(x, y), expected) << what << " cell " << x << "," << y << " brute sq " << sq;
  const std::int32_t n = nearest(x, y);
  ASSERT_GE(n, 0) << what;
  ASSERT_LT(static_cast<std::size_t>(n), info.size()) << what;
  const Cell c = info.cellOf(static_cast<std::size_t>(n));
  const std::int64_t dx = x - c.x, dy = y - c.y;
  ASSERT_EQ(dx * dx + dy * dy, sq) << what << " nearest of " << x << "," << y << " is " << c.x
                                   << "," << c.y << ", not a nearest obstacle";
}

void checkAgainstBruteForce(int w, int h, double density, std::uint32_t seed, double res) {
  const GridInfo info = makeInfo(w, h, res);
  const auto mask = randomMask(w, h, density, seed);
  const auto obstacles = obstacleCells(info, mask);
  Grid<std::int32_t> nearest;
  const Grid<float> dist = harmonic_nav::euclideanDistanceTransform(
      info, [&](std::size_t i) { return mask[i] != 0; }, &nearest);
  ASSERT_EQ(dist.width(), w);
  ASSERT_EQ(dist.height(), h);
  ASSERT_EQ(nearest.width(), w);
  ASSERT_EQ(nearest.height(), h);
  std::ostringstream what;
  what << w << "x" << h << " density " << density << " seed " << seed;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) expectCell(info, obstacles, dist, nearest, x, y, what.str());
}

TEST(Edt, RandomGridsMatchBruteForce) {
  const int sizes[][2] = {{1, 1},   {1, 57},  {63, 1},  {2, 3},  {7, 5},
                          {33, 17}, {17, 33}, {64, 64}, {97, 41}};
  const double densities[] = {0.0, 0.002, 0.02, 0.1, 0.3, 0.7, 0.95, 1.0};
  std::uint32_t seed = 1;
  for (const auto& s : sizes)
    for (double d : densities) {
      checkAgainstBruteForce(s[0], s[1], d, seed++, 0.05);
      if (::testing::Test::HasFatalFailure()) return;
    }
}

TEST(Edt, LargerRandomGridsMatchBruteForce) {
  // Sparse obstacles make long, many-parabola envelopes; dense ones many short ones.
  checkAgainstBruteForce(301, 257, 0.0005, 11, 0.1);
  checkAgainstBruteForce(256, 300, 0.01, 12, 1.0);
  checkAgainstBruteForce(200, 200, 0.2, 13, 0.025);
}

TEST(Edt, TallGridsUpToTheLargestSide) {
  // Long columns up to kMaxSide: column distances near 32767 and squared distances near 2^30,
  // on a 2-column grid with a few obstacles, against the brute force.
  for (int h : {32765, 32766, harmonic_nav::edt::kMaxSide}) {
    const GridInfo info = makeInfo(2, h, 1.0);
    std::vector<std::uint8_t> mask(info.size(), 0);
    mask[info.index(0, 5)] = 1;
    mask[info.index(1, h - 2)] = 1;
    mask[info.index(0, h / 2)] = 1;
    const auto obstacles = obstacleCells(info, mask);
    Grid<std::int32_t> nearest;
    const auto dist = harmonic_nav::euclideanDistanceTransform(
        info, [&](std::size_t i) { return mask[i] != 0; }, &nearest);
    for (int y = 0; y < h; y += 7)
      for (int x = 0; x < 2; ++x)
        expectCell(info, obstacles, dist, nearest, x, y, "tall " + std::to_string(h));
    expectCell(info, obstacles, dist, nearest, 0, h - 1, "tall top");
  }
}

TEST(Edt, NestedCallsInsideTheCallablesAreSafe) {
  // The per-thread buffers are leased: a transform called from within is_obstacle or the row
  // sink (here on a larger grid, which would reallocate shared buffers) gets its own.
  const GridInfo outer = makeInfo(23, 19, 1.0);
  const GridInfo inner = makeInfo(61, 57, 1.0);
  const auto mask = randomMask(23, 19, 0.05, 5);
  const auto obstacles = obstacleCells(outer, mask);
  const auto inner_mask = randomMask(61, 57, 0.02, 6);
  const auto inner_obstacles = obstacleCells(inner, inner_mask);
  int nested = 0;
  std::vector<std::int64_t> sq(outer.size());
  harmonic_nav::squaredDistanceTransform(
      outer,
      [&](int x, int y) {
        if (x == 3 && y == 4) {
          const auto d = harmonic_nav::euclideanDistanceTransform(
              inner, [&](std::size_t i) { return inner_mask[i] != 0; });
          const Cell c{30, 20};
          EXPECT_EQ(d[c], static_cast<float>(
                              std::sqrt(double(bruteSquared(inner, inner_obstacles, c.x, c.y)))));
          ++nested;
        }
        return mask[outer.index(x, y)] != 0;
      },
      [&](int y, const std::int64_t* row) {
        if (y == 7) {
          harmonic_nav::euclideanDistanceTransform(
              inner, [&](std::size_t i) { return inner_mask[i] != 0; });
          ++nested;
        }
        for (int x = 0; x < outer.width; ++x) sq[outer.index(x, y)] = row[x];
      });
  EXPECT_EQ(nested, 2);
  for (std::size_t i = 0; i < outer.size(); ++i) {
    const Cell c = outer.cellOf(i);
    ASSERT_EQ(sq[i], bruteSquared(outer, obstacles, c.x, c.y));
  }
}

TEST(Edt, NoObstacleGivesInfinityEverywhere) {
  const GridInfo info = makeInfo(13, 9, 0.05);
  Grid<std::int32_t> nearest;
  const auto dist =
      harmonic_nav::euclideanDistanceTransform(info, [](std::size_t) { return false; }, &nearest);
  for (std::size_t i = 0; i < info.size(); ++i) {
    EXPECT_TRUE(std::isinf(dist[i]) && dist[i] > 0);
    EXPECT_EQ(nearest[i], harmonic_nav::edt::kNoObstacle);
  }
}

TEST(Edt, AllObstaclesGiveZeroAndSelf) {
  const GridInfo info = makeInfo(11, 6, 0.05);
  Grid<std::int32_t> nearest;
  const auto dist =
      harmonic_nav::euclideanDistanceTransform(info, [](std::size_t) { return true; }, &nearest);
  for (std::size_t i = 0; i < info.size(); ++i) {
    EXPECT_EQ(dist[i], 0.0f);
    EXPECT_EQ(nearest[i], static_cast<std::int32_t>(i));
  }
}

TEST(Edt, EmptyGrid) {
  const GridInfo info = makeInfo(0, 0, 0.05);
  Grid<std::int32_t> nearest;
  const auto dist =
      harmonic_nav::euclideanDistanceTransform(info, [](std::size_t) { return true; }, &nearest);
  EXPECT_EQ(dist.size(), 0u);
  EXPECT_EQ(nearest.size(), 0u);
}

TEST(Edt, SingleObstacleIsAnalyticAndCoordinateCallableWorks) {
  // One obstacle at (7, 4): the distance is the analytic hypot of the offsets.
  const GridInfo info = makeInfo(20, 11, 0.1);
  int calls = 0;
  Grid<std::int32_t> nearest;
  const auto dist = harmonic_nav::euclideanDistanceTransform(
      info,
      [&](int x, int y) {
        ++calls;
        return x == 7 && y == 4;
      },
      &nearest);
  EXPECT_EQ(calls, 20 * 11);  // called exactly once per cell
  for (int y = 0; y < 11; ++y)
    for (int x = 0; x < 20; ++x) {
      EXPECT_FLOAT_EQ(dist(x, y), static_cast<float>(0.1 * std::hypot(x - 7, y - 4)));
      EXPECT_EQ(nearest(x, y), static_cast<std::int32_t>(info.index(7, 4)));
    }
}

TEST(Edt, SquaredTransformIsExactInteger) {
  const GridInfo info = makeInfo(45, 38, 1.0);
  const auto mask = randomMask(45, 38, 0.03, 99);
  const auto obstacles = obstacleCells(info, mask);
  std::vector<std::int64_t> sq(info.size(), -1);
  std::vector<int> seen(info.size(), 0);
  harmonic_nav::squaredDistanceTransform(
      info, [&](std::size_t i) { return mask[i] != 0; },
      [&](int y, const std::int64_t* row) {
        for (int x = 0; x < info.width; ++x) {
          sq[info.index(x, y)] = row[x];
          ++seen[info.index(x, y)];
        }
      });
  for (std::size_t i = 0; i < info.size(); ++i) {
    const Cell c = info.cellOf(i);
    ASSERT_EQ(seen[i], 1) << "sink called once per row";
    ASSERT_EQ(sq[i], bruteSquared(info, obstacles, c.x, c.y));
  }
  // No obstacle: every squared distance is edt::kNoObstacleSquared.
  std::size_t rows = 0;
  harmonic_nav::squaredDistanceTransform(
      info, [](std::size_t) { return false; },
      [&](int, const std::int64_t* row) {
        ++rows;
        for (int x = 0; x < info.width; ++x)
          ASSERT_EQ(row[x], harmonic_nav::edt::kNoObstacleSquared);
      });
  EXPECT_EQ(rows, static_cast<std::size_t>(info.height));
}

TEST(Edt, OccupancyGridOverloadUsesThreshold) {
  OccupancyGrid map(5, 1, 0.5, 0);
  map(0, 0) = 64;   // below the default threshold 65: free
  map(4, 0) = 65;   // obstacle
  map(2, 0) = -1;   // unknown is not an obstacle here
  const auto dist = harmonic_nav::euclideanDistanceTransform(map);
  EXPECT_FLOAT_EQ(dist(0, 0), 2.0f);
  EXPECT_FLOAT_EQ(dist(2, 0), 1.0f);
  EXPECT_FLOAT_EQ(dist(4, 0), 0.0f);
  const auto dist50 = harmonic_nav::euclideanDistanceTransform(map, 50);
  EXPECT_FLOAT_EQ(dist50(0, 0), 0.0f);
  EXPECT_FLOAT_EQ(dist50(2, 0), 1.0f);
}

TEST(Edt, RejectsOversizedGrid) {
  GridInfo info = makeInfo(harmonic_nav::edt::kMaxSide + 1, 1, 1.0);
  EXPECT_THROW(harmonic_nav::euclideanDistanceTransform(info, [](std::size_t) { return false; }),
               std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Real maps. A minimal P5 reader with map_server's trinary rule (negate 0, occupied_thresh 0.65,
// free_thresh 0.196 as in the maps' YAML files): p = (255 - v) / 255, occupied when p > 0.65.
// Only the obstacle mask matters here; image row 0 is the top, grid row 0 the bottom.
struct Pgm {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;  // rows top first
};

bool readPgm(const std::string& path, Pgm& out) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return false;
  std::string magic;
  f >> magic;
  if (magic != "P5") return false;
  int vals[3];
  for (int& v : vals) {
    f >> std::ws;
    while (f.peek() == '#') {
      std::string line;
      std::getline(f, line);
      f >> std::ws;
    }
    f >> v;
  }
  f.get();  // the single whitespace after maxval
  if (vals[2] != 255) return false;
  out.width = vals[0];
  out.height = vals[1];
  out.pixels.resize(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height));
  f.read(reinterpret_cast<char*>(out.pixels.data()),
         static_cast<std::streamsize>(out.pixels.size()));
  return static_cast<std::size_t>(f.gcount()) == out.pixels.size();
}

std::vector<std::uint8_t> obstacleMask(const Pgm& pgm) {
  std::vector<std::uint8_t> mask(pgm.pixels.size());
  for (int row = 0; row < pgm.height; ++row)
    for (int x = 0; x < pgm.width; ++x) {
      const double p = (255.0 - pgm.pixels[static_cast<std::size_t>(row) * pgm.width + x]) / 255.0;
      mask[static_cast<std::size_t>(pgm.height - 1 - row) * pgm.width + x] = p > 0.65 ? 1 : 0;
    }
  return mask;
}

void checkRealMap(const std::string& rel, int expect_w, int expect_h, std::size_t samples) {
  const std::string path = std::string(HARMONIC_NAV_SOURCE_DIR) + "/maps/" + rel;
  Pgm pgm;
  ASSERT_TRUE(readPgm(path, pgm)) << "cannot read " << path;
  ASSERT_EQ(pgm.width, expect_w);
  ASSERT_EQ(pgm.height, expect_h);
  const GridInfo info = makeInfo(pgm.width, pgm.height, 0.05);
  const auto mask = obstacleMask(pgm);
  const auto obstacles = obstacleCells(info, mask);
  ASSERT_GT(obstacles.size(), 100u) << rel << " has obstacles";
  Grid<std::int32_t> nearest;
  const auto dist = harmonic_nav::euclideanDistanceTransform(
      info, [&](std::size_t i) { return mask[i] != 0; }, &nearest);
  if (samples == 0) {
    for (int y = 0; y < info.height; ++y)
      for (int x = 0; x < info.width; ++x) {
        expectCell(info, obstacles, dist, nearest, x, y, rel);
        if (::testing::Test::HasFatalFailure()) return;
      }
    return;
  }
  std::mt19937 rng(2024);
  std::uniform_int_distribution<std::size_t> pick(0, info.size() - 1);
  float max_seen = 0.0f;
  for (std::size_t s = 0; s < samples; ++s) {
    const Cell c = info.cellOf(pick(rng));
    expectCell(info, obstacles, dist, nearest, c.x, c.y, rel);
    if (::testing::Test::HasFatalFailure()) return;
    max_seen = std::max(max_seen, dist[c]);
  }
  EXPECT_GT(max_seen, 0.5f) << "the sample reaches cells far from walls";
}

TEST(EdtRealMaps, LseArenaExactEverywhere) { checkRealMap("lse_arena/lse_arena.pgm", 80, 60, 0); }
TEST(EdtRealMaps, TurtleBot3ExactEverywhere) {
  checkRealMap("turtlebot3_world/map.pgm", 384, 384, 0);
}
TEST(EdtRealMaps, WillowSampleMatchesBruteForce) {
  checkRealMap("willow_full/willow-full-0.05.pgm", 1165, 945, 3000);
}
TEST(EdtRealMaps, IntelSampleMatchesBruteForce) {
  checkRealMap("intel_lab/intel.pgm", 888, 848, 3000);
}

}  // namespace
