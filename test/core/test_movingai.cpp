// MovingAI .map and .map.scen files: the four benchmark maps of test/data/movingai load with
// the sizes, free counts and problem counts of test/data/SOURCES.md / ../shared/maps/SOURCES.md
// (recounted once with /usr/bin/python3, see kMaps); optimal lengths are checked against an
// independent octile Dijkstra without corner cutting written in this test; bad files give
// InputErrors naming the file, the line and the value.
#include "input_error.hpp"
#include "harmonic_nav/core/movingai.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <string>
#include <sys/stat.h>
#include <utility>
#include <vector>

namespace hn = harmonic_nav;

namespace {

const std::string kData = std::string(HARMONIC_NAV_TEST_DATA) + "/movingai";
const std::string kShared = std::string(HARMONIC_NAV_SHARED_MAPS) + "/movingai";

struct MapCase {
  const char* name;
  int width, height;
  std::size_t free;       // passable cells
  std::size_t problems;   // scenario lines
  const char* version;
  bool old_format;        // map column is a path, ~6 significant digits
  // Recounted with
  //   /usr/bin/python3 -c "L=open('X.map','rb').read().decode().replace('\r','').split('\n');
  //     h=int(L[1].split()[1]); print(sum(c in '.GS' for r in L[4:4+h] for c in r))"
  // and len([l for l in open('X.map.scen').read().split('\n')[1:] if l.strip()]).
};

const MapCase kMaps[] = {
    {"maze512-4-0", 512, 512, 209263, 9730, "1", true},
    {"32room_000", 512, 512, 240671, 1900, "1", true},
    {"den520d", 256, 257, 28178, 888, "1", true},
    {"Boston_0_512", 512, 512, 196725, 1890, "1", false},
};

bool exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

using harmonic_nav_test::expectInputError;

/// Octile distance without corner cutting (a diagonal step needs both orthogonal neighbours
/// free), by Dijkstra on the file's rows: the benchmark's definition of optimal length.
double octileDijkstra(const std::vector<std::string>& rows, int sx, int sy, int gx, int gy) {
  const int h = static_cast<int>(rows.size()), w = static_cast<int>(rows[0].size());
  auto free = [&](int x, int y) {
    if (x < 0 || y < 0 || x >= w || y >= h) return false;
    const char c = rows[y][x];
    return c == '.' || c == 'G' || c == 'S';
  };
  std::vector<double> dist(static_cast<std::size_t>(w) * h,
                           std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> q;
  dist[sy * w + sx] = 0;
  q.push({0.0, sy * w + sx});
  const double r2 = std::sqrt(2.0);
  while (!q.empty()) {
    const auto [d, i] = q.top();
    q.pop();
    if (d > dist[i]) continue;
    const int x = i % w, y = i / w;
    if (x == gx && y == gy) return d;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (!dx && !dy) continue;
        const int nx = x + dx, ny = y + dy;
        if (!free(nx, ny)) continue;
        if (dx && dy && (!free(x + dx, y) || !free(x, y + dy))) continue;
        const double nd = d + (dx && dy ? r2 : 1.0);
        if (nd < dist[ny * w + nx]) {
          dist[ny * w + nx] = nd;
          q.push({nd, ny * w + nx});
        }
      }
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace

TEST(MovingAi, BenchmarkMapsLoadWithSizesAndFreeCounts) {
  for (const MapCase& c : kMaps) {
    SCOPED_TRACE(c.name);
    const hn::MovingAiMap m = hn::loadMovingAiMap(kData + "/" + c.name + ".map");
    EXPECT_EQ(m.name, std::string(c.name) + ".map");
    EXPECT_EQ(m.type, "octile");
    EXPECT_EQ(m.width, c.width);
    EXPECT_EQ(m.height, c.height);
    ASSERT_EQ(m.grid.width(), c.width);
    ASSERT_EQ(m.grid.height(), c.height);
    ASSERT_EQ(m.rows.size(), static_cast<std::size_t>(c.height));
    std::size_t free = 0;
    for (std::int8_t v : m.grid) free += v == hn::occupancy::kFree;
    EXPECT_EQ(free, c.free);
    // Rows are flipped: file (x, y) is grid (x, height - 1 - y); every cell agrees.
    std::size_t mismatches = 0;
    for (int y = 0; y < m.height; ++y)
      for (int x = 0; x < m.width; ++x) {
        const bool passable = hn::MovingAiMap::passable(m.rows[y][x]);
        const hn::Cell cell = m.cellOf(x, y);
        if ((m.grid[cell] == hn::occupancy::kFree) != passable) ++mismatches;
        if (cell != (hn::Cell{x, m.height - 1 - y})) ++mismatches;
      }
    EXPECT_EQ(mismatches, 0u);
  }
}

TEST(MovingAi, ScenarioFilesLoadAndValidateAgainstTheirMaps) {
  for (const MapCase& c : kMaps) {
    SCOPED_TRACE(c.name);
    const hn::MovingAiMap m = hn::loadMovingAiMap(kData + "/" + c.name + ".map");
    const hn::ScenarioFile f = hn::loadScenarios(kData + "/" + c.name + ".map.scen", &m);
    EXPECT_EQ(f.name, std::string(c.name) + ".map.scen");
    EXPECT_EQ(f.version, c.version);
    ASSERT_EQ(f.scenarios.size(), c.problems);
    int prev_bucket = -1;
    for (const hn::Scenario& s : f.scenarios) {
      EXPECT_EQ(s.map, m.name);
      EXPECT_EQ(s.map_width, m.width);
      EXPECT_EQ(s.map_height, m.height);
      EXPECT_GE(s.bucket, prev_bucket);  // sorted by bucket
      prev_bucket = s.bucket;
      EXPECT_EQ(m.grid[s.startCell()], hn::occupancy::kFree) << "line " << s.line;
      EXPECT_EQ(m.grid[s.goalCell()], hn::occupancy::kFree) << "line " << s.line;
      if (!c.old_format) {
        EXPECT_EQ(s.decimals, 8) << "line " << s.line;
      }
    }
    EXPECT_EQ(f.scenarios.front().line, 2);
    EXPECT_EQ(f.scenarios.back().line, static_cast<int>(c.problems) + 1);
  }
}

TEST(MovingAi, FirstAndLastScenarioFieldsOfEachFile) {
  // Copied by eye from the files' first and last lines.
  const hn::ScenarioFile maze = hn::loadScenarios(kData + "/maze512-4-0.map.scen");
  const hn::Scenario& a = maze.scenarios.front();
  EXPECT_EQ(a.bucket, 1);
  EXPECT_EQ(a.map, "maze512-4-0.map");  // basename of maps/mazes/maze512-4-0.map
  EXPECT_EQ(a.start_x, 399);
  EXPECT_EQ(a.start_y, 461);
  EXPECT_EQ(a.goal_x, 403);
  EXPECT_EQ(a.goal_y, 465);
  EXPECT_DOUBLE_EQ(a.optimal_length, 5.65685);
  EXPECT_EQ(a.decimals, 5);
  EXPECT_EQ(maze.scenarios.back().decimals, 1);  // "3892.6"
  const hn::ScenarioFile boston = hn::loadScenarios(kData + "/Boston_0_512.map.scen");
  EXPECT_EQ(boston.scenarios.back().map, "Boston_0_512.map");
  EXPECT_DOUBLE_EQ(boston.scenarios.back().optimal_length, 755.91082153);
  const hn::ScenarioFile den = hn::loadScenarios(kData + "/den520d.map.scen");
  EXPECT_EQ(den.scenarios.front().decimals, 0);  // "2"
}

TEST(MovingAi, OptimalLengthsMatchIndependentDijkstra) {
  // About 12 problems per map spread over all buckets (every k-th line), and the rounding-tie
  // lines of the older files (den520d 588, 641, 686; 32room_000 645, 743, 765), whose printed
  // length is 0.0005 below the true one, and maze512-4-0 7905 and 8055, 0.005006 below.
  for (const MapCase& c : kMaps) {
    SCOPED_TRACE(c.name);
    const hn::MovingAiMap m = hn::loadMovingAiMap(kData + "/" + c.name + ".map");
    const hn::ScenarioFile f = hn::loadScenarios(kData + "/" + c.name + ".map.scen", &m);
    const std::size_t step = f.scenarios.size() / 12;
    std::vector<std::size_t> pick;
    for (std::size_t i = 0; i < f.scenarios.size(); i += step) pick.push_back(i);
    const std::vector<int> ties =
        std::string(c.name) == "den520d"       ? std::vector<int>{588, 641, 686}
        : std::string(c.name) == "32room_000"  ? std::vector<int>{645, 743, 765}
        : std::string(c.name) == "maze512-4-0" ? std::vector<int>{7905, 8055}
                                               : std::vector<int>{};
    for (int line : ties)
      pick.push_back(static_cast<std::size_t>(line - 2));  // line 2 is scenario 0
    for (const std::size_t i : pick) {
      const hn::Scenario& s = f.scenarios[i];
      const double d = octileDijkstra(m.rows, s.start_x, s.start_y, s.goal_x, s.goal_y);
      EXPECT_TRUE(s.lengthMatches(d)) << "line " << s.line << ": file " << s.optimal_length
                                      << ", Dijkstra " << d;
      // One wrong straight step more is always rejected.
      EXPECT_FALSE(s.lengthMatches(d + 1.0)) << "line " << s.line;
      EXPECT_FALSE(s.lengthMatches(d + (std::sqrt(2.0) - 1.0))) << "line " << s.line;
    }
  }
}

TEST(MovingAi, LengthToleranceFollowsPrintedDigits) {
  hn::Scenario s;
  s.optimal_length = 3836.26;  // older file, 2 decimals: 0.005 + 1e-6 * 3836 = 0.0088
  s.decimals = 2;
  EXPECT_TRUE(s.lengthMatches(3836.2649));
  EXPECT_TRUE(s.lengthMatches(3836.2551));
  EXPECT_TRUE(s.lengthMatches(3836.2687));
  EXPECT_FALSE(s.lengthMatches(3836.2690));
  EXPECT_FALSE(s.lengthMatches(3836.25));
  s.optimal_length = 5.65685;  // older, 5 decimals: 4 sqrt(2) = 5.656854...; 0.005 absolute
  s.decimals = 5;
  EXPECT_TRUE(s.lengthMatches(4 * std::sqrt(2.0)));
  EXPECT_TRUE(s.lengthMatches(5.6618));
  EXPECT_FALSE(s.lengthMatches(5.6620));
  s.optimal_length = 235.764;  // den520d line 588: the true length 100 + 96 sqrt 2 = 235.764502
  s.decimals = 3;
  EXPECT_TRUE(s.lengthMatches(100 + 96 * std::sqrt(2.0)));
  EXPECT_FALSE(s.lengthMatches(235.770));
  s.optimal_length = 3166.91;  // maze512-4-0 line 7905: true length 3166.915006, 0.005006 off
  s.decimals = 2;
  EXPECT_TRUE(s.lengthMatches(3166.915006));
  EXPECT_FALSE(s.lengthMatches(3166.925));
  s.optimal_length = 2;  // older file's "%g" of 2.00000
  s.decimals = 0;
  EXPECT_TRUE(s.lengthMatches(2.004));
  EXPECT_FALSE(s.lengthMatches(2.006));
  EXPECT_FALSE(s.lengthMatches(1 + std::sqrt(2.0) - 0.5));
  s.optimal_length = 12345.6;  // older, >= 10,000: half a unit of the 6th digit = 0.05 (+ 0.012)
  s.decimals = 1;
  EXPECT_TRUE(s.lengthMatches(12345.66));
  EXPECT_FALSE(s.lengthMatches(12345.67));
  s.optimal_length = 1.0;  // newer file, 8 decimals: 1e-6 relative
  s.decimals = 8;
  EXPECT_TRUE(s.lengthMatches(1.0000009));
  EXPECT_FALSE(s.lengthMatches(1.000002));
  s.optimal_length = 755.91082153;
  EXPECT_TRUE(s.lengthMatches(755.9115));
  EXPECT_FALSE(s.lengthMatches(755.9120));
  EXPECT_FALSE(s.lengthMatches(std::nan("")));
  EXPECT_FALSE(s.lengthMatches(std::numeric_limits<double>::infinity()));
}

TEST(MovingAi, SharedCopiesAreTheSameFiles) {
  if (!exists(kShared)) GTEST_SKIP() << "../shared/maps is absent (" << kShared << "); skipped";
  for (const MapCase& c : kMaps) {
    SCOPED_TRACE(c.name);
    const std::string path = kShared + "/" + c.name + ".map";
    if (!exists(path)) continue;
    EXPECT_EQ(hn::loadMovingAiMap(path).grid.data(),
              hn::loadMovingAiMap(kData + "/" + c.name + ".map").grid.data());
  }
}

// ------------------------------------------------------------------------------------------

TEST(MovingAiParse, SmallMapCrlfAndPassableCharacters) {
  const std::string text = "type octile\r\nheight 3\r\nwidth 4\r\nmap\r\n.GST\r\n@.OW\r\n....\r\n";
  const hn::MovingAiMap m = hn::parseMovingAiMap(text, "dir/small.map");
  EXPECT_EQ(m.name, "small.map");
  ASSERT_EQ(m.width, 4);
  ASSERT_EQ(m.height, 3);
  EXPECT_EQ(m.rows[0], ".GST");
  // file row 0 is grid row 2
  const std::vector<int> top = {0, 0, 0, 100}, mid = {100, 0, 100, 100}, bottom = {0, 0, 0, 0};
  for (int x = 0; x < 4; ++x) {
    EXPECT_EQ(m.grid(x, 2), top[x]) << x;
    EXPECT_EQ(m.grid(x, 1), mid[x]) << x;
    EXPECT_EQ(m.grid(x, 0), bottom[x]) << x;
  }
  EXPECT_EQ(m.cellOf(3, 0), (hn::Cell{3, 2}));
}

TEST(MovingAiParse, ErrorsNameFileLineAndValue) {
  expectInputError(
      [] { hn::parseMovingAiMap("type octile\nheight 2\nwidth 3\nmap\n...\n....\n", "r.map"); },
      {"r.map", "line 6", "map row 1 has length 4, expected 3"});
  expectInputError(
      [] { hn::parseMovingAiMap("type octile\nheight 3\nwidth 3\nmap\n...\n...\n", "short.map"); },
      {"short.map", "2 map rows", "height 3"});
  expectInputError(
      [] { hn::parseMovingAiMap("type octile\nheight 1\nwidth 3\nmap\n...\n...\n", "long.map"); },
      {"long.map", "line 6", "more map rows"});
  expectInputError([] { hn::parseMovingAiMap("type hex\nheight 1\nwidth 1\nmap\n.\n", "t.map"); },
                   {"t.map", "line 1", "'hex'"});
  expectInputError(
      [] { hn::parseMovingAiMap("type octile\nheight -4\nwidth 1\nmap\n.\n", "h.map"); },
      {"h.map", "line 2", "'-4'"});
  expectInputError(
      [] { hn::parseMovingAiMap("type octile\nheight 1\nwidth x1\nmap\n.\n", "w.map"); },
      {"w.map", "line 3", "'x1'"});
  expectInputError([] { hn::parseMovingAiMap("type octile\nheight 1\nwidth 1\n", "nomap.map"); },
                   {"nomap.map", "'map' line"});
  expectInputError([] { hn::parseMovingAiMap("type octile\nwidth 1\nmap\n.\n", "noh.map"); },
                   {"noh.map", "height"});
  expectInputError([] { hn::parseMovingAiMap("", "empty.map"); }, {"empty.map"});
  expectInputError([] { hn::loadMovingAiMap(kData + "/no_such.map"); },
                   {"no_such.map", "cannot open"});
  expectInputError([] { hn::loadMovingAiMap(kData); }, {"movingai", "directory"});
}

TEST(MovingAiParse, ScenarioErrors) {
  const hn::MovingAiMap m =
      hn::parseMovingAiMap("type octile\nheight 2\nwidth 3\nmap\n..@\n...\n", "tiny.map");
  const std::string head = "version 1\n";
  // A good line (older style path, 6 significant digits) and one in the newer style.
  const hn::ScenarioFile ok = hn::parseScenarios(
      head +
          "0\tmaps/x/"
          "tiny.map\t3\t2\t0\t0\t2\t1\t2.41421\n0\ttiny.map\t3\t2\t0\t1\t1\t0\t1.41421356\n",
      "tiny.map.scen", &m);
  ASSERT_EQ(ok.scenarios.size(), 2u);
  EXPECT_EQ(ok.scenarios[0].map, "tiny.map");
  EXPECT_EQ(ok.scenarios[0].decimals, 5);
  EXPECT_EQ(ok.scenarios[1].decimals, 8);
  EXPECT_EQ(ok.scenarios[0].goalCell(), (hn::Cell{2, 0}));

  expectInputError(
      [&] { hn::parseScenarios(head + "0\tother.map\t3\t2\t0\t0\t1\t1\t1.41421\n", "s.scen", &m); },
      {"s.scen", "line 2", "other.map", "tiny.map"});
  expectInputError(
      [&] { hn::parseScenarios(head + "0\ttiny.map\t3\t2\t0\t0\t3\t1\t3\n", "s.scen", &m); },
      {"s.scen", "line 2", "goal (3, 1)", "outside"});
  expectInputError(
      [&] { hn::parseScenarios(head + "0\ttiny.map\t3\t2\t0\t-1\t1\t1\t3\n", "s.scen"); },
      {"s.scen", "line 2", "start (0, -1)", "outside"});
  expectInputError(
      [&] { hn::parseScenarios(head + "0\ttiny.map\t3\t2\t2\t0\t1\t1\t1\n", "s.scen", &m); },
      {"s.scen", "line 2", "start (2, 0)", "blocked"});
  expectInputError(
      [&] { hn::parseScenarios(head + "0\ttiny.map\t4\t2\t0\t0\t1\t1\t1\n", "s.scen", &m); },
      {"s.scen", "line 2", "4 x 2", "3 x 2"});
  expectInputError([&] { hn::parseScenarios(head + "0\ttiny.map\t3\t2\t0\t0\t1\n", "s.scen"); },
                   {"s.scen", "line 2", "9 tab-separated columns", "got 7"});
  expectInputError(
      [&] { hn::parseScenarios(head + "0\ttiny.map\t3\t2\tzero\t0\t1\t1\t1\n", "s.scen"); },
      {"s.scen", "line 2", "start x", "'zero'"});
  expectInputError(
      [&] { hn::parseScenarios(head + "0\ttiny.map\t3\t2\t0\t0\t1\t1\tlong\n", "s.scen"); },
      {"s.scen", "line 2", "optimal length", "'long'"});
  expectInputError([&] { hn::parseScenarios("versio 1\n", "v.scen"); },
                   {"v.scen", "line 1", "version"});
  expectInputError([&] { hn::parseScenarios("", "e.scen"); }, {"e.scen", "empty"});
  expectInputError([] { hn::loadScenarios(kData + "/no_such.map.scen"); },
                   {"no_such.map.scen", "cannot open"});
}
