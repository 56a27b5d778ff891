// bench_harmonic: figures of the harmonic potential planner (docs/harmonic.md).
//
//   bench_harmonic [--maps NAME,NAME] [--methods gauss_seidel,sor:scaled,multigrid,...]
//                  [--representation log|scaled|linear] [--max-iterations N]
//                  [--residual-tolerance T] [--reps N] [--threads N] [--samples N] [--no-seed]
//                  [--no-descent] [--windows] [--central-gradient] [--no-dijkstra] [--no-sweep]
//                  [--fast] [--history] [--map-change] [--sweep-only]
//                  [--window-sizes 128,256,512]
//                  [--window-methods multigrid,multigrid/k8,multigrid/q]
//
// --sweep-only: per map only the triad and the sweep figures (padded and compact layouts).
//
// --windows: the local planner's windows (localWindows below) with the --window-methods (same
// syntax as --methods; default uniform multigrid, FGMRES(8), quadtree kernel) and sizes; use
// --methods none to print only those.
//
// --map-change: a one-cell change on the whole map, warm (updateMap) against a cold solve of the
// changed map, for the --methods.
// --history: the relative residual after every iteration (multigrid: every cycle), first rep.
// Multigrid variants: multigrid/k8 (mg_krylov 8), /s3 (mg_smoothing), /a1.0 (mg_correction),
// /c1 (mg_cycle), combinable: multigrid/k8/a1.0.
//
// --fast: per map first the target-(a) figures of the fast usable field (InitialGuess::
// kFastDistance) against the project's Dijkstra, alternated in the same run (median of
// max(11, --reps)); use --methods none to print only those.
//
// A method may name its storage (sor:scaled, gauss_seidel:log); without one it uses
// --representation (default log), multigrid always scaled. Per map, in the same run: the
// project's Dijkstra navigation function of the map (planning/dijkstra.hpp, whole-map field
// from the goal) as the reference for "a usable field in no more time than Dijkstra", and a
// pure sweep timing of the scaled Gauss-Seidel sweep against the triad bandwidth bound.
//
// Per map (ROS maps of maps/ after C-space inflation with a 0.2 m robot radius; the MovingAI
// maps of test/data/movingai as they are; goal: the free cell of largest clearance) and method:
// unknowns, iterations and time to the discrete descent certificate (a usable field) and to
// convergence by the sound rule, ns per cell update, the valid-descent fraction of the
// follower (exhaustive unless --samples) and the discrete fraction, with Gauss-Seidel as the
// reference measured in the same run; a triad memory-bandwidth probe; and the seed's flop
// figures (16x16 0.162, 32x32 0.927, 64x64 14.43 Mflop) beside ours. Prints only; never fails
// on speed.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <map>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "harmonic_nav/core/cspace.hpp"
#include "harmonic_nav/core/harmonic/descent.hpp"
#include "harmonic_nav/core/harmonic/solver.hpp"
#include "harmonic_nav/core/map_io.hpp"
#include "harmonic_nav/core/movingai.hpp"
#include "harmonic_nav/core/planning/dijkstra.hpp"

using namespace harmonic_nav;
using namespace harmonic_nav::harmonic;
namespace fs = std::filesystem;

namespace {

double now_ms() {
  return std::chrono::duration<double, std::milli>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
// Process CPU time [ms]: on this shared machine wall time is inflated by other jobs (load 2-5),
// CPU time much less so; both are printed where it matters.
double cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}
std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string t;
  while (std::getline(ss, t, ','))
    if (!t.empty()) out.push_back(t);
  return out;
}

struct BenchMap {
  std::string name;
  Grid<std::uint8_t> cls;
  Cell goal;
};

std::vector<BenchMap> loadMaps(const std::vector<std::string>& only) {
  std::vector<BenchMap> maps;
  auto wanted = [&](const std::string& n) {
    return only.empty() || std::find(only.begin(), only.end(), n) != only.end();
  };
  const fs::path ros = fs::path(HARMONIC_NAV_SOURCE_DIR) / "maps";
  std::vector<fs::path> yamls;
  if (fs::exists(ros))
    for (const auto& d : fs::directory_iterator(ros))
      if (d.is_directory())
        for (const auto& f : fs::directory_iterator(d.path()))
          if (f.path().extension() == ".yaml") yamls.push_back(f.path());
  std::sort(yamls.begin(), yamls.end());
  for (const auto& y : yamls) {
    const std::string name = y.parent_path().filename().string();
    if (!wanted(name)) continue;
    const LoadedMap lm = loadMap(y.string());
    CSpaceOptions co;
    co.robot_radius = 0.2;
    const CSpace cs = buildCSpace(lm.grid, co);
    maps.push_back({name, cs.cls, widestFreeCell(cs.cls)});
  }
  const fs::path mai = fs::path(HARMONIC_NAV_SOURCE_DIR) / "test" / "data" / "movingai";
  std::vector<fs::path> mfiles;
  if (fs::exists(mai))
    for (const auto& f : fs::directory_iterator(mai))
      if (f.path().extension() == ".map") mfiles.push_back(f.path());
  std::sort(mfiles.begin(), mfiles.end());
  for (const auto& m : mfiles) {
    const std::string name = m.stem().string();
    if (!wanted(name)) continue;
    const MovingAiMap mm = loadMovingAiMap(m.string());
    Grid<std::uint8_t> cls(mm.grid.info(), 0);
    for (std::size_t i = 0; i < cls.size(); ++i) cls[i] = mm.grid[i] != 0 ? 1 : 0;
    maps.push_back({name, cls, widestFreeCell(cls)});
  }
  return maps;
}

// Triad a = b + s c over `n` doubles: GB/s by wall time (median of 11); `cpu_gbs`, if given,
// receives the rate by process CPU time (the machine is shared: the sweeps compare CPU to CPU).
double triadGBs(std::size_t n, double* cpu_gbs = nullptr) {
  std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 2.0);
  std::vector<double> t, tc;
  for (int r = 0; r < 11; ++r) {
    const double t0 = now_ms(), c0 = cpu_ms();
    for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + 1.0001 * c[i];
    t.push_back(now_ms() - t0);
    tc.push_back(cpu_ms() - c0);
    b[r % n] = a[(r * 7) % n];
  }
  const double bytes = 3.0 * 8.0 * static_cast<double>(n);
  if (cpu_gbs) *cpu_gbs = bytes / (std::max(median(tc), 1e-6) * 1e6);
  return bytes / (median(t) * 1e6);
}

struct Argsish {
  int max_iterations = 20000;
  double residual_tolerance = 1e-6;
  int reps = 1;
  int threads = 2;
  long samples = 0;
  bool descent = true;
  bool central = false;
  bool history = false;  // print the residual after every iteration (first rep)
};

struct MethodSpec {
  Method method;
  Representation rep;
  std::string label;
  SolverOptions mg;  // the multigrid settings (defaults unless the name gives /kN /sN /aX /cN)
};

// name[:storage][/kN][/sN][/aX][/cN][/q][/lN][/mX]: multigrid with mg_krylov N, mg_smoothing N,
// mg_correction X, mg_cycle N (e.g. multigrid/k8, multigrid/s3/a1.0); /q the quadtree kernel
// (Kernel::kQuadtree) with /lN quadtree_max_level N, /mX quadtree_margin X and /u
// quadtree_uniform_scale (multigrid/q/l4, multigrid/q/u); /x the finest level's smoothing
// on the compact layout (SolverOptions::mg_compact).
MethodSpec parseMethod(const std::string& full, Representation dflt) {
  MethodSpec m;
  const std::vector<std::string> parts = [&] {
    std::vector<std::string> out;
    std::stringstream ss(full);
    std::string t;
    while (std::getline(ss, t, '/')) out.push_back(t);
    return out;
  }();
  const std::string s = parts.empty() ? full : parts[0];
  const std::size_t colon = s.find(':');
  m.method = methodFromString(s.substr(0, colon));
  m.rep = colon == std::string::npos
              ? (m.method == Method::kMultigrid ? Representation::kScaled : dflt)
              : representationFromString(s.substr(colon + 1));
  m.label = std::string(toString(m.method)) +
            (m.rep == Representation::kLog ? "" : std::string(":") + toString(m.rep));
  for (std::size_t i = 1; i < parts.size(); ++i) {
    const std::string& t = parts[i];
    if (t == "q") {
      m.mg.kernel = Kernel::kQuadtree;
      m.label += "/q";
      continue;
    }
    if (t == "u") {
      m.mg.quadtree_uniform_scale = true;
      m.label += "/u";
      continue;
    }
    if (t == "x") {  // the finest level's smoothing on the compact layout (mg_compact)
      m.mg.mg_compact = true;
      m.label += "/x";
      continue;
    }
    if (t.size() < 2) throw std::invalid_argument("bad method suffix /" + t);
    const std::string v = t.substr(1);
    if (t[0] == 'k')
      m.mg.mg_krylov = std::stoi(v);
    else if (t[0] == 's')
      m.mg.mg_smoothing = std::stoi(v);
    else if (t[0] == 'a')
      m.mg.mg_correction = std::stod(v);
    else if (t[0] == 'c')
      m.mg.mg_cycle = std::stoi(v);
    else if (t[0] == 'l')
      m.mg.quadtree_max_level = std::stoi(v);
    else if (t[0] == 'm')
      m.mg.quadtree_margin = std::stod(v);
    else
      throw std::invalid_argument("bad method suffix /" + t);
    m.label += "/" + t;
  }
  return m;
}

struct Row {
  std::string map, method;
  std::size_t unknowns = 0, cells = 0;  // unknowns: the leaves with the quadtree kernel
  std::vector<double> paths;            // follower path lengths [cells] from pathStarts()
  int it_cert = -1, it_conv = -1;
  double ms_cert = 0, ms_conv = 0, ns_update = 0, residual = 0, cpu_cert = 0, cpu_conv = 0;
  std::string status;
  double vd = -1, vd_pure = -1, vd_disc = -1;
  std::size_t tested = 0;
};

// kPathStarts start cells for the path-length comparison: evenly spaced (row-major) over the
// goal-connected cells (the same cells for every kernel and method).
constexpr int kPathStarts = 16;
std::vector<Cell> pathStarts(const Grid<double>& field) {
  std::vector<Cell> all, out;
  for (int y = 0; y < field.height(); ++y)
    for (int x = 0; x < field.width(); ++x)
      if (std::isfinite(field(x, y))) all.push_back(Cell{x, y});
  for (int k = 1; k <= kPathStarts && !all.empty(); ++k)
    out.push_back(all[all.size() * static_cast<std::size_t>(k) / (kPathStarts + 1)]);
  return out;
}

Row runOne(const BenchMap& m, const MethodSpec& spec, const Argsish& a) {
  const Method method = spec.method;
  Row row;
  row.map = m.name;
  row.method = spec.label;
  std::vector<double> cert_ms, conv_ms, cert_cpu, conv_cpu;
  Grid<double> field;
  for (int rep = 0; rep < a.reps; ++rep) {
    SolverOptions o;
    o.method = method;
    o.representation = spec.rep;
    o.residual_tolerance = a.residual_tolerance;
    o.max_iterations = a.max_iterations;
    o.threads = method == Method::kRedBlackSor ? std::min(2, a.threads) : 1;
    o.mg_krylov = spec.mg.mg_krylov;
    o.mg_smoothing = spec.mg.mg_smoothing;
    o.mg_correction = spec.mg.mg_correction;
    o.mg_cycle = spec.mg.mg_cycle;
    o.mg_compact = spec.mg.mg_compact;
    o.kernel = spec.mg.kernel;
    o.quadtree_max_level = spec.mg.quadtree_max_level;
    o.quadtree_margin = spec.mg.quadtree_margin;
    o.quadtree_uniform_scale = spec.mg.quadtree_uniform_scale;
    const bool history = a.history && rep == 0;
    if (history)
      std::printf("%-18s %-13s history (iteration: relative residual, rebases):", m.name.c_str(),
                  spec.label.c_str());
    const double t0 = now_ms(), c0 = cpu_ms();
    HarmonicSolver s(m.cls, m.goal, o);  // includes the distance-transform guess
    double solve_ms = now_ms() - t0;
    double excluded_cpu = 0.0;  // CPU time of the extra certificate checks (not part of the solve)
    row.unknowns = o.kernel == Kernel::kQuadtree ? s.leaves() : s.unknowns();
    row.cells = s.unknowns();
    // iterate in chunks of check_every, noting when the certificate first holds (it may hold
    // for the initial guess itself: iteration 0)
    bool certified = false;
    {
      const double t2 = now_ms();
      const SolveResult e = s.evaluate();
      solve_ms += now_ms() - t2;
      if (e.descent_certified && e.unreached == 0) {
        certified = true;
        row.it_cert = 0;
        cert_ms.push_back(solve_ms);
        cert_cpu.push_back(cpu_ms() - c0);
      }
    }
    double updates = 0.0;
    double iter_ms = 0.0;
    SolveResult r;
    for (;;) {
      Budget b;
      b.iterations = history ? 1 : o.check_every;
      const double t1 = now_ms();
      r = s.solve(b);
      const double dt = now_ms() - t1;
      if (history) std::printf(" %d:%.2e,%d", s.totalIterations(), r.residual, r.rebases);
      solve_ms += dt;
      iter_ms += dt;
      updates += r.updates;
      if (!certified) {
        if (r.converged()) {
          certified = true;
        } else {
          const double t2 = now_ms(), c2 = cpu_ms();
          const SolveResult e = s.evaluate();
          solve_ms += now_ms() - t2;
          certified = e.descent_certified && e.unreached == 0;
          if (!certified) excluded_cpu += cpu_ms() - c2;
        }
        if (certified) {
          row.it_cert = s.totalIterations();
          cert_ms.push_back(solve_ms);
          cert_cpu.push_back(cpu_ms() - c0 - excluded_cpu);
        }
      }
      if (r.status != SolveStatus::kIterationBudget || s.totalIterations() >= o.max_iterations)
        break;
    }
    if (history) std::printf("\n");
    row.status = toString(r.status);
    row.residual = r.residual;
    if (r.converged()) {
      row.it_conv = s.totalIterations();
      conv_ms.push_back(solve_ms);
      conv_cpu.push_back(cpu_ms() - c0);
    }
    row.ns_update = updates > 0 ? iter_ms * 1e6 / updates : 0.0;
    if (rep == 0) field = s.logField();
  }
  row.ms_cert = median(cert_ms);
  row.ms_conv = median(conv_ms);
  row.cpu_cert = median(cert_cpu);
  row.cpu_conv = median(conv_cpu);
  if (a.descent) {
    ValidDescentOptions vo;
    vo.threads = a.threads;
    vo.samples = a.samples;
    vo.descent.central_gradient = a.central;
    const ValidDescentResult vd = validDescent(field, m.cls, m.goal, vo);
    row.vd = vd.fraction();
    row.vd_pure = vd.pureFraction();
    row.vd_disc = vd.discreteFraction();
    row.tested = vd.cells_tested;
  }
  for (const Cell& c : pathStarts(field)) {
    const DescentResult d = followGradient(field, m.goal, Point2{c.x + 0.5, c.y + 0.5}, {});
    row.paths.push_back(d.reached() ? pathMetrics(d.points, 1.0).length_m : -1.0);
  }
  return row;
}

// The project's Dijkstra navigation function (planning::GridSearch::potential: whole-map field
// from the goal, 8-connected, bucket queue), mask build included: ms, median of `reps`.
std::pair<double, double> dijkstraMs(const BenchMap& m, int reps) {
  std::vector<double> t, c;
  for (int r = 0; r < std::max(1, reps); ++r) {
    const double t0 = now_ms(), c0 = cpu_ms();
    Grid<std::uint8_t> mask(m.cls.info(), 0);
    for (std::size_t i = 0; i < mask.size(); ++i) mask[i] = m.cls[i] == 0 ? 1 : 0;
    planning::GridSearch gs(mask);
    gs.potential(m.goal);
    t.push_back(now_ms() - t0);
    c.push_back(cpu_ms() - c0);
  }
  return {median(t), median(c)};
}

// Target (a): the usable field of InitialGuess::kFastDistance (construction = the 5/7 bucket
// queue + the unknowns, then logField(), the grid the follower uses) against the project's
// Dijkstra, alternated rep by rep in the same run; medians of `reps`. Beside it: the certificate
// check (not needed, the field is certified by construction; timed separately), the previous
// path (default construction + evaluate()), the valid-descent fraction of the fast field, and
// the multigrid refinement: from the fast solver's first solve() (deferred setup + restart from
// the distance-transform guess) and from the fast field itself (setLogField into a default solver).
void fastFigures(const BenchMap& m, int reps, long samples, int threads) {
  std::vector<double> dj_w, dj_c, dj0_c, fw, fc, cert_w, old_w, old_c;
  Grid<double> lu;
  std::size_t unknowns = 0;
  bool certified = true;
  for (int r = 0; r < std::max(1, reps); ++r) {
    {
      const double t0 = now_ms(), c0 = cpu_ms();
      Grid<std::uint8_t> mask(m.cls.info(), 0);
      for (std::size_t i = 0; i < mask.size(); ++i) mask[i] = m.cls[i] == 0 ? 1 : 0;
      planning::GridSearch gs(mask);
      gs.potential(m.goal);
      dj0_c.push_back(cpu_ms() - c0);
      const Grid<double> f = gs.field();  // the field handed over, as logField() below
      dj_w.push_back(now_ms() - t0);
      dj_c.push_back(cpu_ms() - c0);
    }
    {
      SolverOptions o;
      o.initial_guess = InitialGuess::kFastDistance;
      const double t0 = now_ms(), c0 = cpu_ms();
      HarmonicSolver s(m.cls, m.goal, o);
      lu = s.logField();
      fw.push_back(now_ms() - t0);
      fc.push_back(cpu_ms() - c0);
      const double t1 = now_ms();
      const SolveResult c = s.certificate();
      cert_w.push_back(now_ms() - t1);
      certified = certified && c.descent_certified && c.unreached == 0;
      unknowns = s.unknowns();
    }
    if (r < 3) {  // the previous path: default construction (guess + setup + hierarchy) + check
      const double t0 = now_ms(), c0 = cpu_ms();
      HarmonicSolver s(m.cls, m.goal, SolverOptions{});
      const SolveResult e = s.evaluate();
      old_w.push_back(now_ms() - t0);
      old_c.push_back(cpu_ms() - c0);
      certified = certified && e.descent_certified;
    }
  }
  std::printf(
      "%-18s fast field: %zu unknowns, usable (construct + logField) %.2f ms wall, %.2f ms cpu; "
      "project Dijkstra "
      "(mask + potential + field) %.2f ms wall, %.2f ms cpu (same run, alternated, median of %d): "
      "ratio %.2f wall, "
      "%.2f cpu; certificate check %.2f ms (not needed; %s); previous path (default construct + "
      "evaluate) %.1f ms "
      "wall, %.1f cpu (median of %zu); Dijkstra without field() %.2f ms cpu\n",
      m.name.c_str(), unknowns, median(fw), median(fc), median(dj_w), median(dj_c),
      std::max(1, reps), median(fw) / median(dj_w), median(fc) / median(dj_c), median(cert_w),
      certified ? "certified" : "NOT CERTIFIED", median(old_w), median(old_c), old_w.size(),
      median(dj0_c));
  ValidDescentOptions vo;
  vo.threads = threads;
  vo.samples = samples;
  const ValidDescentResult vd = validDescent(lu, m.cls, m.goal, vo);
  std::printf("%-18s fast field: vd_follow %.6f vd_pure %.6f vd_discr %.6f over %zu cells\n",
              m.name.c_str(), vd.fraction(), vd.pureFraction(), vd.discreteFraction(),
              vd.cells_tested);
  {
    SolverOptions o;
    o.initial_guess = InitialGuess::kFastDistance;
    HarmonicSolver s(m.cls, m.goal, o);
    const double t0 = now_ms(), c0 = cpu_ms();
    const SolveResult r = s.solve();
    std::printf(
        "%-18s refine, fast solver's solve() (deferred setup, restart from the distance-transform "
        "guess): %s, "
        "%d cycles, %.1f ms wall, %.1f cpu, residual %.2e\n",
        m.name.c_str(), toString(r.status), r.total_iterations, now_ms() - t0, cpu_ms() - c0,
        r.residual);
  }
  {
    HarmonicSolver s(m.cls, m.goal, SolverOptions{});
    const double t0 = now_ms(), c0 = cpu_ms();
    s.setLogField(lu);
    const SolveResult r = s.solve();
    std::printf(
        "%-18s refine from the fast field itself (setLogField into a default solver): %s, %d "
        "cycles, %.1f ms wall, "
        "%.1f cpu (after construction), residual %.2e, %d rebases\n",
        m.name.c_str(), toString(r.status), r.total_iterations, now_ms() - t0, cpu_ms() - c0,
        r.residual, r.rebases);
  }
  std::fflush(stdout);
}

// The bare sweep in scaled storage: Gauss-Seidel (40 bytes per update: 4 coefficients + w; the
// neighbours come from cache) and SOR (+ omega: 48 bytes), timed over `sweeps` sweeps with the
// stop rule evaluated only at the end; ns per cell update, median of 3.
void sweepFigures(const BenchMap& m, double gbs, double cpu_gbs = 0.0) {
  if (cpu_gbs <= 0.0) cpu_gbs = gbs;  // the CPU-time ratio against the CPU-time triad
  for (Method method : {Method::kGaussSeidel, Method::kSor, Method::kRedBlackSor}) {
    SolverOptions o;
    o.method = method;
    o.representation = Representation::kScaled;
    o.check_every = 1000000;
    o.max_iterations = 1000000000;
    o.threads = 1;
    HarmonicSolver s(m.cls, m.goal, o);
    const int sweeps = std::max(5, static_cast<int>(2e7 / std::max<std::size_t>(1, s.unknowns())));
    std::vector<double> ns, nsc;
    for (int r = 0; r < 3; ++r) {
      Budget b;
      b.iterations = sweeps;
      const double t0 = now_ms(), c0 = cpu_ms();
      const SolveResult res = s.solve(b);
      ns.push_back((now_ms() - t0) * 1e6 / res.updates);
      nsc.push_back((cpu_ms() - c0) * 1e6 / res.updates);
    }
    const double bytes = method == Method::kGaussSeidel ? 40.0 : 48.0;
    const double bound = bytes / gbs;
    std::printf(
        "%-18s sweep %-13s scaled: %.2f ns per update wall, %.2f cpu; bandwidth bound (%.0f B at "
        "%.1f GB/s) %.2f ns; "
        "ratio %.2f (cpu %.2f against %.2f ns at the cpu triad's %.1f GB/s)\n",
        m.name.c_str(), toString(method), median(ns), median(nsc), bytes, gbs, bound,
        median(ns) / bound, median(nsc) * cpu_gbs / bytes, bytes / cpu_gbs, cpu_gbs);
  }
}

// The compact layout (harmonic/detail/compact.hpp, issue 16 item 2): the unknowns only, row-major
// (Gauss-Seidel) or red cells then black (red-black), coefficients in double or float, int32
// vertical neighbours. Bytes per update as the layout counts them (CompactScaled::
// bytesPerUpdate: coefficients, indices, w; red-black + the other colour's w); the padded sweep
// above counts 40-48 B per unknown but streams its lines over padded cells (cells per unknown
// printed). Red-black also on two std::threads (wall and process CPU time). Median of 3.
void compactSweepFigures(const BenchMap& m, double gbs, double cpu_gbs) {
  using detail::CompactOrder;
  using detail::CompactScaled;
  SolverOptions o;
  o.method = Method::kGaussSeidel;
  o.representation = Representation::kScaled;
  o.alternate_orderings = false;
  HarmonicSolver s(m.cls, m.goal, o);
  const detail::ScaledView view = s.scaledView();
  if (view.kind == nullptr || s.unknowns() == 0) return;
  const double padded_per_unknown =
      static_cast<double>(view.stride * (view.height + 2)) / static_cast<double>(s.unknowns());
  std::printf("%-18s compact: %zu unknowns, %.2f padded cells per unknown\n", m.name.c_str(),
              s.unknowns(), padded_per_unknown);
  const int sweeps = std::max(5, static_cast<int>(2e7 / static_cast<double>(s.unknowns())));
  auto timeIt = [&](const char* label, double bytes, std::size_t cells, auto&& sweep) {
    std::vector<double> ns, nsc;
    for (int r = 0; r < 3; ++r) {
      const double t0 = now_ms(), c0 = cpu_ms();
      for (int i = 0; i < sweeps; ++i) sweep();
      const double upd = static_cast<double>(sweeps) * static_cast<double>(cells);
      ns.push_back((now_ms() - t0) * 1e6 / upd);
      nsc.push_back((cpu_ms() - c0) * 1e6 / upd);
    }
    const double bound = bytes / gbs, cbound = bytes / cpu_gbs;
    std::printf(
        "%-18s compact %-16s %.2f ns per update wall, %.2f cpu; %.0f B per update: bound %.2f ns "
        "wall (%.1f GB/s), %.2f cpu (%.1f GB/s); ratio wall %.2f, cpu %.2f\n",
        m.name.c_str(), label, median(ns), median(nsc), bytes, bound, gbs, cbound, cpu_gbs,
        median(ns) / bound, median(nsc) / cbound);
  };
  {
    CompactScaled<double> d(view, CompactOrder::kLexicographic);
    timeIt("gs/double", d.bytesPerUpdate(), d.cells(), [&] { d.gaussSeidel(); });
    CompactScaled<float> f(view, CompactOrder::kLexicographic);
    timeIt("gs/float", f.bytesPerUpdate(), f.cells(), [&] { f.gaussSeidel(); });
    if (CompactScaled<double>::fusedAvailable()) {
      timeIt("gs/double/fma", d.bytesPerUpdate(), d.cells(), [&] { d.gaussSeidelFused(); });
      timeIt("gs/float/fma", f.bytesPerUpdate(), f.cells(), [&] { f.gaussSeidelFused(); });
    }
  }
  {
    CompactScaled<double> d(view, CompactOrder::kRedBlack);
    CompactScaled<float> f(view, CompactOrder::kRedBlack);
    std::printf("%-18s compact red-black: %zu segments, %.1f cells per segment\n", m.name.c_str(),
                d.segments(),
                static_cast<double>(d.cells()) / std::max<std::size_t>(1, d.segments()));
    timeIt("rb-idx/double", d.bytesPerUpdate(true), d.cells(), [&] { d.redBlack(1.0, 1, true); });
    timeIt("rb-idx/float", f.bytesPerUpdate(true), f.cells(), [&] { f.redBlack(1.0, 1, true); });
    timeIt("rb-seg/double", d.bytesPerUpdate(false), d.cells(), [&] { d.redBlack(1.0, 1); });
    timeIt("rb-seg/float", f.bytesPerUpdate(false), f.cells(), [&] { f.redBlack(1.0, 1); });
    timeIt("rb-seg/float/2thr", f.bytesPerUpdate(false), f.cells(), [&] { f.redBlack(1.0, 2); });
    timeIt("rb-seg/double/2thr", d.bytesPerUpdate(false), d.cells(), [&] { d.redBlack(1.0, 2); });
  }
  std::fflush(stdout);
}

// The seed's Figure 1 setting as far as the text allows: a square room (border walls), two
// rectangular obstacles, goal near one corner; linear storage and the seed's largest-change
// rule, as the seed computed it. Flops per cell update: GS 5 (4 adds, 1 multiply) + 2 for the
// change test; SOR +3 (subtract, multiply, add); ADI per line cell: forward 3 + back 2 + relax 3
// + test 2, twice per iteration (rows and columns).
void seedFigures() {
  std::printf("\n== seed 000 convergence figures (linear storage, largest-change rule)\n");
  std::printf("%-6s %-6s %-20s %10s %12s %12s %8s\n", "grid", "tol", "method", "iterations",
              "our Mflop", "seed Mflop", "ratio");
  const double seed_mflop[3] = {0.162, 0.927, 14.43};
  const int sizes[3] = {16, 32, 64};
  for (int si = 0; si < 3; ++si) {
    const int n = sizes[si];
    Grid<std::uint8_t> g(n, n, 1.0, 0);
    for (int i = 0; i < n; ++i) g(i, 0) = g(i, n - 1) = g(0, i) = g(n - 1, i) = 1;
    for (int y = n / 4; y < n / 2; ++y)
      for (int x = n / 3; x < n / 3 + std::max(1, n / 10); ++x) g(x, y) = 1;
    for (int y = 5 * n / 8; y < 5 * n / 8 + std::max(1, n / 10); ++y)
      for (int x = n / 2; x < 7 * n / 8; ++x) g(x, y) = 1;
    const Cell goal{n - 3, n - 3};
    for (double tol : {1e-6, 1e-8}) {
      // SOR / ADI with the automatic per-cell omega, then with the textbook global optimum for
      // an N x N square (N = n - 2 interior cells): omega = 2 / (1 + sin(pi / N)); line
      // relaxation rho = cos(pi/N) / (2 - cos(pi/N)).
      const double N = n - 2.0;
      const double c = std::cos(kPi / N), rl = c / (2.0 - c);
      const double w_point = 2.0 / (1.0 + std::sin(kPi / N)),
                   w_line = 2.0 / (1.0 + std::sqrt(1.0 - rl * rl));
      struct Run {
        Method m;
        double omega;  // < 0: the multigrid V-cycle (mg_cycle = 1)
      };
      // Largest-change stop at tol from `guess`, one ordering (seed 000's setting); multigrid on
      // scaled storage, the rest linear.
      auto flopOptions = [&](const Run& run, InitialGuess guess) {
        SolverOptions o;
        o.method = run.m;
        if (run.omega < 0) o.mg_cycle = 1;
        o.omega = std::max(0.0, run.omega);
        o.representation =
            run.m == Method::kMultigrid ? Representation::kScaled : Representation::kLinear;
        o.stop_rule = StopRule::kMaxChange;
        o.max_change_tolerance = tol;
        o.initial_guess = guess;
        o.check_every = 1;
        o.alternate_orderings = false;
        return o;
      };
      // multigrid: r.updates counts every cell visit of a cycle (sweeps, residual, transfers on
      // all levels); 8 flops per visit bounds each (GS update 7, residual 8, restriction 2,
      // prolongation 3, largest-change test 2 per cell per cycle)
      auto flopsPerUpdate = [](Method m) {
        return m == Method::kGaussSeidel ? 7.0 : (m == Method::kMultigrid ? 8.0 : 10.0);
      };
      for (const Run& run :
           {Run{Method::kGaussSeidel, 0.0}, Run{Method::kSor, 0.0}, Run{Method::kAdi, 0.0},
            Run{Method::kSor, w_point}, Run{Method::kAdi, w_line}, Run{Method::kMultigrid, 0.0}}) {
        const Method m = run.m;
        HarmonicSolver s(g, goal, flopOptions(run, InitialGuess::kCold));
        const SolveResult r = s.solve();
        const double mflop = r.updates * flopsPerUpdate(m) / 1e6;
        const std::string label = std::string(toString(m)) +
                                  (m == Method::kMultigrid ? " scaled"
                                   : run.omega > 0 ? " w=" + std::to_string(run.omega).substr(0, 5)
                                                   : " auto");
        std::printf("%-6s %-6.0e %-20s %10d %12.4f %12.3f %8.1fx\n",
                    (std::to_string(n) + "^2").c_str(), tol, label.c_str(), r.iterations, mflop,
                    seed_mflop[si], seed_mflop[si] / mflop);
      }
      // From the distance-transform guess, the guess's flops counted per cell visit (a
      // transcendental function counted as 20 flops): chamfer clearance 20 per grid cell (two
      // passes, 5 candidates, add + min); per unknown the corridor weight 48 (run lengths, cos,
      // acosh), the Dijkstra 34 (8 moves x (multiply, 2 adds, compare) + bucket index); the
      // storage: linear exp(-D) 21 per unknown; scaled 4 coefficients exp(D_i - D_n) / deg
      // (4 x 22) + exp(-D) 20 = 108 per unknown. The multigrid hierarchy build is not counted
      // (nor is it in the cold rows above).
      for (const Run& run : {Run{Method::kAdi, w_line}, Run{Method::kSor, w_point},
                             Run{Method::kMultigrid, 0.0}, Run{Method::kMultigrid, -1.0}}) {
        const Method m = run.m;
        HarmonicSolver s(g, goal, flopOptions(run, InitialGuess::kDistanceTransform));
        const SolveResult r = s.solve();
        const double it_mflop = r.updates * flopsPerUpdate(m) / 1e6;
        const double unk = static_cast<double>(s.unknowns());
        const double guess_mflop =
            (20.0 * n * n + (48.0 + 34.0 + (m == Method::kMultigrid ? 108.0 : 21.0)) * unk) / 1e6;
        const std::string label =
            std::string(toString(m)) +
            (m == Method::kMultigrid ? (run.omega < 0 ? " V scaled" : " W scaled")
                                     : " w=" + std::to_string(run.omega).substr(0, 5)) +
            " +dt";
        std::printf(
            "%-6s %-6.0e %-20s %10d %12.4f %12.3f %8.1fx   (guess+setup %.4f + iterations %.4f "
            "Mflop)\n",
            (std::to_string(n) + "^2").c_str(), tol, label.c_str(), r.iterations,
            guess_mflop + it_mflop, seed_mflop[si], seed_mflop[si] / (guess_mflop + it_mflop),
            guess_mflop, it_mflop);
      }
    }
  }
}

// The local window of the planner node: crops of a map (`sides`, default 128^2, 256^2, 512^2)
// around its widest cell (a map smaller than the window in a direction is taken whole in that
// direction, and the line says so), for each method: the certified field (the certificate alone,
// checked every iteration), the cold converged solve by the sound rule (residual 1e-6 +
// certificate; construction included) and the warm re-solve after one cell about 20 cells from
// the goal is blocked; against the 50 ms period of a 20 Hz controller, CPU time (process; the
// solver is single-threaded). Median of `reps`. Last, per window size and method, the worst cold
// fraction over the maps against issue 16's targets (256^2 <= 0.5 period, 512^2 <= 1 period).
void localWindows(const std::vector<BenchMap>& maps, int reps, const std::vector<int>& sides,
                  const std::vector<MethodSpec>& specs) {
  constexpr double kPeriod = 50.0;
  std::map<std::pair<int, std::string>, std::pair<double, std::string>> worst;  // cold fraction
  std::map<std::pair<int, std::string>, int> not_converged;
  std::map<std::pair<int, std::string>, std::string> missed;  // maps over the target
  std::printf(
      "local windows: fractions of a %.0f ms period, CPU time (wall in brackets), median of %d\n",
      kPeriod, reps);
  for (const BenchMap& m : maps)
    for (int side : sides)
      for (const MethodSpec& spec : specs) {
        const int ww = std::min(side, m.cls.width()), wh = std::min(side, m.cls.height());
        const int x0 = std::clamp(m.goal.x - ww / 2, 0, m.cls.width() - ww);
        const int y0 = std::clamp(m.goal.y - wh / 2, 0, m.cls.height() - wh);
        Grid<std::uint8_t> w(ww, wh, m.cls.resolution(), 1);
        for (int y = 0; y < wh; ++y)
          for (int x = 0; x < ww; ++x) w(x, y) = m.cls(x0 + x, y0 + y);
        const Cell goal{m.goal.x - x0, m.goal.y - y0};
        std::vector<double> cold_ms, warm_ms, cert_cpu, cold_cpu, warm_cpu, setup_cpu;
        SolveResult rcert, rc, rw;
        std::size_t unknowns = 0, leaves = 0;
        for (int r = 0; r < reps; ++r) {
          SolverOptions base = spec.mg;
          base.method = spec.method;
          base.representation = spec.rep;
          base.max_iterations = 20000;  // a stalled solve shows as not converged, not a hang
          {  // a usable field: the certificate alone (residual bound off), every iteration
            SolverOptions oc = base;
            oc.residual_tolerance = 1e300;
            oc.check_every = 1;
            const double c0 = cpu_ms();
            HarmonicSolver sc(w, goal, oc);
            rcert = sc.solve();
            cert_cpu.push_back(cpu_ms() - c0);
          }
          const double t0 = now_ms(), c0 = cpu_ms();
          HarmonicSolver s(w, goal, base);
          setup_cpu.push_back(cpu_ms() - c0);
          rc = s.solve();
          cold_ms.push_back(now_ms() - t0);
          cold_cpu.push_back(cpu_ms() - c0);
          unknowns = s.unknowns();
          leaves = s.leaves();
          // block a connected cell about 20 cells from the goal
          Cell c = goal;
          for (int d = 20; d < ww; ++d) {
            const Cell t{std::min(ww - 1, goal.x + d), goal.y};
            if (s.connected(t)) {
              c = t;
              break;
            }
          }
          const double t1 = now_ms(), c1 = cpu_ms();
          s.updateMap({{c, true}});
          rw = s.solve();
          warm_ms.push_back(now_ms() - t1);
          warm_cpu.push_back(cpu_ms() - c1);
        }
        const std::string size = std::to_string(side) + "^2";
        const std::string crop =
            ww == side && wh == side
                ? size
                : size + " = " + std::to_string(ww) + "x" + std::to_string(wh) +
                      (ww == m.cls.width() && wh == m.cls.height() ? " (whole map)"
                                                                   : " (map smaller)");
        const double cold = median(cold_cpu) / kPeriod;
        std::printf(
            "%-18s window %-26s %-20s %7zu unknowns%s: certified %d it %.3f; cold converged %3d it "
            "%.3f [%.3f] (construction %.3f) %s%s; warm %3d it %.3f [%.3f] %s\n",
            m.name.c_str(), crop.c_str(), spec.label.c_str(), unknowns,
            leaves ? (" (" + std::to_string(leaves) + " leaves)").c_str() : "", rcert.iterations,
            median(cert_cpu) / kPeriod, rc.iterations, cold, median(cold_ms) / kPeriod,
            median(setup_cpu) / kPeriod, toString(rc.status),
            rc.descent_certified ? " certified" : " NOT certified", rw.iterations,
            median(warm_cpu) / kPeriod, median(warm_ms) / kPeriod, toString(rw.status));
        std::fflush(stdout);
        auto& wv = worst[{side, spec.label}];
        if (cold >= wv.first) wv = {cold, m.name};
        if (!rc.converged()) ++not_converged[{side, spec.label}];
        const double target = side <= 256 ? 0.5 : 1.0;
        if ((side == 256 || side == 512) && (cold > target || !rc.converged()))
          missed[{side, spec.label}] += " " + m.name;
      }
  std::printf("local windows, worst cold converged fraction over the %zu maps:\n", maps.size());
  for (const auto& [key, v] : worst) {
    const double target = key.first <= 256 ? 0.5 : key.first <= 512 ? 1.0 : 0.0;
    std::printf("  %d^2 %-20s worst %.3f (%s), %d not converged", key.first, key.second.c_str(),
                v.first, v.second.c_str(), not_converged[key]);
    if (key.first == 256 || key.first == 512)
      std::printf("; issue 16 target <= %.1f period: %s%s", target,
                  missed[key].empty() ? "met on every map" : "NOT met on", missed[key].c_str());
    std::printf("\n");
  }
}

// A map change on the whole map: converged, then one connected cell about 20 cells east of the
// goal blocked and solved warm (updateMap), against a cold solve of the changed map. Median of
// `reps` (CPU ms; cycles are deterministic).
void mapChange(const std::vector<BenchMap>& maps, int reps, const std::vector<MethodSpec>& specs) {
  for (const BenchMap& m : maps)
    for (const MethodSpec& spec : specs) {
      SolverOptions o = spec.mg;
      o.method = spec.method;
      o.representation = spec.rep;
      o.max_iterations = 20000;
      std::vector<double> warm_cpu, cold_cpu;
      int warm_it = 0, cold_it = 0, first_it = 0;
      bool ok = true;
      Cell c = m.goal;
      for (int r = 0; r < reps; ++r) {
        HarmonicSolver s(m.cls, m.goal, o);
        const SolveResult r0 = s.solve();
        first_it = r0.iterations;
        for (int d = 20; d < m.cls.width(); ++d) {
          const Cell t{std::min(m.cls.width() - 1, m.goal.x + d), m.goal.y};
          if (s.connected(t)) {
            c = t;
            break;
          }
        }
        const double c1 = cpu_ms();
        s.updateMap({{c, true}});
        const SolveResult rw = s.solve();
        warm_cpu.push_back(cpu_ms() - c1);
        warm_it = rw.iterations;
        Grid<std::uint8_t> changed = m.cls;
        changed(c.x, c.y) = 1;
        const double c2 = cpu_ms();
        HarmonicSolver sc(changed, m.goal, o);
        const SolveResult rc = sc.solve();
        cold_cpu.push_back(cpu_ms() - c2);
        cold_it = rc.iterations;
        ok = ok && r0.converged() && rw.converged() && rc.converged() && rw.descent_certified;
      }
      std::printf(
          "%-18s map change %-16s: first solve %d it; cell %d,%d blocked: warm %d it "
          "cpu %.1f ms, cold on the changed map %d it cpu %.1f ms (%s)\n",
          m.name.c_str(), spec.label.c_str(), first_it, c.x, c.y, warm_it, median(warm_cpu),
          cold_it, median(cold_cpu), ok ? "all converged, warm certified" : "NOT all converged");
      std::fflush(stdout);
    }
}

}  // namespace

int main(int argc, char** argv) {
  Argsish a;
  std::vector<std::string> only,
      methods = {"gauss_seidel", "sor", "red_black_sor", "adi", "sor:scaled", "multigrid"};
  bool seed = true, windows = false, dijkstra = true, sweeps = true, fast = false;
  std::vector<std::string> window_methods = {"multigrid", "multigrid/k8", "multigrid/q"};
  std::vector<int> window_sides = {128, 256, 512};
  bool map_change = false;
  bool sweep_only = false;  // per map only the triad and the sweep figures
  Representation rep = Representation::kLog;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto val = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", k.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (k == "--maps") only = split(val());
    else if (k == "--methods") methods = split(val());
    else if (k == "--max-iterations") a.max_iterations = std::stoi(val());
    else if (k == "--residual-tolerance") a.residual_tolerance = std::stod(val());
    else if (k == "--reps") a.reps = std::stoi(val());
    else if (k == "--threads") a.threads = std::stoi(val());
    else if (k == "--samples") a.samples = std::stol(val());
    else if (k == "--no-descent") a.descent = false;
    else if (k == "--history") a.history = true;
    else if (k == "--no-seed") seed = false;
    else if (k == "--windows") windows = true;
    else if (k == "--window-methods") window_methods = split(val());
    else if (k == "--window-sizes") {
      window_sides.clear();
      for (const std::string& t : split(val())) {
        const int n = std::atoi(t.c_str());
        if (n < 8 || t.find_first_not_of("0123456789") != std::string::npos) {
          std::fprintf(stderr, "--window-sizes: bad size '%s' (integers >= 8)\n", t.c_str());
          return 2;
        }
        window_sides.push_back(n);
      }
    } else if (k == "--map-change") map_change = true;
    else if (k == "--central-gradient") a.central = true;
    else if (k == "--representation") rep = representationFromString(val());
    else if (k == "--no-dijkstra") dijkstra = false;
    else if (k == "--no-sweep") sweeps = false;
    else if (k == "--fast") fast = true;
    else if (k == "--sweep-only") sweep_only = true;
    else {
      std::fprintf(stderr, "unknown option %s\n", k.c_str());
      return 2;
    }
  }
  std::printf(
      "bench_harmonic: storage per method (default %s; multigrid scaled), distance-transform "
      "guess, "
      "stop = descent certificate + relative residual <= %g (max %d iterations), goal = widest "
      "free cell\n",
      toString(rep), a.residual_tolerance, a.max_iterations);
  std::vector<MethodSpec> specs;
  for (const std::string& mn : methods)
    if (mn != "none") specs.push_back(parseMethod(mn, rep));
  const std::vector<BenchMap> maps = loadMaps(only);
  std::printf("%-18s %-13s %9s %8s %10s %8s %10s %8s %9s %-16s %9s %9s %9s %9s\n", "map", "method",
              "unknowns", "it_cert", "ms_cert", "it_conv", "ms_conv", "ns/upd", "residual",
              "status", "vd_follow", "vd_pure", "vd_discr", "tested");
  for (const BenchMap& m : maps) {
    if (sweep_only) {
      double cpu_gbs = 0.0;
      const double gbs = triadGBs(m.cls.size(), &cpu_gbs);
      std::printf("%-18s triad %.1f GB/s wall, %.1f GB/s cpu over %zu cells\n", m.name.c_str(), gbs,
                  cpu_gbs, m.cls.size());
      sweepFigures(m, gbs, cpu_gbs);
      compactSweepFigures(m, gbs, cpu_gbs);
      continue;
    }
    if (fast) fastFigures(m, std::max(11, a.reps), a.samples, a.threads);
    double ref_ms = 0.0;
    std::vector<double> ref_paths;
    std::size_t ref_unknowns = 0;
    if (dijkstra && !specs.empty()) {
      const auto dj = dijkstraMs(m, std::max(3, a.reps));
      std::printf(
          "%-18s dijkstra (planning::GridSearch::potential, whole map) %.1f ms wall, %.1f ms cpu, "
          "median of %d\n",
          m.name.c_str(), dj.first, dj.second, std::max(3, a.reps));
    }
    for (const MethodSpec& spec : specs) {
      const Row r = runOne(m, spec, a);
      std::printf(
          "%-18s %-13s %9zu %8d %10.1f %8d %10.1f %8.1f %9.2e %-16s %9.6f %9.6f %9.6f %9zu  "
          "cpu_cert %.1f cpu_conv %.1f",
          r.map.c_str(), r.method.c_str(), r.unknowns, r.it_cert, r.ms_cert, r.it_conv, r.ms_conv,
          r.ns_update, r.residual, r.status.c_str(), r.vd, r.vd_pure, r.vd_disc, r.tested,
          r.cpu_cert, r.cpu_conv);
      if (&spec == &specs.front()) {
        ref_ms = r.it_conv > 0 ? r.ms_conv : 0.0;
        ref_paths = r.paths;
        ref_unknowns = r.unknowns;
      } else {
        if (ref_ms > 0 && r.it_conv > 0)
          std::printf("  %.2fx vs %s", ref_ms / r.ms_conv, specs.front().label.c_str());
        if (r.unknowns != r.cells || ref_unknowns != r.unknowns)
          std::printf("  cells %zu: %.2fx fewer unknowns than %s", r.cells,
                      static_cast<double>(ref_unknowns) / std::max<std::size_t>(1, r.unknowns),
                      specs.front().label.c_str());
        // path lengths from the same starts: the mean and the largest relative difference
        double sum = 0.0, worst = 0.0, rs = 0.0;
        int n = 0, failed = 0;
        for (std::size_t i = 0; i < r.paths.size() && i < ref_paths.size(); ++i) {
          if (r.paths[i] < 0 || ref_paths[i] < 0) {
            ++failed;
            continue;
          }
          sum += r.paths[i];
          rs += ref_paths[i];
          worst = std::max(worst, std::abs(r.paths[i] / ref_paths[i] - 1.0));
          ++n;
        }
        if (n > 0)
          std::printf("  paths (%d starts, %d failed): total %+.2f%%, worst %.2f%% vs %s", n,
                      failed, 100.0 * (sum / rs - 1.0), 100.0 * worst, specs.front().label.c_str());
      }
      std::printf("\n");
      std::fflush(stdout);
    }
    if (specs.empty()) continue;
    const std::size_t n = m.cls.size();
    const double gbs = triadGBs(n);
    // a log-space point update reads v (neighbours from cache), weight and omega, writes v: ~32
    // bytes
    std::printf(
        "%-18s triad %.1f GB/s over %zu cells: bandwidth bound %.2f ns per cell update (32 B)\n",
        m.name.c_str(), gbs, n, 32.0 / gbs);
    if (sweeps) sweepFigures(m, gbs);
    if (sweeps) compactSweepFigures(m, gbs, gbs);
  }
  if (windows) {
    std::vector<MethodSpec> wspecs;
    for (const std::string& mn : window_methods) wspecs.push_back(parseMethod(mn, rep));
    localWindows(maps, a.reps, window_sides, wspecs);
  }
  if (map_change) mapChange(maps, a.reps, specs);
  if (seed) seedFigures();
  return 0;
}
