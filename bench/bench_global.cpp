// bench_global: the project's grid planners against the peer, ros-planning/navigation's navfn
// and global_planner (noetic-devel 9ad644198e13), measured in the same run.
//
//   bench_global [--runs N | N] [--peer-src DIR] [--peer-build DIR] [--harmonic]
//                [--harmonic-runs N] [--samples N] [--cases willow,willow_query,willow2x,...]
//
// --harmonic: also the project's harmonic field (harmonic::HarmonicSolver) on the same grid with
// navfn's goal, in the first --harmonic-runs rounds (default 3): the fast usable field and the
// converged field (sound stop rule) with the uniform multigrid, FGMRES(8) and the quadtree
// kernel, each with its CPU ratio to navfn, cycles, residual, certificate and the sampled
// valid-descent fraction (--samples cells, default 2000; see HarmonicSeries below).
// --cases: the inputs to run (default all: willow, willow_query, willow2x, maze1024, maze512x2).
//
// --peer-src DIR: a checkout (or `git archive`) of ros-planning/navigation holding navfn/ and
// global_planner/. Their sources navfn/src/navfn.cpp and global_planner/src/{dijkstra, astar,
// quadratic_calculator, gradient_path}.cpp are compiled here at run time (-O2, with the compiler
// that built this program) into a shared library together with bench/peer_shim/ (no-op ROS
// logging, the costmap_2d constants, a stand-in planner_core.h, and peer_api.cpp, a C interface
// doing what one makePlan() of the ROS wrappers does), in --peer-build (default DIR/
// harmonic_nav_peer_build), and loaded with dlopen. Without --peer-src the program says so and
// prints the project's figures alone. The peer's code is never copied into this repository.
//
// Inputs (the same binary grid for every planner; peer costmap: 0 free, 254 lethal):
//   - willow: maps/willow_full (1165 x 945, 5 cm), C-space grown by 0.2 m (CSpaceOptions);
//   - willow 2x: that C-space mask upsampled 2 x 2 (2330 x 1890);
//   - maze 1024: a 1024 x 1024 maze with 8-cell corridors and walls (recursive backtracker,
//     std::mt19937 seed 42; the maze of issue 16's table);
//   - maze512-4-0 2x: the MovingAI maze (test/data/movingai) upsampled 2 x 2 (1024 x 1024).
// Query: an approximate diameter (from a seed cell the farthest reachable cell a, from a the
// farthest b; octile distance); start a, goal b. On Willow also the query of the docs' tables,
// (39, 225) -> (1116, 215). The map's outermost cells are blocked for all planners (the peer
// treats them as obstacles).
// Per round (N rounds, default 15, the planners alternating within each round): navfn
// (Dijkstra from the goal until the start, gradient path), global_planner Dijkstra and A*
// (planner_core defaults), project Dijkstra (GridSearch::dijkstra, early exit at the goal, path
// by descent; and GridSearchF, its float field, as navfn's), project A* (optimal), project weighted
// A* (weight 1.5). Medians of wall time and thread CPU time; ratios (of the CPU times: the
// machine is shared) against the peer from the same rounds. Last, per map, the allocation effect
// (issue 16 item 4): the project's Dijkstra and A* with a new GridSearch per solve against one kept
// across solves: minor page faults per solve (getrusage) and the spread of the times (min, median,
// max).
#include <dlfcn.h>
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "harmonic_nav/core/cspace.hpp"
#include "harmonic_nav/core/harmonic/descent.hpp"
#include "harmonic_nav/core/harmonic/solver.hpp"
#include "harmonic_nav/core/map_io.hpp"
#include "harmonic_nav/core/movingai.hpp"
#include "harmonic_nav/core/planning/dijkstra.hpp"

namespace hn = harmonic_nav;
namespace pl = harmonic_nav::planning;
namespace hh = harmonic_nav::harmonic;

namespace {

using Clock = std::chrono::steady_clock;

double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

long minorFaults() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_minflt;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// ---- The peer, compiled and loaded at run time. -------------------------------------------
struct Peer {
  using NavfnFn = int (*)(const unsigned char*, int, int, int, int, int, int, double*);
  using GpFn = int (*)(const unsigned char*, int, int, int, int, int, int, int, double*);
  NavfnFn navfn = nullptr;
  GpFn global_planner = nullptr;
  bool ok() const { return navfn && global_planner; }
};

Peer loadPeer(const std::string& src, std::string build) {
  Peer p;
  if (build.empty()) build = src + "/harmonic_nav_peer_build";
  const std::string shim = std::string(HARMONIC_NAV_SOURCE_DIR) + "/bench/peer_shim";
  const std::string lib = build + "/libharmonic_nav_peer.so";
  const std::string gp = src + "/global_planner/src/";
  const std::string cmd = "mkdir -p '" + build + "' && " + HARMONIC_NAV_CXX +
                          " -O2 -std=c++14 -shared -fPIC -w" + " -I'" + shim + "/include' -I'" +
                          src + "/navfn/include' -I'" + src + "/global_planner/include' '" + src +
                          "/navfn/src/navfn.cpp' '" + gp + "dijkstra.cpp' '" + gp + "astar.cpp' '" +
                          gp + "quadratic_calculator.cpp' '" + gp + "gradient_path.cpp' '" + shim +
                          "/peer_api.cpp' -o '" + lib + "'";
  std::printf("peer: compiling navfn and global_planner from %s\n  %s\n", src.c_str(), cmd.c_str());
  std::fflush(stdout);
  if (std::system(cmd.c_str()) != 0) {
    std::printf("peer: the compilation failed; project figures only\n");
    return p;
  }
  void* h = dlopen(lib.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!h) {
    std::printf("peer: dlopen failed (%s); project figures only\n", dlerror());
    return p;
  }
  p.navfn = reinterpret_cast<Peer::NavfnFn>(dlsym(h, "peer_navfn_plan"));
  p.global_planner = reinterpret_cast<Peer::GpFn>(dlsym(h, "peer_global_planner_plan"));
  if (!p.ok()) std::printf("peer: symbols missing in %s; project figures only\n", lib.c_str());
  return p;
}

// ---- Inputs. ------------------------------------------------------------------------------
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
      if (nx >= 0 && ny >= 0 && nx < cells && ny < cells &&
          !seen[static_cast<std::size_t>(ny) * cells + nx])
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
    carve(std::min(cx, nx) * pitch + (dx[k] != 0 ? corridor : 0),
          std::min(cy, ny) * pitch + (dy[k] != 0 ? corridor : 0), dx[k] != 0 ? wall : corridor,
          dy[k] != 0 ? wall : corridor);
    stack.push_back({nx, ny});
  }
  return m;
}

hn::Grid<std::uint8_t> upsample2(const hn::Grid<std::uint8_t>& m) {
  hn::Grid<std::uint8_t> u(2 * m.width(), 2 * m.height(), m.info().resolution / 2, 0);
  for (int y = 0; y < u.height(); ++y)
    for (int x = 0; x < u.width(); ++x) u(x, y) = m(x / 2, y / 2);
  return u;
}

hn::Cell farthest(const hn::Grid<std::uint8_t>& mask, hn::Cell from) {
  for (std::size_t i = 0; !mask(from.x, from.y) && i < mask.size();
       ++i)  // a blocked seed: the first free cell
    from = hn::Cell{static_cast<int>(i % mask.width()), static_cast<int>(i / mask.width())};
  pl::GridSearch gs(mask);
  gs.potential(from);
  hn::Cell best = from;
  for (int y = 0; y < mask.height(); ++y)
    for (int x = 0; x < mask.width(); ++x) {
      const double d = gs.distance(hn::Cell{x, y});
      if (d < pl::GridSearch::kInf && d > gs.distance(best)) best = hn::Cell{x, y};
    }
  return best;
}

// ---- Timing. ------------------------------------------------------------------------------
struct Series {
  explicit Series(std::string n) : name(std::move(n)) {}
  std::string name;
  std::vector<double> wall, cpu;
  double length = 0.0;
  std::size_t expansions = 0;
  bool found = false;
};

template <class F>
void timeOnce(Series& s, F&& f) {
  const auto t0 = Clock::now();
  const double c0 = threadCpuMs();
  f(s);
  s.cpu.push_back(threadCpuMs() - c0);
  s.wall.push_back(pl::msSince(t0));
}

// ---- The project's harmonic field on the same grid (--harmonic). ----------------------------
// Variants: the usable field alone (InitialGuess::kFastDistance, no refinement: the CLI's
// --guess fast_distance --time-budget-ms 0) and the converged field by the sound stop rule
// (StopRule::kDescent: relative residual <= 1e-6 and the descent certificate) with the default
// multigrid (W-cycles), with FGMRES(8) around the cycle (mg_krylov 8) and with the quadtree
// kernel. Timed: construction + solve() + logField() (the field handed to the follower), thread
// CPU (construction and solve() also apart). Untimed, after the last round: certificate() (fast field), the valid-descent fraction of
// the follower over --samples sampled goal-connected cells, the follower's path from the start.
struct HarmonicSeries : Series {
  HarmonicSeries(std::string n, hh::SolverOptions o, bool fast_field)
      : Series(std::move(n)), opt(o), fast(fast_field) {}
  hh::SolverOptions opt;
  bool fast = false;
  hh::SolveResult result;
  std::size_t unknowns = 0, leaves = 0;
  std::vector<double> construct_cpu, solve_cpu;  // [ms] thread CPU of the two parts
  hn::Grid<double> logu;
};

std::vector<HarmonicSeries> harmonicVariants() {
  std::vector<HarmonicSeries> v;
  hh::SolverOptions fast;
  fast.initial_guess = hh::InitialGuess::kFastDistance;
  hh::SolverOptions mg;     // defaults: scaled storage, multigrid W-cycle, kDescent, residual 1e-6
  mg.max_iterations = 300;  // the CLI's cap (a stalled solve shows as not converged)
  hh::SolverOptions kr = mg;
  kr.mg_krylov = 8;
  hh::SolverOptions qt = mg;
  qt.kernel = hh::Kernel::kQuadtree;
  v.emplace_back("harmonic fast field (no refinement)", fast, true);
  v.emplace_back("harmonic converged, multigrid", mg, false);
  v.emplace_back("harmonic converged, multigrid+FGMRES(8)", kr, false);
  v.emplace_back("harmonic converged, quadtree kernel", qt, false);
  return v;
}

void timeHarmonic(HarmonicSeries& h, const hn::Grid<std::uint8_t>& cls, const hn::Cell& goal) {
  h.logu = hn::Grid<double>();  // the previous round's field freed outside the timing
  std::unique_ptr<hh::HarmonicSolver> solver;
  timeOnce(h, [&](Series&) {
    const double c0 = threadCpuMs();
    solver = std::make_unique<hh::HarmonicSolver>(cls, goal, h.opt);
    const double c1 = threadCpuMs();
    if (!h.fast) h.result = solver->solve();
    const double c2 = threadCpuMs();
    h.logu = solver->logField();
    h.construct_cpu.push_back(c1 - c0);
    h.solve_cpu.push_back(c2 - c1);
  });
  if (h.fast) h.result = solver->certificate();  // certified by construction; checked here
  h.found = h.fast ? h.result.descent_certified && h.result.unreached == 0 : h.result.converged();
  h.unknowns = solver->unknowns();
  h.leaves = solver->leaves();
  solver.reset();  // freed outside the timing
}

void printHarmonic(std::vector<HarmonicSeries>& hs, const hn::Grid<std::uint8_t>& cls,
                   const hn::Cell& start, const hn::Cell& goal, int hruns, int runs, long samples,
                   double nav_c, double nav_len) {
  std::printf(
      "  harmonic field, same grid and goal as navfn (first %d of the %d rounds; construction + "
      "solve + logField, medians;\n  ratio: CPU median against navfn's CPU median of all %d "
      "rounds; valid descent over %ld sampled cells, untimed):\n",
      hruns, runs, runs, samples);
  for (HarmonicSeries& h : hs) {
    if (h.cpu.empty()) continue;
    const double w = median(h.wall), c = median(h.cpu);
    hh::ValidDescentOptions vo;
    vo.samples = samples;
    vo.threads = 2;
    const hh::ValidDescentResult vd = hh::validDescent(h.logu, cls, goal, vo);
    const hh::DescentResult path =
        hh::followGradient(h.logu, goal, hh::Point2{start.x + 0.5, start.y + 0.5});
    std::printf("  %-40s %8.2f / %8.2f ms", h.name.c_str(), w, c);
    if (nav_c > 0) std::printf("  CPU ratio %6.2fx navfn", c / nav_c);
    std::printf(" (construction %.1f + solve %.1f ms CPU)", median(h.construct_cpu),
                median(h.solve_cpu));
    if (h.fast)
      std::printf("  no cycles, residual -, ");
    else
      std::printf("  %3d cycles (%s), residual %.2e, ", h.result.iterations,
                  hh::toString(h.result.status), h.result.residual);
    std::printf("%s (unreached %zu, no descent %zu), %zu unknowns",
                h.result.descent_certified ? "certified" : "NOT certified", h.result.unreached,
                h.result.no_descent, h.unknowns);
    if (h.leaves) std::printf(" (%zu leaves)", h.leaves);
    std::printf(", valid descent %.6f (pure %.6f) of %zu, follower path %.1f cells%s",
                vd.fraction(), vd.pureFraction(), vd.cells_tested, path.length,
                path.reached() ? "" : " (NOT reached)");
    if (nav_len > 0) std::printf(" (%.3fx navfn's)", path.length / nav_len);
    std::printf("\n");
  }
}

struct Config {
  int runs = 15;
  int harmonic_runs = 0;  // 0: no harmonic rows
  long samples = 2000;
  Peer peer;
};

// start, goal: given, or (x < 0) the approximate diameter from `seed`.
void runCase(const char* name, hn::Grid<std::uint8_t> mask, const hn::Cell& seed, const Config& cfg,
             hn::Cell start = {-1, -1}, hn::Cell goal = {-1, -1}) {
  // The peer treats the map's outermost cells as obstacles (navfn's setCostmap,
  // global_planner's outlineMap): they are blocked for every planner.
  for (int x = 0; x < mask.width(); ++x) mask(x, 0) = mask(x, mask.height() - 1) = 0;
  for (int y = 0; y < mask.height(); ++y) mask(0, y) = mask(mask.width() - 1, y) = 0;
  if (start.x < 0) {
    start = farthest(mask, seed);
    goal = farthest(mask, start);
  }
  std::size_t free_cells = 0;
  for (auto v : mask) free_cells += v != 0;
  std::vector<unsigned char> costs(mask.size());
  for (std::size_t i = 0; i < mask.size(); ++i) costs[i] = mask.data()[i] ? 0 : 254;
  const int nx = mask.width(), ny = mask.height();

  const int runs = cfg.runs;
  const Peer& peer = cfg.peer;
  hn::Grid<std::uint8_t> cls(mask.info(), 1);  // the solver's convention: 0 free, 1 blocked
  for (std::size_t i = 0; i < mask.size(); ++i) cls[i] = mask[i] ? 0 : 1;
  std::vector<HarmonicSeries> hs;
  if (cfg.harmonic_runs > 0) hs = harmonicVariants();
  pl::GridSearch gs(mask);
  pl::GridSearchF gsf(mask);
  pl::GridSearchOptions wopt;
  wopt.weight = 1.5;
  Series navfn("navfn Dijkstra (peer)"), gpd("global_planner Dijkstra (peer)"),
      gpa("global_planner A* (peer)");
  Series dijf("project Dijkstra, float field"), dij("project Dijkstra"), ast("project A*"),
      wa("project weighted A* W=1.5");
  auto project = [&](Series& s, int which) {
    const pl::GridPlan p = which == 0   ? gs.dijkstra(start, goal)
                           : which == 1 ? gs.astar(start, goal)
                                        : gs.astar(start, goal, wopt);
    s.found = p.found();
    s.length = p.length;
    s.expansions = p.expansions;
  };
  for (int r = 0; r < runs; ++r) {
    if (peer.ok()) {
      timeOnce(navfn, [&](Series& s) {
        s.found = peer.navfn(costs.data(), nx, ny, start.x, start.y, goal.x, goal.y, &s.length);
      });
      timeOnce(gpd, [&](Series& s) {
        s.found = peer.global_planner(costs.data(), nx, ny, start.x, start.y, goal.x, goal.y, 0,
                                      &s.length);
      });
      timeOnce(gpa, [&](Series& s) {
        s.found = peer.global_planner(costs.data(), nx, ny, start.x, start.y, goal.x, goal.y, 1,
                                      &s.length);
      });
    }
    timeOnce(dij, [&](Series& s) { project(s, 0); });
    timeOnce(dijf, [&](Series& s) {
      const pl::GridPlan p = gsf.dijkstra(start, goal);
      s.found = p.found();
      s.length = p.length;
      s.expansions = p.expansions;
    });
    timeOnce(ast, [&](Series& s) { project(s, 1); });
    timeOnce(wa, [&](Series& s) { project(s, 2); });
    if (r < cfg.harmonic_runs)
      for (HarmonicSeries& h : hs) timeHarmonic(h, cls, goal);
  }
  std::printf(
      "\n%s: %d x %d, %zu free cells, start (%d, %d) goal (%d, %d), %d rounds (medians; wall ms / "
      "thread CPU ms)\n",
      name, nx, ny, free_cells, start.x, start.y, goal.x, goal.y, runs);
  // Ratios on the thread CPU time (the machine is shared: wall time counts the waits for a core).
  const double nav_c = peer.ok() ? median(navfn.cpu) : 0.0,
               gpa_c = peer.ok() ? median(gpa.cpu) : 0.0;
  const double dij_c = median(dij.cpu);
  for (const Series* s : {&navfn, &gpd, &gpa, &dij, &dijf, &ast, &wa}) {
    if (s->wall.empty()) continue;
    const double w = median(s->wall), c = median(s->cpu);
    std::printf("  %-30s %8.2f / %8.2f ms  %-5s path %9.2f cells", s->name.c_str(), w, c,
                s->found ? "found" : "FAIL", s->length);
    if (s->expansions)
      std::printf("  %8zu exp. %5.1f ns each", s->expansions, c * 1e6 / s->expansions);
    if (peer.ok()) std::printf("  CPU ratio: %.2fx navfn, %.2fx gp A*,", c / nav_c, c / gpa_c);
    std::printf(" %.2fx project Dijkstra\n", c / dij_c);
  }
  if (!peer.ok()) std::printf("  (no --peer-src: peer planners not measured)\n");
  if (!hs.empty())
    printHarmonic(hs, cls, start, goal, std::min(cfg.harmonic_runs, runs), runs, cfg.samples, nav_c,
                  peer.ok() ? navfn.length : 0.0);
  if (wa.length > 1.5 * dij.length + 1e-9 || std::fabs(ast.length - dij.length) > 1e-6 * dij.length)
    std::printf("  WARNING: A* length %.6f / weighted %.6f against Dijkstra %.6f\n", ast.length,
                wa.length, dij.length);

  // Allocation: a new GridSearch per solve against the one kept (gs) above.
  for (int which = 0; which < 2; ++which) {
    std::vector<double> fresh, kept;
    long f_fresh = 0, f_kept = 0;
    for (int r = 0; r < runs; ++r) {
      long f0 = minorFaults();
      auto t0 = Clock::now();
      {
        pl::GridSearch g(mask);
        if (which == 0)
          g.dijkstra(start, goal);
        else
          g.astar(start, goal);
      }
      fresh.push_back(pl::msSince(t0));
      f_fresh += minorFaults() - f0;
      f0 = minorFaults();
      t0 = Clock::now();
      if (which == 0)
        gs.dijkstra(start, goal);
      else
        gs.astar(start, goal);
      kept.push_back(pl::msSince(t0));
      f_kept += minorFaults() - f0;
    }
    auto spread = [](const std::vector<double>& v) {
      return std::make_pair(*std::min_element(v.begin(), v.end()),
                            *std::max_element(v.begin(), v.end()));
    };
    const auto sf = spread(fresh), sk = spread(kept);
    std::printf(
        "  %s, new GridSearch per solve: %7.1f minor faults/solve, wall min %.2f median %.2f max "
        "%.2f ms;"
        " kept: %5.1f faults/solve, min %.2f median %.2f max %.2f ms\n",
        which == 0 ? "Dijkstra" : "A*", double(f_fresh) / runs, sf.first, median(fresh), sf.second,
        double(f_kept) / runs, sk.first, median(kept), sk.second);
  }
}

}  // namespace

int main(int argc, char** argv) {
  Config cfg;
  int harmonic_runs = 3;
  bool harmonic = false;
  std::string peer_src, peer_build;
  const std::vector<std::string> all_cases = {"willow", "willow_query", "willow2x", "maze1024",
                                              "maze512x2"};
  std::vector<std::string> cases = all_cases;
  auto usage = [](const std::string& why) {
    std::fprintf(stderr,
                 "bench_global: %s\nusage: bench_global [--runs N] [--peer-src DIR] [--peer-build "
                 "DIR] [--harmonic] [--harmonic-runs N] [--samples N] [--cases LIST]\n",
                 why.c_str());
    std::exit(2);
  };
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(a + " needs a value");
      return argv[++i];
    };
    auto count = [&](long lo) {
      const std::string v = value();
      char* end = nullptr;
      const long n = std::strtol(v.c_str(), &end, 10);
      if (v.empty() || *end != '\0' || n < lo)
        usage(a + " must be an integer >= " + std::to_string(lo) + " (got '" + v + "')");
      return n;
    };
    if (a == "--runs") {
      cfg.runs = static_cast<int>(count(1));
    } else if (a == "--peer-src") {
      peer_src = value();
    } else if (a == "--peer-build") {
      peer_build = value();
    } else if (a == "--harmonic") {
      harmonic = true;
    } else if (a == "--harmonic-runs") {
      harmonic_runs = static_cast<int>(count(1));
      harmonic = true;
    } else if (a == "--samples") {
      cfg.samples = count(0);
    } else if (a == "--cases") {
      cases.clear();
      const std::string v = value();
      std::size_t b = 0;
      while (b <= v.size()) {
        const std::size_t e = std::min(v.find(',', b), v.size());
        const std::string c = v.substr(b, e - b);
        if (std::find(all_cases.begin(), all_cases.end(), c) == all_cases.end())
          usage("--cases: unknown case '" + c +
                "' (willow, willow_query, willow2x, maze1024, maze512x2)");
        cases.push_back(c);
        b = e + 1;
      }
    } else if (!a.empty() && a.find_first_not_of("0123456789") == std::string::npos) {
      cfg.runs = std::max(1, std::atoi(a.c_str()));  // the older form: bench_global N
    } else {
      usage("unknown option '" + a + "'");
    }
  }
  cfg.harmonic_runs = harmonic ? std::min(harmonic_runs, cfg.runs) : 0;
  auto wanted = [&](const char* c) {
    return std::find(cases.begin(), cases.end(), c) != cases.end();
  };
  if (peer_src.empty())
    std::printf(
        "bench_global: no --peer-src given: the peer (ros-planning/navigation navfn, "
        "global_planner) is not "
        "measured; project figures only\n");
  else
    cfg.peer = loadPeer(peer_src, peer_build);

  const std::string yaml =
      std::string(HARMONIC_NAV_SOURCE_DIR) + "/maps/willow_full/willow-full-0.05.yaml";
  const hn::LoadedMap lm = hn::loadMap(yaml);
  hn::CSpaceOptions co;  // robot_radius 0.2 m
  const hn::CSpace cs = hn::buildCSpace(lm.grid, co);
  const hn::Grid<std::uint8_t> wmask = pl::maskFromCSpace(cs);
  hn::Cell wseed{0, 0};  // the free cell of largest clearance: in the main free space
  for (int y = 0; y < wmask.height(); ++y)
    for (int x = 0; x < wmask.width(); ++x)
      if (wmask(x, y) && cs.clearance(x, y) > cs.clearance[wseed]) wseed = hn::Cell{x, y};
  if (wanted("willow")) runCase("willow_full (C-space, r = 0.2 m)", wmask, wseed, cfg);
  if (wanted("willow_query"))
    runCase("willow_full, docs/global_planning.md's query", wmask, wseed, cfg, hn::Cell{39, 225},
            hn::Cell{1116, 215});
  if (wanted("willow2x"))
    runCase("willow_full 2x (mask upsampled 2 x 2)", upsample2(wmask),
            hn::Cell{2 * wseed.x, 2 * wseed.y}, cfg);
  if (wanted("maze1024"))
    runCase("maze 1024 x 1024, 8-cell corridors (seed 42)", makeMaze(64, 8, 8, 42), hn::Cell{1, 1},
            cfg);
  if (wanted("maze512x2")) {
    const hn::MovingAiMap mz = hn::loadMovingAiMap(std::string(HARMONIC_NAV_SOURCE_DIR) +
                                                   "/test/data/movingai/maze512-4-0.map");
    const hn::Grid<std::uint8_t> mzmask = upsample2(pl::maskFromOccupancy(mz.grid));
    hn::Cell mseed{0, 0};
    for (std::size_t i = 0; i < mzmask.size(); ++i)
      if (mzmask.data()[i]) {
        mseed =
            hn::Cell{static_cast<int>(i % mzmask.width()), static_cast<int>(i / mzmask.width())};
        break;
      }
    runCase("MovingAI maze512-4-0 2x (1024 x 1024)", mzmask, mseed, cfg);
  }
  return 0;
}
