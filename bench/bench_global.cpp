// bench_global: the whole-map Dijkstra potential plus path extraction (what navfn does per
// plan) on two maps:
//   - Willow Garage (maps/willow_full, 1165 x 945 at 5 cm), C-space grown by a robot radius of
//     0.2 m (CSpaceOptions defaults), uniform octile costs on the free cells;
//   - a 1024 x 1024 maze with 8-cell corridors and 8-cell walls (64 x 64 maze cells), made
//     here by a recursive backtracker with a seeded std::mt19937 (seed 42).
// For each: the median of N runs (default 15, argv[1]) of
//   reference: a plain binary-heap Dijkstra (std::priority_queue, bounds-checked neighbours)
//              written below, and steepest descent on its field;
//   project:   planning::GridSearch (padded grid, Dinitz bucket queue): mask refresh +
//              potential + descend (buffers allocated once per map, as navfn does), and the
//              same with a float field (GridSearchF);
// and the ratio, the cell expansions per second, and A* on the same start-goal pair. The ROS
// navfn figures quoted by issue 4 (about 26 ms Willow, 39 ms maze on these machines) are
// printed for comparison; they are not measured here.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <queue>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <time.h>

#include "harmonic_nav/core/cspace.hpp"
#include "harmonic_nav/core/map_io.hpp"
#include "harmonic_nav/core/planning/dijkstra.hpp"

namespace hn = harmonic_nav;
namespace pl = harmonic_nav::planning;

namespace {

using Clock = std::chrono::steady_clock;

// CPU time of this thread [ms]: unlike wall time it does not count the time the thread waits
// for a core, so it stays meaningful on a loaded machine.
double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// ---- The reference: a plain binary-heap Dijkstra, whole map, then descent. ----------------
struct Reference {
  std::vector<double> dist;
  std::size_t settled = 0;
};

Reference referenceDijkstra(const hn::Grid<std::uint8_t>& m, const hn::Cell& src) {
  const double inf = std::numeric_limits<double>::infinity();
  const int w = m.width(), h = m.height();
  Reference r;
  r.dist.assign(m.size(), inf);
  std::vector<std::uint8_t> done(m.size(), 0);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  const int s = static_cast<int>(m.index(src));
  r.dist[s] = 0.0;
  open.push({0.0, s});
  auto freeAt = [&](int x, int y) { return x >= 0 && y >= 0 && x < w && y < h && m(x, y); };
  while (!open.empty()) {
    const auto [d, c] = open.top();
    open.pop();
    if (done[c]) continue;
    done[c] = 1;
    ++r.settled;
    const int x = c % w, y = c / w;
    for (int k = 0; k < 8; ++k) {
      const int dx = hn::kNeighbourDx[k], dy = hn::kNeighbourDy[k];
      if (!freeAt(x + dx, y + dy)) continue;
      if (dx != 0 && dy != 0 && !(freeAt(x + dx, y) && freeAt(x, y + dy))) continue;
      const int n = c + dy * w + dx;
      const double nd = d + (k < 4 ? 1.0 : pl::kSqrt2);
      if (nd < r.dist[n]) {
        r.dist[n] = nd;
        open.push({nd, n});
      }
    }
  }
  return r;
}

std::vector<hn::Cell> referenceDescend(const hn::Grid<std::uint8_t>& m, const std::vector<double>& dist,
                                       hn::Cell c) {
  std::vector<hn::Cell> path{c};
  const int w = m.width(), h = m.height();
  auto freeAt = [&](int x, int y) { return x >= 0 && y >= 0 && x < w && y < h && m(x, y); };
  while (dist[m.index(c)] > 0.0 && path.size() <= m.size()) {
    double best = std::numeric_limits<double>::infinity();
    hn::Cell bn = c;
    for (int k = 0; k < 8; ++k) {
      const int dx = hn::kNeighbourDx[k], dy = hn::kNeighbourDy[k];
      if (!freeAt(c.x + dx, c.y + dy)) continue;
      if (dx != 0 && dy != 0 && !(freeAt(c.x + dx, c.y) && freeAt(c.x, c.y + dy))) continue;
      const double v = dist[m.index(c.x + dx, c.y + dy)] + (k < 4 ? 1.0 : pl::kSqrt2);
      if (v < best) {
        best = v;
        bn = hn::Cell{c.x + dx, c.y + dy};
      }
    }
    if (bn == c) break;
    c = bn;
    path.push_back(c);
  }
  return path;
}

// ---- The maze. ---------------------------------------------------------------------------
hn::Grid<std::uint8_t> makeMaze(int cells, int corridor, int wall, unsigned seed) {
  const int pitch = corridor + wall, side = cells * pitch;
  hn::Grid<std::uint8_t> m(side, side, 0.05, 0);
  std::vector<std::uint8_t> seen(static_cast<std::size_t>(cells) * cells, 0);
  std::mt19937 rng(seed);
  auto carve = [&](int x0, int y0, int wdt, int hgt) {
    for (int y = y0; y < y0 + hgt; ++y)
      for (int x = x0; x < x0 + wdt; ++x) m(x, y) = 1;
  };
  std::vector<std::pair<int, int>> stack{{0, 0}};
  seen[0] = 1;
  carve(0, 0, corridor, corridor);
  const int dx[4] = {1, 0, -1, 0}, dy[4] = {0, 1, 0, -1};
  while (!stack.empty()) {
    const auto [cx, cy] = stack.back();
    int options[4], n = 0;
    for (int k = 0; k < 4; ++k) {
      const int nx = cx + dx[k], ny = cy + dy[k];
      if (nx >= 0 && ny >= 0 && nx < cells && ny < cells && !seen[static_cast<std::size_t>(ny) * cells + nx])
        options[n++] = k;
    }
    if (n == 0) {
      stack.pop_back();
      continue;
    }
    const int k = options[std::uniform_int_distribution<int>(0, n - 1)(rng)];
    const int nx = cx + dx[k], ny = cy + dy[k];
    seen[static_cast<std::size_t>(ny) * cells + nx] = 1;
    carve(nx * pitch, ny * pitch, corridor, corridor);
    // The passage through the wall between the two maze cells.
    carve(std::min(cx, nx) * pitch + (dx[k] != 0 ? corridor : 0), std::min(cy, ny) * pitch + (dy[k] != 0 ? corridor : 0),
          dx[k] != 0 ? wall : corridor, dy[k] != 0 ? wall : corridor);
    stack.push_back({nx, ny});
  }
  return m;
}

void runCase(const char* name, const hn::Grid<std::uint8_t>& mask, const hn::Cell& goal, int runs,
             double navfn_ms) {
  // Start: the reachable cell farthest from the goal (found once, outside the timing).
  hn::Cell start = goal;
  {
    pl::GridSearch gs(mask);
    gs.potential(goal);
    for (int y = 0; y < mask.height(); ++y)
      for (int x = 0; x < mask.width(); ++x) {
        const double d = gs.distance(hn::Cell{x, y});
        if (d < pl::GridSearch::kInf && d > gs.distance(start)) start = hn::Cell{x, y};
      }
  }
  std::size_t free_cells = 0;
  for (auto v : mask) free_cells += v != 0;
  std::vector<double> t_ref, t_our, t_search, t_astar, c_ref, c_our, c_search, c_astar, t_f, c_f, t_new, c_new;
  double f_len = 0.0;
  for (int r = 0; r < 3; ++r) {  // construction (padded grid, buffers): once per map
    const auto t0 = Clock::now();
    const double c0 = threadCpuMs();
    pl::GridSearch g(mask);
    t_new.push_back(pl::msSince(t0));
    c_new.push_back(threadCpuMs() - c0);
  }
  pl::GridSearch gs(mask);
  pl::GridSearchF gsf(mask);
  std::size_t ref_settled = 0, our_settled = 0, astar_exp = 0;
  double ref_len = 0.0, our_len = 0.0, astar_len = 0.0;
  for (int r = 0; r < runs; ++r) {
    auto t0 = Clock::now();
    double c0 = threadCpuMs();
    const Reference ref = referenceDijkstra(mask, goal);
    const std::vector<hn::Cell> rp = referenceDescend(mask, ref.dist, start);
    t_ref.push_back(pl::msSince(t0));
    c_ref.push_back(threadCpuMs() - c0);
    ref_settled = ref.settled;
    ref_len = pl::pathLength(rp);

    // Per plan: refresh the mask (a costmap update), whole-map potential, descent. The
    // buffers are allocated once per map size (as navfn does), in the constructor.
    t0 = Clock::now();
    c0 = threadCpuMs();
    gs.updateMask(mask);
    const auto t1 = Clock::now();
    const double c1 = threadCpuMs();
    our_settled = gs.potential(goal);
    const std::vector<hn::Cell> op = gs.descend(start);
    t_our.push_back(pl::msSince(t0));
    c_our.push_back(threadCpuMs() - c0);
    t_search.push_back(pl::msSince(t1));
    c_search.push_back(threadCpuMs() - c1);
    our_len = pl::pathLength(op);

    t0 = Clock::now();
    c0 = threadCpuMs();
    gsf.updateMask(mask);
    gsf.potential(goal);
    const std::vector<hn::Cell> fp = gsf.descend(start);
    t_f.push_back(pl::msSince(t0));
    c_f.push_back(threadCpuMs() - c0);
    f_len = pl::pathLength(fp);

    t0 = Clock::now();
    c0 = threadCpuMs();
    const pl::GridPlan ap = gs.astar(start, goal);
    t_astar.push_back(pl::msSince(t0));
    c_astar.push_back(threadCpuMs() - c0);
    astar_exp = ap.expansions;
    astar_len = ap.length;
  }
  const double mr = median(t_ref), mo = median(t_our), ms = median(t_search), ma = median(t_astar);
  const double cr = median(c_ref), co = median(c_our), cs = median(c_search), ca = median(c_astar);
  std::printf("\n%s: %d x %d, %zu free cells, start (%d, %d) goal (%d, %d), %d runs (medians; wall ms / thread CPU ms)\n",
              name, mask.width(), mask.height(), free_cells, start.x, start.y, goal.x, goal.y, runs);
  std::printf("  reference binary-heap Dijkstra + descent: %8.2f / %8.2f ms  %9zu cells settled  %6.1f M cells/s (CPU)  path %.3f cells\n",
              mr, cr, ref_settled, ref_settled / cr / 1e3, ref_len);
  std::printf("  GridSearch (bucket queue)       + descent: %8.2f / %8.2f ms  %9zu cells settled  %6.1f M cells/s (CPU)  path %.3f cells\n",
              mo, co, our_settled, our_settled / co / 1e3, our_len);
  std::vector<double> t_refresh(t_our.size()), c_refresh(c_our.size());
  for (std::size_t i = 0; i < t_our.size(); ++i) {
    t_refresh[i] = t_our[i] - t_search[i];
    c_refresh[i] = c_our[i] - c_search[i];
  }
  std::printf("    of which mask refresh %.2f / %.2f ms, potential + descent %.2f / %.2f ms; construction once per map %.2f / %.2f ms\n",
              median(t_refresh), median(c_refresh), ms, cs, median(t_new), median(c_new));
  std::printf("  GridSearchF (float field)       + descent: %8.2f / %8.2f ms  %6.1f M cells/s (CPU)  path %.3f cells\n",
              median(t_f), median(c_f), our_settled / median(c_f) / 1e3, f_len);
  std::printf("  speed-up over the reference: %.2fx wall, %.2fx CPU;  navfn's quoted %.0f ms / our CPU time: %.2fx (target >= 2x)\n",
              mr / mo, cr / co, navfn_ms, navfn_ms / co);
  std::printf("  float field: %.2fx CPU over the reference; navfn's %.0f ms / its CPU time: %.2fx\n", cr / median(c_f), navfn_ms,
              navfn_ms / median(c_f));
  std::printf("  A* start->goal on the same grid: %.2f / %.2f ms, %zu expansions, path %.3f cells\n", ma, ca, astar_exp, astar_len);
  if (std::fabs(ref_len - our_len) > 1e-6 || std::fabs(astar_len - our_len) > 1e-6)
    std::printf("  WARNING: path lengths differ\n");
}

}  // namespace

int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 15;
  const std::string yaml = std::string(HARMONIC_NAV_SOURCE_DIR) + "/maps/willow_full/willow-full-0.05.yaml";
  const hn::LoadedMap lm = hn::loadMap(yaml);
  hn::CSpaceOptions co;  // robot_radius 0.2 m
  const hn::CSpace cs = hn::buildCSpace(lm.grid, co);
  const hn::Grid<std::uint8_t> wmask = pl::maskFromCSpace(cs);
  // Goal: the free cell of largest clearance (a point in the main free space).
  hn::Cell wgoal{0, 0};
  for (int y = 0; y < wmask.height(); ++y)
    for (int x = 0; x < wmask.width(); ++x)
      if (wmask(x, y) && cs.clearance(x, y) > cs.clearance[wgoal]) wgoal = hn::Cell{x, y};
  std::printf("bench_global: whole-map Dijkstra potential + path extraction (robot radius %.2f m on Willow)\n",
              co.robot_radius);
  runCase("willow_full (C-space, r = 0.2 m)", wmask, wgoal, runs, 26.0);
  const hn::Grid<std::uint8_t> maze = makeMaze(64, 8, 8, 42);
  runCase("maze 1024 x 1024, 8-cell corridors (seed 42)", maze, hn::Cell{0, 0}, runs, 39.0);
  return 0;
}
