// The harmonic potential solver (seed 000: Laplace's equation on the free cells of an occupancy
// grid by relaxation; DESIGN.md section 4 for the numerics).
//
//   Grid<std::uint8_t> cls = ...;               // 0 free, anything else blocked (cspace::kFree)
//   harmonic::SolverOptions opt;                 // SOR, log space, sound stopping rule
//   harmonic::HarmonicSolver solver(cls, goal, opt);
//   harmonic::SolveResult r = solver.solve();    // or solve(budget) repeatedly: anytime
//   const Grid<double>& logu = solver.logField();   // log u, goal 0, -inf on blocked cells
//
// The unknowns are the free cells 4-connected to the goal (the 5-point stencil's connectivity);
// other free cells are unreachable and stay at u = 0. Boundary conditions: Dirichlet (obstacles,
// unknown cells and the map border u = 0, the goal u = 1), or Neumann at obstacles (zero normal
// derivative: a cell is the mean of its non-blocked neighbours) with the goal u = 1 and one or
// more sink cells u = 0 (a pure-Neumann problem has the constant solution).
//
// Methods (one iteration = one sweep over all unknowns, except ADI: one row pass + one column
// pass): Jacobi (reference), Gauss-Seidel, SOR (omega automatic or given), red-black SOR
// (optionally on two threads), ADI line relaxation (tridiagonal line solves by the Thomas
// algorithm, alternating rows and columns, over-relaxed). GS and SOR alternate the four sweep
// orderings (+x+y, -x-y, +x-y, -x+y) so that the field spreads from the goal in every direction.
// In log space every Thomas step adds positive terms only (the system is an M-matrix), so the
// line solve is done exactly with log-sum-exp as well.
//
// Stopping rules (docs/harmonic.md):
//   kMaxChange  the seed's: the largest change of u (linear, goal-high units) between two
//               iterations is below max_change_tolerance. Not an error bound: far cells have
//               u ~ 1e-100 and their change is always "small"; it stops with regions unreached.
//   kResidual   the largest relative residual |avg(u_n) - u_i| / u_i (in log space: the
//               log-sum-exp update minus the value) is below residual_tolerance, and no
//               goal-connected cell is still unreached (u = 0).
//   kDescent    kResidual and, in addition, the discrete descent certificate: every free
//               goal-connected cell except the goal has an 8-neighbour (no corner cutting) with
//               strictly larger u, so best-neighbour descent reaches the goal from every cell.
//               Sound for descent; the default.
//   kCertificate the discrete descent certificate alone (no cell unreached): the earliest
//               usable field (anytime use); no accuracy bound.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <queue>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "harmonic_nav/core/grid.hpp"
#include "harmonic_nav/core/harmonic/field.hpp"

namespace harmonic_nav {
namespace harmonic {

/// kAuto (the default) resolves at construction: kMultigrid on the scaled storage, kSor on the
/// others (HarmonicSolver::options() reports the resolved method).
enum class Method { kJacobi, kGaussSeidel, kSor, kRedBlackSor, kAdi, kMultigrid, kAuto };
enum class Boundary { kDirichlet, kNeumann };
enum class StopRule { kMaxChange, kResidual, kDescent, kCertificate };
enum class InitialGuess {
  kCold,               ///< u = 0 everywhere but the goal
  kSummedPotential,    ///< the seed's classical summed potential (conic well + Khatib repulsion)
  kDistanceTransform,  ///< log u = -(clearance-weighted geodesic distance to the goal)
  /// The earliest usable field: log u = -kFastDecay * D, D the 8-neighbour (no corner cutting)
  /// geodesic distance with chamfer weights 5/7 by an integer bucket queue, found in the same
  /// pass that finds the unknowns. Certified by construction (every cell's predecessor has a
  /// smaller D and is an allowed move). The setup refinement needs (runs, coefficients,
  /// clearance, multigrid hierarchy) is deferred to the first call that needs it (solve,
  /// evaluate, setLogField, applyInitialGuess, updateMap), which restarts from the
  /// distance-transform guess (the scale multigrid needs). docs/harmonic.md "Target (a)".
  kFastDistance,
};
enum class SolveStatus {
  kConverged,        ///< the stopping rule holds
  kIterationBudget,  ///< stopped by the iteration budget (resumable)
  kTimeBudget,       ///< stopped by the time budget (resumable)
  kInvalidGoal,      ///< goal outside the grid or on a blocked cell
  kNoSink,           ///< Neumann problem without a sink cell connected to the goal
  kDiverged,         ///< a value became NaN or left [log 0, log 1 + slack]
};

inline const char* toString(Method m) {
  switch (m) {
    case Method::kJacobi: return "jacobi";
    case Method::kGaussSeidel: return "gauss_seidel";
    case Method::kSor: return "sor";
    case Method::kRedBlackSor: return "red_black_sor";
    case Method::kAdi: return "adi";
    case Method::kMultigrid: return "multigrid";
    case Method::kAuto: return "auto";
  }
  return "?";
}
inline Method methodFromString(const std::string& s) {
  if (s == "jacobi") return Method::kJacobi;
  if (s == "gauss_seidel" || s == "gs") return Method::kGaussSeidel;
  if (s == "sor") return Method::kSor;
  if (s == "red_black_sor" || s == "rbsor") return Method::kRedBlackSor;
  if (s == "adi") return Method::kAdi;
  if (s == "multigrid" || s == "mg") return Method::kMultigrid;
  if (s == "auto") return Method::kAuto;
  throw std::invalid_argument(
      "method must be jacobi, gauss_seidel, sor, red_black_sor, adi, multigrid or auto (got '" + s + "')");
}
inline const char* toString(Boundary b) { return b == Boundary::kDirichlet ? "dirichlet" : "neumann"; }
inline const char* toString(StopRule r) {
  switch (r) {
    case StopRule::kMaxChange: return "max_change";
    case StopRule::kResidual: return "residual";
    case StopRule::kDescent: return "descent";
    case StopRule::kCertificate: return "certificate";
  }
  return "?";
}
inline StopRule stopRuleFromString(const std::string& s) {
  if (s == "max_change") return StopRule::kMaxChange;
  if (s == "residual") return StopRule::kResidual;
  if (s == "descent") return StopRule::kDescent;
  if (s == "certificate") return StopRule::kCertificate;
  throw std::invalid_argument("stop rule must be max_change, residual, descent or certificate (got '" +
                              s + "')");
}
inline const char* toString(InitialGuess g) {
  switch (g) {
    case InitialGuess::kCold: return "cold";
    case InitialGuess::kSummedPotential: return "summed_potential";
    case InitialGuess::kDistanceTransform: return "distance_transform";
    case InitialGuess::kFastDistance: return "fast_distance";
  }
  return "?";
}
inline InitialGuess initialGuessFromString(const std::string& s) {
  if (s == "cold") return InitialGuess::kCold;
  if (s == "summed_potential") return InitialGuess::kSummedPotential;
  if (s == "distance_transform") return InitialGuess::kDistanceTransform;
  if (s == "fast_distance") return InitialGuess::kFastDistance;
  throw std::invalid_argument(
      "initial guess must be cold, summed_potential, distance_transform or fast_distance (got '" + s + "')");
}
inline const char* toString(SolveStatus s) {
  switch (s) {
    case SolveStatus::kConverged: return "converged";
    case SolveStatus::kIterationBudget: return "iteration_budget";
    case SolveStatus::kTimeBudget: return "time_budget";
    case SolveStatus::kInvalidGoal: return "invalid_goal";
    case SolveStatus::kNoSink: return "no_sink";
    case SolveStatus::kDiverged: return "diverged";
  }
  return "?";
}

struct SolverOptions {
  /// Defaults chosen by measurement (docs/harmonic.md "Measurements"): the scaled storage (the
  /// same iterations as log storage without exp/log per update) and multigrid on it (kAuto).
  Method method = Method::kAuto;
  Representation representation = Representation::kScaled;
  Boundary boundary = Boundary::kDirichlet;
  StopRule stop_rule = StopRule::kDescent;
  InitialGuess initial_guess = InitialGuess::kDistanceTransform;
  /// [u, linear goal-high units] kMaxChange: largest change of u between iterations.
  double max_change_tolerance = 1e-6;
  /// [1, relative] kResidual / kDescent: largest |avg(u_n) - u_i| / u_i (log space: absolute
  /// log residual). For the linear storages the absolute residual is used instead.
  double residual_tolerance = 1e-6;
  /// Over-relaxation factor for kSor, kRedBlackSor and kAdi: 0 = automatic (from the largest
  /// inscribed disk of the free space, a bound that keeps omega at or below the optimum),
  /// otherwise in (0, 2).
  double omega = 0.0;
  /// [iterations] how often the stopping rule is evaluated (>= 1).
  int check_every = 10;
  /// [iterations] total limit over all solve() calls (>= 1).
  int max_iterations = 1000000;
  /// Threads for kRedBlackSor (1 or 2; others ignore it).
  int threads = 1;
  /// Alternate the four sweep orderings (GS, SOR); false: always +x+y (the textbook sweep).
  bool alternate_orderings = true;
  /// kMultigrid: Gauss-Seidel sweeps before and after the coarse-grid correction on every level
  /// (>= 1), and the factor the coarse correction is scaled by (plain aggregation under-corrects;
  /// in (0, 2], 1.5 measured best on lse_arena and Willow, docs/harmonic.md).
  int mg_smoothing = 2;
  double mg_correction = 1.5;
  /// kMultigrid: coarse-grid corrections per level, 1 = V-cycle, 2 = W-cycle (default: measured
  /// on Willow 23 W-cycles / 1.38 s cpu against 65 V-cycles / 2.29 s, maze512 122 / 1.55 s
  /// against 253 / 1.92 s).
  int mg_cycle = 2;

  /// Throws std::invalid_argument naming the bad field.
  void validate() const {
    auto bad = [](const std::string& field, double v, const std::string& why) {
      std::ostringstream s;
      s << "SolverOptions." << field << " " << why << " (got " << v << ")";
      throw std::invalid_argument(s.str());
    };
    if (!(max_change_tolerance > 0.0) || !std::isfinite(max_change_tolerance))
      bad("max_change_tolerance", max_change_tolerance, "must be a finite number > 0");
    if (!(residual_tolerance > 0.0) || !std::isfinite(residual_tolerance))
      bad("residual_tolerance", residual_tolerance, "must be a finite number > 0");
    if (!(omega == 0.0 || (omega > 0.0 && omega < 2.0)))
      bad("omega", omega, "must be 0 (automatic) or in (0, 2)");
    if (check_every < 1) bad("check_every", check_every, "must be >= 1");
    if (max_iterations < 1) bad("max_iterations", max_iterations, "must be >= 1");
    if (threads < 1 || threads > 2) bad("threads", threads, "must be 1 or 2");
    if (mg_smoothing < 1) bad("mg_smoothing", mg_smoothing, "must be >= 1");
    if (mg_cycle != 1 && mg_cycle != 2) bad("mg_cycle", mg_cycle, "must be 1 (V-cycle) or 2 (W-cycle)");
    if (!(mg_correction > 0.0 && mg_correction <= 2.0))
      bad("mg_correction", mg_correction, "must be in (0, 2]");
    if (method == Method::kMultigrid && representation != Representation::kScaled)
      throw std::invalid_argument(
          std::string("SolverOptions.method multigrid needs representation scaled (got ") +
          toString(representation) + ")");
    if (boundary == Boundary::kNeumann && representation == Representation::kLinearGoalLow)
      throw std::invalid_argument(
          "SolverOptions.boundary neumann needs representation log or linear (goal-low storage "
          "gives blocked cells the value 1, which a Neumann mean must leave out)");
  }
};

/// Limits of one solve() call; 0 means no limit of that kind (the options' max_iterations
/// still applies).
struct Budget {
  int iterations = 0;    ///< [iterations] in this call
  double time_ms = 0.0;  ///< [ms] wall clock in this call (checked after every iteration)
};

struct SolveResult {
  SolveStatus status = SolveStatus::kIterationBudget;
  int iterations = 0;          ///< in this call
  int total_iterations = 0;    ///< since construction (or the last reset)
  double residual = std::numeric_limits<double>::infinity();  ///< at the last check (see options)
  double max_change = std::numeric_limits<double>::infinity();  ///< [u] at the last check
  std::size_t unknowns = 0;    ///< free cells 4-connected to the goal
  std::size_t unreached = 0;   ///< of those, cells still at u = 0 at the last check
  std::size_t no_descent = 0;  ///< cells without a strictly better neighbour at the last check
  bool descent_certified = false;  ///< the discrete descent certificate held at the last check
  double omega = 1.0;          ///< the relaxation factor used
  double time_ms = 0.0;        ///< this call
  double updates = 0.0;        ///< cell updates in this call (for flop counts)
  int rebases = 0;             ///< kScaled: rebases of the scale D since construction

  bool converged() const { return status == SolveStatus::kConverged; }
  std::string summary() const {
    std::ostringstream s;
    s << toString(status) << ": " << iterations << " iterations (" << total_iterations
      << " total), residual " << residual << ", max change " << max_change << ", " << unreached
      << " of " << unknowns << " unknowns unreached, " << no_descent
      << " without descent, omega " << omega << ", " << time_ms << " ms";
    return s.str();
  }
};

/// A change of the map for warm starts: the cell becomes blocked or free.
struct CellChange {
  Cell cell;
  bool blocked = true;
};

constexpr double kPi = 3.14159265358979323846;

namespace detail {

// Storage policies. Each gives the fixed values and the algebra of the 5-point mean.
struct LogRep {
  static constexpr Representation kRep = Representation::kLog;
  static double low() { return kNegInf; }
  static double high() { return 0.0; }
  // mean of the neighbours with weight 1/deg, deg given as log(deg)
  // exp for log-sum-exp terms: below e^-40 a term cannot change a sum that holds 1 (double
  // epsilon 1.1e-16), and skipping it avoids exp's slow subnormal range.
  static double ex(double x) { return x < -40.0 ? 0.0 : std::exp(x); }
  static double mean4(double a, double b, double c, double d, double log_deg) {
    const double m = std::max(std::max(a, b), std::max(c, d));
    if (m == kNegInf) return kNegInf;
    return m + std::log(ex(a - m) + ex(b - m) + ex(c - m) + ex(d - m)) - log_deg;
  }
  static double add(double a, double b) { return logSumExp(a, b); }
  static double scale(double a, double log_factor) { return a + log_factor; }
  // Over-relaxation in log space: exactly linear over-relaxation of u, u' = u + omega (g - u),
  // written relative to u: v' = v + log1p(omega * expm1(g - v)). (Scaling the log step,
  // v + omega (g - v), is not equivalent: it overshoots upwards more than downwards and drifts
  // to u > 1 -- measured, it diverges on real maps.) Where linear SOR would make u negative the
  // step is taken unrelaxed (Gauss-Seidel). Tiny steps use the first-order form.
  static double relax(double old_v, double new_v, double omega) {
    const double d = new_v - old_v;
    if (d == 0.0 || old_v == kNegInf || new_v == kNegInf) return new_v;
    // |d| < 1e-3: the first-order form; it differs from the exact one by omega (omega - 1) d^2 / 2
    // per step, which vanishes at the fixed point (the fixed point is the same).
    if (d < 1e-3 && d > -1e-3) return old_v + omega * d;
    const double t = omega * std::expm1(d);
    if (!(t > -0.999999)) return new_v;
    return old_v + std::log1p(t);
  }
  // change in storage units, and the residual measure
  static double delta(double old_v, double new_v) {
    if (old_v == new_v) return 0.0;
    if (old_v == kNegInf || new_v == kNegInf) return std::numeric_limits<double>::infinity();
    return std::abs(new_v - old_v);
  }
  static double linearDelta(double old_v, double new_v) {
    return std::abs(std::exp(new_v) - std::exp(old_v));
  }
  static bool unreached(double v) { return v == kNegInf; }
  static double toLog(double v) { return v; }
  static double fromLog(double lv) { return lv; }
};

struct LinearRep {
  static constexpr Representation kRep = Representation::kLinear;
  static double low() { return 0.0; }
  static double high() { return 1.0; }
  static double mean4(double a, double b, double c, double d, double inv_deg) {
    return (a + b + c + d) * inv_deg;
  }
  static double add(double a, double b) { return a + b; }
  static double scale(double a, double factor) { return a * factor; }
  static double relax(double old_v, double new_v, double omega) {
    return old_v + omega * (new_v - old_v);
  }
  static double delta(double old_v, double new_v) { return std::abs(new_v - old_v); }
  static double linearDelta(double old_v, double new_v) { return std::abs(new_v - old_v); }
  static bool unreached(double v) { return v == 0.0; }
  static double toLog(double v) { return harmonic::toLog(v, kRep); }
  static double fromLog(double lv) { return harmonic::fromLog(lv, kRep); }
};

// w = 1 - u: goal 0, obstacles 1; the same linear algebra with other fixed values.
struct LinearGoalLowRep : LinearRep {
  static constexpr Representation kRep = Representation::kLinearGoalLow;
  static double low() { return 1.0; }
  static double high() { return 0.0; }
  static bool unreached(double v) { return v == 1.0; }
  static double toLog(double v) { return harmonic::toLog(v, kRep); }
  static double fromLog(double lv) { return harmonic::fromLog(lv, kRep); }
};

struct Run {
  int line;  // row (rows) or column (columns)
  int a, b;  // [a, b) along the line
};

// One coarse level of the aggregation multigrid on the scaled system (Method::kMultigrid): a
// padded (W+2) x (H+2) grid like the solver's; on active cells d_p x_p - sum_n c_pn x_n = b_p.
struct MgLevel {
  int W = 0, H = 0;
  long S = 0;
  std::size_t active = 0;
  std::vector<std::uint8_t> act, inc;  // inc: the cell takes part in the next coarser aggregate
  std::vector<double> d, cE, cW, cN, cS, x, b, r, D, rho, id;  // id = 1 / d
  std::size_t pad(int X, int Y) const {
    return static_cast<std::size_t>(Y + 1) * static_cast<std::size_t>(S) + static_cast<std::size_t>(X + 1);
  }
  void alloc(int w, int h) {
    W = w;
    H = h;
    S = W + 2;
    const std::size_t n = static_cast<std::size_t>(S) * static_cast<std::size_t>(H + 2);
    act.assign(n, 0);
    inc.assign(n, 0);
    for (auto* v : {&d, &cE, &cW, &cN, &cS, &x, &b, &r, &rho, &id}) v->assign(n, 0.0);
    D.assign(n, std::numeric_limits<double>::infinity());
  }
  void sweep(bool fwd) {
    const long N = S * (H + 2);
    double* X = x.data();
    // the cell just updated enters last (one multiply-add on the loop-carried chain)
    if (fwd) {
      for (long p = S; p < N - S; ++p)
        if (act[p]) X[p] = ((b[p] + cE[p] * X[p + 1] + cN[p] * X[p + S] + cS[p] * X[p - S]) + cW[p] * X[p - 1]) * id[p];
    } else {
      for (long p = N - S - 1; p >= S; --p)
        if (act[p]) X[p] = ((b[p] + cW[p] * X[p - 1] + cN[p] * X[p + S] + cS[p] * X[p - S]) + cE[p] * X[p + 1]) * id[p];
    }
  }
  void residual() {
    const long N = S * (H + 2);
    for (long p = S; p < N - S; ++p)
      r[p] = act[p] ? b[p] + cE[p] * x[p + 1] + cW[p] * x[p - 1] + cN[p] * x[p + S] + cS[p] * x[p - S] -
                          d[p] * x[p]
                    : 0.0;
  }
};

// The finer level seen by mgCoarsen (the solver's own arrays for the finest level: d = 1).
struct MgFine {
  int W, H;
  long S;
  const std::uint8_t* act;
  const double* d;  // nullptr: 1 everywhere
  const double *cE, *cW, *cN, *cS, *D;
  std::uint8_t* inc;
  double* rho;
};

// Galerkin coarsening by 2x2 aggregates. The coarse scale is the smallest D of the aggregate;
// restriction weights rho_p = exp(-2 (D_p - D_I)) make the coarse operator the scaled image of
// the symmetric u-space Galerkin product (so its diagonal is positive); prolongation is piecewise
// constant in w. Cells whose scale lies more than `thr` above the aggregate's (the other side of
// a thin wall, far downstream) are left out of it: a constant correction would be wrong there.
inline void mgCoarsen(const MgFine& f, double thr, MgLevel& c) {  // c's storage is reused
  c.active = 0;
  c.alloc((f.W + 1) / 2, (f.H + 1) / 2);
  auto fp = [&](int X, int Y) {
    return static_cast<std::size_t>(Y + 1) * static_cast<std::size_t>(f.S) + static_cast<std::size_t>(X + 1);
  };
  for (int Y = 0; Y < f.H; ++Y)
    for (int X = 0; X < f.W; ++X) {
      const std::size_t p = fp(X, Y);
      if (f.act[p]) {
        const std::size_t q = c.pad(X / 2, Y / 2);
        c.D[q] = std::min(c.D[q], f.D[p]);
      }
    }
  for (int Y = 0; Y < f.H; ++Y)
    for (int X = 0; X < f.W; ++X) {
      const std::size_t p = fp(X, Y);
      f.inc[p] = f.act[p] && f.D[p] - c.D[c.pad(X / 2, Y / 2)] <= thr;
      f.rho[p] = f.inc[p] ? std::exp(-2.0 * (f.D[p] - c.D[c.pad(X / 2, Y / 2)])) : 0.0;
    }
  const long S = f.S;
  for (int Y = 0; Y < f.H; ++Y)
    for (int X = 0; X < f.W; ++X) {
      const std::size_t p = fp(X, Y);
      if (!f.inc[p]) continue;
      const int CX = X / 2, CY = Y / 2;
      const std::size_t q = c.pad(CX, CY);
      c.act[q] = 1;
      const double rh = f.rho[p];
      c.d[q] += rh * (f.d ? f.d[p] : 1.0);
      auto add = [&](double cf, int NX, int NY, std::size_t np) {
        if (cf == 0.0 || !f.inc[np]) return;
        cf *= rh;
        const int DX = NX / 2 - CX, DY = NY / 2 - CY;
        if (DX == 0 && DY == 0) c.d[q] -= cf;
        else if (DX == 1) c.cE[q] += cf;
        else if (DX == -1) c.cW[q] += cf;
        else if (DY == 1) c.cN[q] += cf;
        else c.cS[q] += cf;
      };
      add(f.cE[p], X + 1, Y, p + 1);
      add(f.cW[p], X - 1, Y, p - 1);
      add(f.cN[p], X, Y + 1, p + static_cast<std::size_t>(S));
      add(f.cS[p], X, Y - 1, p - static_cast<std::size_t>(S));
    }
  for (std::size_t q = 0; q < c.act.size(); ++q) {
    // positive in exact arithmetic (a diagonal entry of an SPD Galerkin product); a cell that
    // rounds to <= 0 is simply left out of the coarse correction
    if (c.act[q] && !(c.d[q] > 1e-300)) c.act[q] = 0;
    if (c.act[q]) {
      ++c.active;
      c.id[q] = 1.0 / c.d[q];
    }
  }
}

}  // namespace detail

/// Chamfer (3-4) distance [cells] from every cell to the nearest blocked cell or the map border
/// (the cell just outside the grid); blocked cells 0. Used by the guesses and the automatic omega.
inline Grid<float> chamferClearance(const Grid<std::uint8_t>& blocked_mask) {
  const GridInfo& info = blocked_mask.info();
  const int W = info.width, H = info.height;
  const float big = 1e9f;
  Grid<float> d(info, big);
  for (std::size_t i = 0; i < d.size(); ++i)
    if (blocked_mask[i]) d[i] = 0.0f;
  auto at = [&](int x, int y) -> float {
    if (x < 0 || y < 0 || x >= W || y >= H) return 0.0f;  // the border is an obstacle
    return d(x, y);
  };
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      float v = d(x, y);
      if (v == 0.0f) continue;
      v = std::min({v, at(x - 1, y) + 1.0f, at(x, y - 1) + 1.0f, at(x - 1, y - 1) + 1.41421356f,
                    at(x + 1, y - 1) + 1.41421356f});
      d(x, y) = v;
    }
  for (int y = H - 1; y >= 0; --y)
    for (int x = W - 1; x >= 0; --x) {
      float v = d(x, y);
      if (v == 0.0f) continue;
      v = std::min({v, at(x + 1, y) + 1.0f, at(x, y + 1) + 1.0f, at(x + 1, y + 1) + 1.41421356f,
                    at(x - 1, y + 1) + 1.41421356f});
      d(x, y) = v;
    }
  return d;
}

/// The free cell (mask value 0) of largest chamfer clearance, the first in row-major order on
/// ties: a goal deep in open space (the tests and benchmarks put the goal there). {0, 0} when
/// no cell is free.
inline Cell widestFreeCell(const Grid<std::uint8_t>& blocked_mask) {
  const Grid<float> c = chamferClearance(blocked_mask);
  Cell best{0, 0};
  float bv = -1.0f;
  for (int y = 0; y < blocked_mask.height(); ++y)
    for (int x = 0; x < blocked_mask.width(); ++x)
      if (!blocked_mask(x, y) && c(x, y) > bv) {
        bv = c(x, y);
        best = Cell{x, y};
      }
  return best;
}

/// Whether the 8-neighbour move from (x, y) by (dx, dy) stays in free cells (no corner cutting).
/// `free_at(x, y)` must return false outside the grid.
template <class FreeAt>
inline bool moveAllowed(const FreeAt& free_at, int x, int y, int dx, int dy) {
  if (!free_at(x + dx, y + dy)) return false;
  if (dx != 0 && dy != 0) return free_at(x + dx, y) && free_at(x, y + dy);
  return true;
}

class HarmonicSolver {
 public:
  /// `cls`: 0 free, anything else blocked (CSpace::cls). `sinks`: extra cells held at u = 0
  /// (needed for Neumann boundaries; with Dirichlet they act as obstacles).
  /// `goal_region`: further free cells held at u = 1 with the goal (e.g. a boundary ring).
  HarmonicSolver(const Grid<std::uint8_t>& cls, Cell goal, const SolverOptions& options = {},
                 std::vector<Cell> sinks = {}, std::vector<Cell> goal_region = {})
      : options_(options), info_(cls.info()), goal_(goal), sinks_(std::move(sinks)),
        goal_region_(std::move(goal_region)) {
    if (options_.method == Method::kAuto)
      options_.method = options_.representation == Representation::kScaled ? Method::kMultigrid : Method::kSor;
    options_.validate();
    blocked_.assign(cls.size(), 0);
    for (std::size_t i = 0; i < cls.size(); ++i) blocked_[i] = cls[i] != 0;
    if (options_.initial_guess == InitialGuess::kFastDistance) {
      fastSetup();  // the usable field now, the rest at the first call that needs it
    } else {
      setup();
      applyInitialGuess(options_.initial_guess);
    }
  }

  /// Log u per unit of the fast guess's geodesic distance [1/cell] (kFastDistance).
  static constexpr double kFastDecay = 0.05;
  /// Whether the setup for refinement is still deferred (kFastDistance before the first
  /// solve / evaluate / setLogField / applyInitialGuess / updateMap).
  bool setupDeferred() const { return deferred_; }

  const SolverOptions& options() const { return options_; }
  const GridInfo& info() const { return info_; }
  Cell goal() const { return goal_; }
  bool goalValid() const { return goal_valid_; }
  std::size_t unknowns() const { return unknowns_.size(); }
  double omega() const { return omega_; }
  int totalIterations() const { return total_iterations_; }
  /// Whether the cell is free and 4-connected to the goal (an unknown of the problem).
  bool connected(const Cell& c) const {
    return info_.inBounds(c) && kind_[pad(c.x, c.y)] == kFree;
  }

  /// Runs iterations until the stopping rule holds or a budget ends; resumable (the state,
  /// sweep ordering included, carries over, so two half budgets give the field one budget gives).
  SolveResult solve(const Budget& budget = {}) {
    ensureSetup();
    SolveResult r;
    r.unknowns = unknowns_.size();
    r.omega = omega_;
    r.total_iterations = total_iterations_;
    if (!goal_valid_) {
      r.status = SolveStatus::kInvalidGoal;
      return r;
    }
    if (options_.boundary == Boundary::kNeumann && !sink_connected_) {
      r.status = SolveStatus::kNoSink;
      return r;
    }
    const auto t0 = std::chrono::steady_clock::now();
    auto elapsed = [&] {
      return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    };
    if (unknowns_.empty()) {  // the goal alone: trivially solved
      r.status = SolveStatus::kConverged;
      r.residual = 0.0;
      r.max_change = 0.0;
      r.descent_certified = true;
      return r;
    }
    for (;;) {
      if (total_iterations_ >= options_.max_iterations ||
          (budget.iterations > 0 && r.iterations >= budget.iterations)) {
        r.status = SolveStatus::kIterationBudget;
        break;
      }
      if (budget.time_ms > 0.0 && elapsed() >= budget.time_ms) {
        r.status = SolveStatus::kTimeBudget;
        break;
      }
      // a multigrid cycle costs about as much as 8 sweeps: its stop rule is checked every cycle
      const bool regular = (total_iterations_ + 1) % options_.check_every == 0;
      const bool check = options_.method == Method::kMultigrid || regular;
      // the largest change (an extra pass for multigrid) only at the regular checks or for its rule
      const bool stats = regular || (check && options_.stop_rule == StopRule::kMaxChange);
      const double max_change_u = iterate(stats);
      ++total_iterations_;
      ++r.iterations;
      r.updates += options_.method == Method::kMultigrid
                       ? mgUpdatesPerCycle()
                       : static_cast<double>(unknowns_.size()) * (options_.method == Method::kAdi ? 2.0 : 1.0);
      if (check) {
        if (stats) last_max_change_ = max_change_u;
        r.max_change = last_max_change_;
        if (hasNaN()) {
          r.status = SolveStatus::kDiverged;
          break;
        }
        if (converged(r)) {
          r.status = SolveStatus::kConverged;
          break;
        }
      }
    }
    r.total_iterations = total_iterations_;
    r.time_ms = elapsed();
    r.rebases = rebases_;
    return r;
  }

  /// Evaluates the stopping quantities now (residual, unreached, descent) without iterating.
  SolveResult evaluate() {
    ensureSetup();
    SolveResult r;
    r.unknowns = unknowns_.size();
    r.omega = omega_;
    r.total_iterations = total_iterations_;
    r.max_change = last_max_change_;
    if (!goal_valid_) {
      r.status = SolveStatus::kInvalidGoal;
      return r;
    }
    r.status = converged(r) ? SolveStatus::kConverged : SolveStatus::kIterationBudget;
    certify(r);
    return r;
  }

  /// The discrete descent certificate (and the unreached count) of the current field, without
  /// the residual and without running a deferred setup (kFastDistance: the fast guess itself).
  SolveResult certificate() const {
    SolveResult r;
    r.unknowns = unknowns_.size();
    r.omega = omega_;
    r.total_iterations = total_iterations_;
    r.max_change = last_max_change_;
    if (!goal_valid_) {
      r.status = SolveStatus::kInvalidGoal;
      return r;
    }
    std::size_t unreached = 0;
    for (std::size_t p : unknowns_)
      if (logValueAt(p) == kNegInf) ++unreached;
    r.unreached = unreached;
    certify(r);
    return r;
  }

  /// The field as log u on the grid (goal 0, -inf on blocked and unreachable cells).
  Grid<double> logField() const {
    Grid<double> out(info_, kNegInf);
    if (deferred_) {  // the fast guess: log u = -kFastDecay * D
      const double c = -kFastDecay * 0.2;
      for (int y = 0; y < info_.height; ++y) {
        const std::size_t p0 = pad(0, y);
        const std::uint8_t* kd = &kind_[p0];
        const std::int32_t* dd = fast_dist_.get() + p0;
        double* o = &out(0, y);
        for (int x = 0; x < info_.width; ++x) {
          if (kd[x] == kFree) o[x] = c * dd[x];
          else if (kd[x] == kGoal) o[x] = 0.0;
        }
      }
      return out;
    }
    for (int y = 0; y < info_.height; ++y)
      for (int x = 0; x < info_.width; ++x) {
        const std::size_t p = pad(x, y);
        if (kind_[p] == kFree || kind_[p] == kGoal) out(x, y) = logValueAt(p);
      }
    return out;
  }
  /// The field in its storage representation (see field.hpp).
  Grid<double> storedField() const {
    Grid<double> out(info_, 0.0);
    if (deferred_) {  // the storage the deferred setup would give the fast field
      for (int y = 0; y < info_.height; ++y)
        for (int x = 0; x < info_.width; ++x) {
          const std::size_t p = pad(x, y);
          const double lv = logValueAt(p);
          out(x, y) = scaled() ? (lv > kNegInf && (kind_[p] == kFree || kind_[p] == kGoal) ? 1.0 : 0.0)
                               : (kind_[p] == kFree || kind_[p] == kGoal ? fromLogValue(lv) : lowValue());
        }
      return out;
    }
    for (int y = 0; y < info_.height; ++y)
      for (int x = 0; x < info_.width; ++x) out(x, y) = v_[pad(x, y)];
    return out;
  }

  /// Replaces the field by a guess given as log u (values on blocked cells are ignored).
  /// kScaled: the scale is rebased to the guess where it is finite (D = -log u, w = 1).
  void setLogField(const Grid<double>& log_u) {
    if (!log_u.info().sameFrame(info_) && (log_u.width() != info_.width || log_u.height() != info_.height))
      throw std::invalid_argument("HarmonicSolver::setLogField: grid size differs from the map");
    ensureSetup();
    if (scaled() && sD_.size() != v_.size()) initScale();
    for (std::size_t k : unknowns_) {
      const Cell c = unpad(k);
      double lv = log_u(c.x, c.y);
      if (!(lv <= 0.0)) lv = std::isnan(lv) ? kNegInf : std::min(lv, 0.0);
      if (scaled()) {
        // w = exp(lv + D), kept finite; the rebase below moves the scale onto the guess
        v_[k] = lv == kNegInf ? 0.0 : std::exp(std::clamp(lv + sD_[k], -600.0, 600.0));
      } else {
        v_[k] = fromLogValue(lv);
      }
    }
    if (scaled()) rebaseScale();
  }

  /// Restarts from an initial guess (iteration count kept).
  void applyInitialGuess(InitialGuess g) {
    ensureSetup();
    if (g == InitialGuess::kFastDistance) {
      for (std::size_t k : unknowns_) v_[k] = lowValue();
      if (scaled()) initScale();
      if (goal_valid_) setLogField(fastDistanceGuess());
      return;
    }
    for (std::size_t k : unknowns_) v_[k] = lowValue();
    if (scaled()) initScale();  // the scale D is the distance-transform guess whatever the guess
    if (g == InitialGuess::kCold || !goal_valid_) return;
    if (scaled() && g == InitialGuess::kDistanceTransform) {
      for (std::size_t k : unknowns_) v_[k] = 1.0;  // exactly u = exp(-D)
      return;
    }
    setLogField(g == InitialGuess::kDistanceTransform ? distanceTransformGuess() : summedPotentialGuess());
  }

  /// Warm start after a map change: the changed cells become blocked or free; the rest of the
  /// field is kept. Newly connected cells start from the mean of their neighbours.
  void updateMap(const std::vector<CellChange>& changes) {
    ensureSetup();
    std::vector<double> old_log(v_.size(), kNegInf);
    for (std::size_t p = 0; p < v_.size(); ++p)
      if (kind_[p] == kFree) old_log[p] = logValueAt(p);
    std::vector<double> old_D;
    if (scaled()) old_D = sD_;
    for (const CellChange& ch : changes)
      if (info_.inBounds(ch.cell)) blocked_[info_.index(ch.cell)] = ch.blocked ? 1 : 0;
    setup();
    if (scaled()) {
      // the scale moves onto the old field (w = 1 there); cells without a finite old value keep
      // their old scale (or, new cells, the smallest neighbour's + log 4) and start at w = 0
      sD_.assign(v_.size(), 0.0);
      std::vector<std::size_t> fresh;
      for (std::size_t k : unknowns_) {
        if (old_log[k] > kNegInf) {
          sD_[k] = -old_log[k];
          v_[k] = 1.0;
        } else if (!old_D.empty() && std::isfinite(old_D[k]) && old_D[k] < 1e300) {
          sD_[k] = old_D[k];
          v_[k] = 0.0;
        } else {
          sD_[k] = std::numeric_limits<double>::infinity();
          v_[k] = 0.0;
          fresh.push_back(k);
        }
      }
      const long S = static_cast<long>(stride_);
      for (std::size_t pass = 0; pass < fresh.size() + 1; ++pass) {
        bool changed = false;
        for (std::size_t k : fresh) {
          double best = sD_[k];
          for (long o : {1L, -1L, S, -S}) {
            const std::size_t q = static_cast<std::size_t>(static_cast<long>(k) + o);
            if (kind_[q] == kGoal) best = std::min(best, std::log(4.0));
            else if (kind_[q] == kFree && std::isfinite(sD_[q])) best = std::min(best, sD_[q] + std::log(4.0));
          }
          if (best < sD_[k]) {
            sD_[k] = best;
            changed = true;
          }
        }
        if (!changed) break;
      }
      buildScaled();
      for (std::size_t k : unknowns_)
        if (v_[k] == 0.0) v_[k] = meanAt(k);
      return;
    }
    for (std::size_t k : unknowns_) v_[k] = fromLogValue(old_log[k]);
    // cells that were not unknowns before: one local averaging pass gives them a start value
    for (std::size_t k : unknowns_)
      if (old_log[k] == kNegInf) v_[k] = meanAt(k);
  }

  /// The guess log u = -D, D the geodesic distance to the goal (8-neighbour Dijkstra over the
  /// unknowns) weighted by pi / (2 * clearance): in a corridor of width w (clearance (w+1)/2)
  /// the harmonic function falls by e^(-pi/(w+1)) per cell, which this reproduces.
  Grid<double> distanceTransformGuess() const {
    Grid<double> out(info_, kNegInf);
    if (!goal_valid_) return out;
    const Grid<float> clear = chamferClearance(blockedGrid());
    const std::size_t n = kind_.size();
    const long S = static_cast<long>(stride_);
    // half the move weight per cell: a move costs len * (h_a + h_b). The decay rate per cell in
    // a strip of width w (w + 1 between the blocked cell centres that hold u = 0) is exactly
    // acosh(2 - cos(pi / (w + 1))) for the 5-point stencil. The half-width (w + 1) / 2 is
    // estimated as min(c + 1/2, (shorter run through the cell + 1) / 2), c the chamfer clearance:
    // c alone is w / 2 in an even-width corridor (measured: a 4-cell maze corridor then decays at
    // pi / 4 = 0.79 per cell instead of 0.60, e^-370 off after 2000 cells), the run lengths are
    // exact across axis-aligned corridors and c + 1/2 bounds them elsewhere.
    std::vector<int> run_x(n, 0), run_y(n, 0);
    std::vector<detail::Run> deferred_rows, deferred_cols;
    if (deferred_) buildRuns(deferred_rows, deferred_cols);
    for (const detail::Run& r : deferred_ ? deferred_rows : rows_)
      for (int t = r.a; t < r.b; ++t) run_x[pad(t, r.line)] = r.b - r.a;
    for (const detail::Run& r : deferred_ ? deferred_cols : cols_)
      for (int t = r.a; t < r.b; ++t) run_y[pad(r.line, t)] = r.b - r.a;
    std::vector<double> half(n, 0.0);
    double hmax = 1.0;
    for (int y = 0; y < info_.height; ++y)
      for (int x = 0; x < info_.width; ++x) {
        const std::size_t p = pad(x, y);
        if (kind_[p] != kFree && kind_[p] != kGoal) continue;
        const double c = std::max(1.0f, clear(x, y));
        double hw = c + 0.5;
        if (kind_[p] == kFree) hw = std::min(hw, 0.5 * (std::min(run_x[p], run_y[p]) + 1));
        hw = std::max(1.0, hw);
        half[p] = 0.5 * std::acosh(2.0 - std::cos(kPi / (2.0 * hw)));
        hmax = std::max(hmax, hw);
      }
    // Dinitz's bucket queue: every move costs at least 2 * (the smallest half weight), so with
    // buckets that wide every cell in the lowest non-empty bucket is final (exact Dijkstra, O(1)
    // per cell); the buckets are used cyclically (a move spans at most sqrt2 * 2 * acosh(2)).
    const double width = std::acosh(2.0 - std::cos(kPi / (2.0 * hmax))) * (1.0 - 1e-9);
    const std::size_t nb = static_cast<std::size_t>(std::ceil(1.41421356237 * std::acosh(2.0) / width)) + 2;
    std::vector<std::vector<std::size_t>> buckets(nb);
    std::vector<double> dist(n, std::numeric_limits<double>::infinity());
    std::vector<std::uint8_t> done(n, 0);
    std::size_t pending = 0;
    for (std::size_t p = 0; p < n; ++p)
      if (kind_[p] == kGoal) {
        dist[p] = 0.0;
        buckets[0].push_back(p);
        ++pending;
      }
    const long off[8] = {1, -1, S, -S, S + 1, S - 1, -S + 1, -S - 1};
    const double len[8] = {1, 1, 1, 1, 1.41421356237, 1.41421356237, 1.41421356237, 1.41421356237};
    for (std::size_t cur = 0; pending > 0; ++cur) {
      std::vector<std::size_t>& B = buckets[cur % nb];
      while (!B.empty()) {
        const std::size_t p = B.back();
        B.pop_back();
        --pending;
        if (done[p]) continue;
        done[p] = 1;
        const double d = dist[p];
        for (int k = 0; k < 8; ++k) {
          const std::size_t q = static_cast<std::size_t>(static_cast<long>(p) + off[k]);
          if (kind_[q] != kFree || done[q]) continue;
          if (k >= 4) {  // diagonal: no corner cutting (both side cells free)
            const long dx = (k == 4 || k == 6) ? 1 : -1, dy = k < 6 ? S : -S;
            if (kind_[static_cast<std::size_t>(static_cast<long>(p) + dx)] != kFree ||
                kind_[static_cast<std::size_t>(static_cast<long>(p) + dy)] != kFree)
              continue;
          }
          const double nd = d + len[k] * (half[p] + half[q]);
          if (nd < dist[q]) {
            dist[q] = nd;
            buckets[static_cast<std::size_t>(nd / width) % nb].push_back(q);
            ++pending;
          }
        }
      }
    }
    for (int y = 0; y < info_.height; ++y)
      for (int x = 0; x < info_.width; ++x) {
        const std::size_t p = pad(x, y);
        if (kind_[p] == kGoal) out(x, y) = 0.0;
        else if (kind_[p] == kFree && std::isfinite(dist[p])) out(x, y) = -dist[p];
      }
    return out;
  }

  /// The fast guess as log u (see InitialGuess::kFastDistance): -kFastDecay * D, D the 5/7
  /// chamfer geodesic distance [cells] over the unknowns (no corner cutting).
  Grid<double> fastDistanceGuess() const {
    Grid<double> out(info_, kNegInf);
    if (!goal_valid_) return out;
    std::vector<std::uint8_t> kind = kind_;
    for (std::uint8_t& k : kind)
      if (k == kFree) k = kOpen;
    std::unique_ptr<std::int32_t[]> dist;
    fastDistance(kind, dist, nullptr);
    for (int y = 0; y < info_.height; ++y)
      for (int x = 0; x < info_.width; ++x) {
        const std::size_t p = pad(x, y);
        if (kind_[p] == kGoal) out(x, y) = 0.0;
        else if (kind_[p] == kFree && kind[p] == kFree) out(x, y) = -kFastDecay * 0.2 * dist[p];
      }
    return out;
  }

  /// The seed's classical summed potential (Khatib 1986) as a guess: a conic attractive well
  /// k_att * |x - goal| plus the repulsion eta/2 (1/rho - 1/rho0)^2 within rho0 of obstacles;
  /// log u = -(that). It ignores walls between cell and goal, so it is poor in mazes (measured).
  Grid<double> summedPotentialGuess(double k_att = 0.1, double eta = 1.0, double rho0 = 5.0) const {
    Grid<double> out(info_, kNegInf);
    if (!goal_valid_) return out;
    const Grid<float> clear = chamferClearance(blockedGrid());
    for (int y = 0; y < info_.height; ++y)
      for (int x = 0; x < info_.width; ++x) {
        const std::size_t p = pad(x, y);
        if (kind_[p] == kGoal) out(x, y) = 0.0;
        if (kind_[p] != kFree) continue;
        const double att = k_att * std::hypot(x - goal_.x, y - goal_.y);
        const double rho = std::max(0.5f, clear(x, y));
        const double rep = rho < rho0 ? 0.5 * eta * std::pow(1.0 / rho - 1.0 / rho0, 2) : 0.0;
        out(x, y) = -(att + rep);
      }
    return out;
  }

 private:
  enum Kind : std::uint8_t { kBlocked = 0, kFree = 1, kGoal = 2, kSink = 3 };

  std::size_t pad(int x, int y) const {
    return static_cast<std::size_t>(y + 1) * stride_ + static_cast<std::size_t>(x + 1);
  }
  Cell unpad(std::size_t p) const {
    return Cell{static_cast<int>(p % stride_) - 1, static_cast<int>(p / stride_) - 1};
  }
  Grid<std::uint8_t> blockedGrid() const {
    Grid<std::uint8_t> b(info_, 0);
    for (int y = 0; y < info_.height; ++y)
      for (int x = 0; x < info_.width; ++x) b(x, y) = kind_[pad(x, y)] == kFree || kind_[pad(x, y)] == kGoal ? 0 : 1;
    return b;
  }

  double lowValue() const {
    switch (options_.representation) {
      case Representation::kLog: return detail::LogRep::low();
      case Representation::kLinear: return detail::LinearRep::low();
      case Representation::kLinearGoalLow: return detail::LinearGoalLowRep::low();
      case Representation::kScaled: return 0.0;
    }
    return 0.0;
  }
  double highValue() const {
    switch (options_.representation) {
      case Representation::kLog: return detail::LogRep::high();
      case Representation::kLinear: return detail::LinearRep::high();
      case Representation::kLinearGoalLow: return detail::LinearGoalLowRep::high();
      case Representation::kScaled: return 1.0;
    }
    return 0.0;
  }
  double toLogValue(double v) const { return harmonic::toLog(v, options_.representation); }
  bool scaled() const { return options_.representation == Representation::kScaled; }
  /// log u of padded cell p (goal 0; for kScaled log w - D).
  double logValueAt(std::size_t p) const {
    if (kind_[p] == kGoal) return 0.0;
    if (deferred_) return kind_[p] == kFree ? -kFastDecay * 0.2 * fast_dist_[p] : kNegInf;
    if (!scaled()) return toLogValue(v_[p]);
    return v_[p] > 0.0 ? std::log(v_[p]) - sD_[p] : kNegInf;
  }
  double fromLogValue(double lv) const { return harmonic::fromLog(lv, options_.representation); }

  // The 5/7 chamfer geodesic distance from the goal cells by an exact integer bucket queue
  // (8 cyclic buckets: a move costs at most 7), moves without corner cutting between cells whose
  // kind is kFree, kOpen or kGoal (kOpen: free, not yet known to be goal-connected; reached
  // cells become kFree). dist: valid on the cells made kFree (and 0 on goal cells), left
  // uninitialised elsewhere (no pass over the grid). `settled`: if given, receives the settled
  // cells. Returns the number of cells settled.
  static constexpr std::uint8_t kOpen = 4;
  std::size_t fastDistance(std::vector<std::uint8_t>& kind, std::unique_ptr<std::int32_t[]>& dist,
                           std::vector<std::size_t>* settled_cells) const {
    const std::size_t n = kind.size();
    dist.reset(new std::int32_t[n]);
    const long S = static_cast<long>(stride_);
    std::vector<std::uint32_t> B[8];
    for (auto& b : B) b.reserve(4096);
    std::size_t pending = 0, settled = 0;
    for (std::size_t p = 0; p < n; ++p)
      if (kind[p] == kGoal) {
        dist[p] = 0;
        B[0].push_back(static_cast<std::uint32_t>(p));
        ++pending;
      }
    auto open = [&](std::size_t q) {
      const std::uint8_t k = kind[q];
      return k == kFree || k == kOpen || k == kGoal;
    };
    const long off[4] = {1, -1, S, -S};
    const long dg[4] = {S + 1, S - 1, -S + 1, -S - 1};
    const long sx[4] = {1, -1, 1, -1}, sy[4] = {S, S, -S, -S};
    for (std::int32_t cur = 0; pending > 0; ++cur) {
      std::vector<std::uint32_t>& b = B[cur & 7];
      for (std::size_t i = 0; i < b.size(); ++i) {  // pushes here go to other buckets (cost >= 5)
        const std::size_t p = b[i];
        --pending;
        if (dist[p] != cur) continue;  // stale entry
        ++settled;
        if (settled_cells && kind[p] == kFree) settled_cells->push_back(p);
        for (int k = 0; k < 4; ++k) {
          const std::size_t q = static_cast<std::size_t>(static_cast<long>(p) + off[k]);
          const std::uint8_t kq = kind[q];
          if (kq == kOpen || (kq == kFree && dist[q] > cur + 5)) {
            kind[q] = kFree;
            dist[q] = cur + 5;
            B[(cur + 5) & 7].push_back(static_cast<std::uint32_t>(q));
            ++pending;
          }
        }
        for (int k = 0; k < 4; ++k) {
          const std::size_t q = static_cast<std::size_t>(static_cast<long>(p) + dg[k]);
          const std::uint8_t kq = kind[q];
          if (!(kq == kOpen || (kq == kFree && dist[q] > cur + 7))) continue;
          if (!open(static_cast<std::size_t>(static_cast<long>(p) + sx[k])) ||
              !open(static_cast<std::size_t>(static_cast<long>(p) + sy[k])))
            continue;
          kind[q] = kFree;
          dist[q] = cur + 7;
          B[(cur + 7) & 7].push_back(static_cast<std::uint32_t>(q));
          ++pending;
        }
      }
      b.clear();
    }
    return settled;
  }

  // The runs of unknowns along rows and columns.
  void buildRuns(std::vector<detail::Run>& rows, std::vector<detail::Run>& cols) const {
    const int W = info_.width, H = info_.height;
    rows.clear();
    cols.clear();
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W;) {
        if (kind_[pad(x, y)] != kFree) {
          ++x;
          continue;
        }
        int b = x;
        while (b < W && kind_[pad(b, y)] == kFree) ++b;
        rows.push_back({y, x, b});
        x = b;
      }
    for (int x = 0; x < W; ++x)
      for (int y = 0; y < H;) {
        if (kind_[pad(x, y)] != kFree) {
          ++y;
          continue;
        }
        int b = y;
        while (b < H && kind_[pad(x, b)] == kFree) ++b;
        cols.push_back({x, y, b});
        y = b;
      }
  }

  // kFastDistance: the padded kinds and the unknowns from the fast guess's own search (its
  // reach over moves without corner cutting is exactly the 4-connected component of the goal),
  // the field stored as the guess; the rest of setup() waits for ensureSetup().
  void fastSetup() {
    const int W = info_.width, H = info_.height;
    stride_ = static_cast<std::size_t>(W) + 2;
    const std::size_t n = stride_ * (static_cast<std::size_t>(H) + 2);
    kind_.assign(n, kBlocked);
    goal_valid_ = info_.inBounds(goal_) && !blocked_[info_.index(goal_)];
    unknowns_.clear();
    sink_connected_ = false;
    omega_ = options_.omega > 0.0 ? options_.omega : 1.0;
    deferred_ = true;
    if (!goal_valid_) return;
    for (int y = 0; y < H; ++y) {
      const std::uint8_t* bl = &blocked_[info_.index(0, y)];
      std::uint8_t* kd = &kind_[pad(0, y)];
      for (int x = 0; x < W; ++x) kd[x] = bl[x] ? static_cast<std::uint8_t>(kBlocked) : kOpen;
    }
    // sinks are not traversed (Dirichlet: obstacles; Neumann: held at 0)
    std::vector<std::size_t> sink_cells;
    for (const Cell& s : sinks_)
      if (info_.inBounds(s) && !blocked_[info_.index(s)]) {
        kind_[pad(s.x, s.y)] = kSink;
        sink_cells.push_back(pad(s.x, s.y));
      }
    kind_[pad(goal_.x, goal_.y)] = kGoal;
    for (const Cell& c : goal_region_)
      if (info_.inBounds(c) && !blocked_[info_.index(c)]) kind_[pad(c.x, c.y)] = kGoal;
    fastDistance(kind_, fast_dist_, &unknowns_);
    // goal-region cells not 4-connected to the goal stay goal cells, as in setup()
    const long S = static_cast<long>(stride_);
    for (std::size_t p : sink_cells) {
      bool touched = false;
      for (long o : {1L, -1L, S, -S}) {
        const std::uint8_t k = kind_[static_cast<std::size_t>(static_cast<long>(p) + o)];
        touched = touched || k == kFree || k == kGoal;
      }
      if (touched) sink_connected_ = true;
      else kind_[p] = kBlocked;
    }
    // the field stays in fast_dist_ (log u = -kFastDecay D / 5) until ensureSetup(); unreached
    // free cells keep kind kOpen, which every reader treats as blocked (only kFree and kGoal count)
  }

  // The deferred part of kFastDistance: the full setup and the distance-transform guess.
  void ensureSetup() {
    if (!deferred_) return;
    deferred_ = false;
    fast_dist_.reset();
    setup();
    applyInitialGuess(InitialGuess::kDistanceTransform);
  }

  // Builds the padded kind/value arrays, the connectivity, the runs and the stencil weights.
  void setup() {
    const int W = info_.width, H = info_.height;
    stride_ = static_cast<std::size_t>(W) + 2;
    const std::size_t n = stride_ * (static_cast<std::size_t>(H) + 2);
    kind_.assign(n, kBlocked);
    goal_valid_ = info_.inBounds(goal_) && !blocked_[info_.index(goal_)];
    std::vector<std::uint8_t> is_free(n, 0);
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x)
        if (!blocked_[info_.index(x, y)]) is_free[pad(x, y)] = 1;
    for (const Cell& s : sinks_)
      if (info_.inBounds(s)) is_free[pad(s.x, s.y)] = 2;  // sink
    unknowns_.clear();
    sink_connected_ = false;
    const long S = static_cast<long>(stride_);
    const long off[4] = {1, -1, S, -S};
    if (goal_valid_) {
      const std::size_t g = pad(goal_.x, goal_.y);
      kind_[g] = kGoal;
      std::vector<std::size_t> stack{g};
      for (const Cell& c : goal_region_)
        if (info_.inBounds(c) && !blocked_[info_.index(c)] && kind_[pad(c.x, c.y)] != kGoal) {
          kind_[pad(c.x, c.y)] = kGoal;
          stack.push_back(pad(c.x, c.y));
        }
      while (!stack.empty()) {
        const std::size_t p = stack.back();
        stack.pop_back();
        for (long o : off) {
          const std::size_t q = static_cast<std::size_t>(static_cast<long>(p) + o);
          if (kind_[q] != kBlocked) continue;
          if (is_free[q] == 1) {
            kind_[q] = kFree;
            stack.push_back(q);
          } else if (is_free[q] == 2) {
            kind_[q] = kSink;
            sink_connected_ = true;
          }
        }
      }
      for (std::size_t p = 0; p < n; ++p)
        if (kind_[p] == kFree) unknowns_.push_back(p);
    }
    // values: fixed cells low (blocked, sinks, border) or high (goal); unknowns low
    v_.assign(n, lowValue());
    for (std::size_t p = 0; p < n; ++p)
      if (kind_[p] == kGoal) v_[p] = highValue();
    // stencil weight: Dirichlet 4 neighbours; Neumann the non-blocked ones (goal, sinks, free)
    weight_.assign(n, 0.0);
    for (std::size_t p : unknowns_) {
      int deg = 4;
      if (options_.boundary == Boundary::kNeumann) {
        deg = 0;
        for (long o : off)
          if (kind_[static_cast<std::size_t>(static_cast<long>(p) + o)] != kBlocked) ++deg;
      }
      weight_[p] = options_.representation == Representation::kLog ? std::log(static_cast<double>(deg))
                                                                   : 1.0 / deg;
    }
    // runs of unknowns along rows and columns
    buildRuns(rows_, cols_);
    // Thomas multipliers m_i = 1 / (d_i - m_{i-1}) per run (geometry only)
    const bool log_adi = options_.method == Method::kAdi && !scaled();
    thomas_row_.assign(log_adi ? n : 0, 0.0);
    thomas_col_.assign(log_adi ? n : 0, 0.0);
    run_singular_row_.assign(rows_.size(), 0);
    run_singular_col_.assign(cols_.size(), 0);
    auto diag = [&](std::size_t p) {
      if (options_.boundary == Boundary::kDirichlet) return 4.0;
      int deg = 0;
      for (long o : off)
        if (kind_[static_cast<std::size_t>(static_cast<long>(p) + o)] != kBlocked) ++deg;
      return static_cast<double>(deg);
    };
    auto thomas = [&](const std::vector<detail::Run>& runs, std::vector<double>& mult,
                      std::vector<std::uint8_t>& singular, bool row) {
      for (std::size_t r = 0; r < runs.size(); ++r) {
        double m_prev = 0.0;
        for (int t = runs[r].a; t < runs[r].b; ++t) {
          const std::size_t p = row ? pad(t, runs[r].line) : pad(runs[r].line, t);
          const double piv = diag(p) - m_prev;
          if (!(piv > 1e-9)) {
            singular[r] = 1;
            break;
          }
          m_prev = 1.0 / piv;
          mult[p] = options_.representation == Representation::kLog ? std::log(m_prev) : m_prev;
        }
      }
    };
    if (options_.method == Method::kAdi && !scaled()) {  // the scaled line solve factors on the fly
      thomas(rows_, thomas_row_, run_singular_row_, true);
      thomas(cols_, thomas_col_, run_singular_col_, false);
    }
    tmp_.assign(n, 0.0);
    // Automatic omega, per cell ("local SOR"): a cell with clearance c lies in an inscribed
    // disk of radius c, whose smallest Laplace eigenvalue is (2.405 / c)^2; the Jacobi
    // spectral radius of that disk, rho = 1 - lambda / 4 (line relaxation: 1 - lambda / 2),
    // gives omega = 2 / (1 + sqrt(1 - rho^2)). Open rooms get omega near 2, corridors near 1.
    // One global omega (the largest disk's) was measured to fail: over-relaxation transports
    // absolute errors from near the goal into narrow far regions, where u is e^-100 smaller,
    // and the relative error there stalls at 1e-2 (docs/harmonic.md).
    omega_cell_.assign(n, 1.0);
    omega_ = options_.omega;
    const bool relaxing = options_.method == Method::kSor || options_.method == Method::kRedBlackSor ||
                          options_.method == Method::kAdi;
    if (relaxing && options_.omega == 0.0 && !unknowns_.empty()) {
      const Grid<float> clear = chamferClearance(blockedGrid());
      double wmax = 1.0;
      for (std::size_t p : unknowns_) {
        const Cell c = unpad(p);
        const double R = std::max(1.0, static_cast<double>(clear(c.x, c.y)));
        const double lambda = std::pow(2.405 / R, 2);
        double rho = options_.method == Method::kAdi ? 1.0 - lambda / 2.0 : 1.0 - lambda / 4.0;
        rho = std::clamp(rho, 0.0, 0.999999);
        omega_cell_[p] = 2.0 / (1.0 + std::sqrt(1.0 - rho * rho));
        wmax = std::max(wmax, omega_cell_[p]);
      }
      omega_ = wmax;
    } else if (relaxing && options_.omega > 0.0) {
      for (std::size_t p : unknowns_) omega_cell_[p] = options_.omega;
    } else {
      omega_ = 1.0;
    }
    if (options_.method == Method::kJacobi || options_.method == Method::kGaussSeidel) omega_ = 1.0;
  }

  double meanAt(std::size_t p) const {
    const long S = static_cast<long>(stride_);
    const double a = v_[p - 1], b = v_[p + 1], c = v_[static_cast<std::size_t>(static_cast<long>(p) - S)],
                 d = v_[static_cast<std::size_t>(static_cast<long>(p) + S)];
    if (scaled()) return cE_[p] * b + cW_[p] * a + cS_[p] * c + cN_[p] * d;
    if (options_.representation == Representation::kLog) return detail::LogRep::mean4(a, b, c, d, weight_[p]);
    return detail::LinearRep::mean4(a, b, c, d, weight_[p]);
  }

  // One iteration; returns the largest change of u (linear units) when `stats`, else 0.
  double iterate(bool stats) {
    switch (options_.representation) {
      case Representation::kLog: return iterateRep<detail::LogRep>(stats);
      case Representation::kLinear: return iterateRep<detail::LinearRep>(stats);
      case Representation::kLinearGoalLow: return iterateRep<detail::LinearGoalLowRep>(stats);
      case Representation::kScaled: return iterateScaled(stats);
    }
    return 0.0;
  }

  template <class Rep>
  double iterateRep(bool stats) {
    const long S = static_cast<long>(stride_);
    double* v = v_.data();
    const double* w = weight_.data();
    double maxd = 0.0;
    const double* om_cell = omega_cell_.data();
    auto update = [&](std::size_t p) {
      const double g = Rep::mean4(v[p - 1], v[p + 1], v[p - S], v[p + S], w[p]);
      const double nv = Rep::relax(v[p], g, om_cell[p]);
      if (stats) maxd = std::max(maxd, Rep::linearDelta(v[p], nv));
      v[p] = nv;
    };
    const int it = total_iterations_;
    switch (options_.method) {
      case Method::kJacobi: {
        for (std::size_t p : unknowns_) tmp_[p] = Rep::mean4(v[p - 1], v[p + 1], v[p - S], v[p + S], w[p]);
        for (std::size_t p : unknowns_) {
          if (stats) maxd = std::max(maxd, Rep::linearDelta(v[p], tmp_[p]));
          v[p] = tmp_[p];
        }
        break;
      }
      case Method::kGaussSeidel:
      case Method::kSor: {
        const int ord = options_.alternate_orderings ? it % 4 : 0;
        const bool fx = ord == 0 || ord == 2, fy = ord == 0 || ord == 3;
        const std::size_t nr = rows_.size();
        // rows_ is sorted by y then x: reverse the run order for -y, each run's order for -x
        for (std::size_t r0 = 0; r0 < nr; ++r0) {
          const detail::Run& run = rows_[fy ? r0 : nr - 1 - r0];
          if (fx) {
            for (int x = run.a; x < run.b; ++x) update(pad(x, run.line));
          } else {
            for (int x = run.b - 1; x >= run.a; --x) update(pad(x, run.line));
          }
        }
        // with -y and +x the runs of one row come in reverse order: harmless (independent
        // within a row only through their ends, which are blocked)
        break;
      }
      case Method::kRedBlackSor: {
        for (int colour = 0; colour < 2; ++colour) {
          auto pass = [&](std::size_t r_begin, std::size_t r_end, double& md) {
            for (std::size_t r = r_begin; r < r_end; ++r) {
              const detail::Run& run = rows_[r];
              int x = run.a + ((run.a + run.line + colour) & 1);
              for (; x < run.b; x += 2) {
                const std::size_t p = pad(x, run.line);
                const double g = Rep::mean4(v[p - 1], v[p + 1], v[p - S], v[p + S], w[p]);
                const double nv = Rep::relax(v[p], g, om_cell[p]);
                if (stats) md = std::max(md, Rep::linearDelta(v[p], nv));
                v[p] = nv;
              }
            }
          };
          if (options_.threads == 2 && unknowns_.size() > 50000) {  // thread start-up costs ~20 us
            const std::size_t half = rows_.size() / 2;
            double md1 = 0.0, md2 = 0.0;
            std::thread t([&] { pass(half, rows_.size(), md2); });
            pass(0, half, md1);
            t.join();
            maxd = std::max({maxd, md1, md2});
          } else {
            pass(0, rows_.size(), maxd);
          }
        }
        break;
      }
      case Method::kAdi: {
        lineSweep<Rep>(rows_, thomas_row_, run_singular_row_, true, stats, maxd);
        lineSweep<Rep>(cols_, thomas_col_, run_singular_col_, false, stats, maxd);
        break;
      }
      case Method::kMultigrid:  // needs kScaled (validate() refuses other storages)
      case Method::kAuto:       // resolved at construction
        break;
    }
    return maxd;
  }

  // Line relaxation: each run solved exactly (Thomas) with the cells beside it fixed, then
  // over-relaxed with omega. In log space all Thomas terms are positive sums (log-sum-exp).
  template <class Rep>
  void lineSweep(const std::vector<detail::Run>& runs, const std::vector<double>& mult,
                 const std::vector<std::uint8_t>& singular, bool row, bool stats, double& maxd) {
    const long S = static_cast<long>(stride_);
    const long along = row ? 1 : S, across = row ? S : 1;
    double* v = v_.data();
    const double* om = omega_cell_.data();
    const bool neumann = options_.boundary == Boundary::kNeumann;
    // Neumann: blocked neighbours are left out of the sum (their value is "low" only in
    // Dirichlet); the diagonal already counts only non-blocked neighbours.
    auto side = [&](std::size_t q) { return (neumann && kind_[q] == kBlocked) ? Rep::low() : v[q]; };
    for (std::size_t r = 0; r < runs.size(); ++r) {
      const detail::Run& run = runs[r];
      const std::size_t p0 = row ? pad(run.a, run.line) : pad(run.line, run.a);
      const int len = run.b - run.a;
      if (singular[r]) {  // fall back to point relaxation
        for (int t = 0; t < len; ++t) {
          const std::size_t p = static_cast<std::size_t>(static_cast<long>(p0) + t * along);
          const double g = Rep::mean4(v[p - 1], v[p + 1], v[p - S], v[p + S], weight_[p]);
          v[p] = Rep::relax(v[p], g, om[p]);
        }
        continue;
      }
      // forward: y_t = (b_t + y_{t-1}) m_t, b_t = sum of the cells across (+ the run's ends)
      double yprev = Rep::low();
      for (int t = 0; t < len; ++t) {
        const std::size_t p = static_cast<std::size_t>(static_cast<long>(p0) + t * along);
        double b = Rep::add(side(p + static_cast<std::size_t>(across)),
                            side(static_cast<std::size_t>(static_cast<long>(p) - across)));
        if (t == 0) b = Rep::add(b, side(static_cast<std::size_t>(static_cast<long>(p) - along)));
        if (t == len - 1) b = Rep::add(b, side(static_cast<std::size_t>(static_cast<long>(p) + along)));
        yprev = Rep::scale(Rep::add(b, yprev), mult[p]);
        tmp_[p] = yprev;
      }
      // back: x_t = y_t + m_t x_{t+1}
      double xnext = Rep::low();
      for (int t = len - 1; t >= 0; --t) {
        const std::size_t p = static_cast<std::size_t>(static_cast<long>(p0) + t * along);
        const double x = t == len - 1 ? tmp_[p] : Rep::add(tmp_[p], Rep::scale(xnext, mult[p]));
        xnext = x;
        const double nv = Rep::relax(v[p], x, om[p]);
        if (stats) maxd = std::max(maxd, Rep::linearDelta(v[p], nv));
        tmp_[p] = nv;
      }
      for (int t = 0; t < len; ++t) {
        const std::size_t p = static_cast<std::size_t>(static_cast<long>(p0) + t * along);
        v[p] = tmp_[p];
      }
    }
  }

  bool hasNaN() const {
    const bool sc = scaled();
    for (std::size_t p : unknowns_)
      if (std::isnan(v_[p]) || (sc && !std::isfinite(v_[p]))) return true;
    return false;
  }

  // ---- scaled representation: u = exp(-D) w --------------------------------------------------
  static constexpr std::size_t kMgCoarsest = 64;  // active cells on the coarsest level
  static constexpr double kMgExclude = 3.0;        // aggregate members at most this above its D
  static constexpr int kMgCoarseSweeps = 20;

  // The scale D: the distance-transform guess on the unknowns, 0 at the goal, +inf elsewhere.
  void initScale() {
    sD_.assign(v_.size(), std::numeric_limits<double>::infinity());
    for (std::size_t p = 0; p < v_.size(); ++p)
      if (kind_[p] == kGoal) sD_[p] = 0.0;
    if (goal_valid_ && !unknowns_.empty()) {
      const Grid<double> g = distanceTransformGuess();
      double dmax = 0.0;
      for (std::size_t k : unknowns_) {
        const Cell c = unpad(k);
        if (std::isfinite(g(c.x, c.y))) dmax = std::max(dmax, -g(c.x, c.y));
      }
      for (std::size_t k : unknowns_) {
        const Cell c = unpad(k);
        sD_[k] = std::isfinite(g(c.x, c.y)) ? -g(c.x, c.y) : dmax + 10.0;
      }
    }
    buildScaled();
  }

  // Coefficients c_pn = exp(D_p - D_n) / deg_p toward free and goal neighbours (blocked cells,
  // sinks and the border have u = 0), exp(-D) for the linear change statistic, the hierarchy.
  void buildScaled() {
    const std::size_t n = v_.size();
    for (auto* a : {&cE_, &cW_, &cN_, &cS_, &sU_, &tmp2_}) {
      if (a->size() == n) std::fill(a->begin(), a->end(), 0.0);  // no new pages (rebases are frequent)
      else a->assign(n, 0.0);
    }
    const long S = static_cast<long>(stride_);
    auto coef = [&](std::size_t p, long o) {
      const std::size_t q = static_cast<std::size_t>(static_cast<long>(p) + o);
      if (kind_[q] != kFree && kind_[q] != kGoal) return 0.0;
      return std::exp(sD_[p] - sD_[q]) * weight_[p];
    };
    for (std::size_t k : unknowns_) {
      cE_[k] = coef(k, 1);
      cW_[k] = coef(k, -1);
      cN_[k] = coef(k, S);
      cS_[k] = coef(k, -S);
      sU_[k] = std::exp(-sD_[k]);
    }
    if (options_.method == Method::kMultigrid) mgBuild();
  }

  // D <- D - log w, w <- 1 (w kept within 1e+-250 of 1 per rebase). The coefficients follow
  // without exp: c_pn <- c_pn s_n / s_p (s = the factor taken out of w; 1 at the goal and where
  // w = 0), exp(-D) <- exp(-D) s.
  void rebaseScale() {
    ++rebases_;
    std::vector<double>& f = tmp2_;
    std::fill(f.begin(), f.end(), 1.0);
    for (std::size_t k : unknowns_)
      if (v_[k] > 0.0) {
        const double sc = std::clamp(v_[k], 1e-250, 1e250);
        sD_[k] -= std::log(sc);
        v_[k] /= sc;
        f[k] = sc;
      }
    const long S = static_cast<long>(stride_);
    for (std::size_t k : unknowns_) {
      const double inv = 1.0 / f[k];
      cE_[k] *= f[k + 1] * inv;
      cW_[k] *= f[k - 1] * inv;
      cN_[k] *= f[static_cast<std::size_t>(static_cast<long>(k) + S)] * inv;
      cS_[k] *= f[static_cast<std::size_t>(static_cast<long>(k) - S)] * inv;
      sU_[k] *= f[k];
    }
    if (options_.method == Method::kMultigrid) mgBuild();
  }
  bool needsRebase(double lo, double hi) const {
    for (std::size_t k : unknowns_)
      if (v_[k] > 0.0 && (v_[k] < lo || v_[k] > hi)) return true;
    return false;
  }

  double scaledMean(std::size_t p) const {
    const long S = static_cast<long>(stride_);
    return cE_[p] * v_[p + 1] + cW_[p] * v_[p - 1] + cN_[p] * v_[static_cast<std::size_t>(static_cast<long>(p) + S)] +
           cS_[p] * v_[static_cast<std::size_t>(static_cast<long>(p) - S)];
  }

  double iterateScaled(bool stats) {
    const long S = static_cast<long>(stride_);
    double* v = v_.data();
    const double *ce = cE_.data(), *cw = cW_.data(), *cn = cN_.data(), *cs = cS_.data();
    const double *om = omega_cell_.data(), *us = sU_.data();
    auto g_at = [&](std::size_t p) { return ce[p] * v[p + 1] + cw[p] * v[p - 1] + cn[p] * v[p + S] + cs[p] * v[p - S]; };
    // over-relaxation of u = over-relaxation of w (the scale is fixed); a step that would make
    // w negative is taken unrelaxed (Gauss-Seidel), as in log space
    auto update = [&](std::size_t p, double& md) {
      const double g = g_at(p);
      double nv = v[p] + om[p] * (g - v[p]);
      if (nv < 0.0) nv = g;
      if (stats) md = std::max(md, std::abs(nv - v[p]) * us[p]);
      v[p] = nv;
    };
    double maxd = 0.0;
    const int it = total_iterations_;
    switch (options_.method) {
      case Method::kJacobi: {
        for (std::size_t p : unknowns_) tmp_[p] = g_at(p);
        for (std::size_t p : unknowns_) {
          if (stats) maxd = std::max(maxd, std::abs(tmp_[p] - v[p]) * us[p]);
          v[p] = tmp_[p];
        }
        break;
      }
      case Method::kGaussSeidel:
      case Method::kSor: {
        const int ord = options_.alternate_orderings ? it % 4 : 0;
        const bool fx = ord == 0 || ord == 2, fy = ord == 0 || ord == 3;
        const std::size_t nr = rows_.size();
        // The cell just updated (p - 1 going +x, p + 1 going -x) enters last, so the loop-carried
        // chain is one multiply-add instead of the whole sum and relaxation (measured 10.7 ->
        // see docs/harmonic.md ns per update on Willow): u' = (1 - om) u + om (rest + c v_prev).
        auto sweepRun = [&](std::size_t p0, int len, long dir, const double* cprev, const double* cnext) {
          double md = 0.0;
          for (int t = 0; t < len; ++t) {
            const std::size_t p = static_cast<std::size_t>(static_cast<long>(p0) + dir * t);
            const double rest = cnext[p] * v[p + static_cast<std::size_t>(dir)] + cn[p] * v[p + S] + cs[p] * v[p - S];
            const double o = om[p], old = v[p];
            const double a = (old - o * old) + o * rest;
            const double g = rest + cprev[p] * v[p - static_cast<std::size_t>(dir)];
            double nv = a + (o * cprev[p]) * v[p - static_cast<std::size_t>(dir)];
            if (nv < 0.0) nv = g;
            if (stats) md = std::max(md, std::abs(nv - old) * us[p]);
            v[p] = nv;
          }
          maxd = std::max(maxd, md);
        };
        for (std::size_t r0 = 0; r0 < nr; ++r0) {
          const detail::Run& run = rows_[fy ? r0 : nr - 1 - r0];
          if (fx) sweepRun(pad(run.a, run.line), run.b - run.a, 1, cw, ce);
          else sweepRun(pad(run.b - 1, run.line), run.b - run.a, -1, ce, cw);
        }
        break;
      }
      case Method::kRedBlackSor: {
        for (int colour = 0; colour < 2; ++colour) {
          auto pass = [&](std::size_t r_begin, std::size_t r_end, double& md) {
            for (std::size_t r = r_begin; r < r_end; ++r) {
              const detail::Run& run = rows_[r];
              for (int x = run.a + ((run.a + run.line + colour) & 1); x < run.b; x += 2) update(pad(x, run.line), md);
            }
          };
          if (options_.threads == 2 && unknowns_.size() > 50000) {
            const std::size_t half = rows_.size() / 2;
            double md1 = 0.0, md2 = 0.0;
            std::thread t([&] { pass(half, rows_.size(), md2); });
            pass(0, half, md1);
            t.join();
            maxd = std::max({maxd, md1, md2});
          } else {
            pass(0, rows_.size(), maxd);
          }
        }
        break;
      }
      case Method::kAdi:
        lineSweepScaled(rows_, true, stats, maxd);
        lineSweepScaled(cols_, false, stats, maxd);
        break;
      case Method::kMultigrid:
      case Method::kAuto:  // resolved at construction
        return mgIterate(stats);
    }
    // far from 1 only after many iterations from a poor guess: move the scale onto the field
    if (stats && needsRebase(1e-100, 1e100)) rebaseScale();
    return maxd;
  }

  // Line relaxation in w: each run solved exactly (Thomas; the pivots are those of the u-space
  // M-matrix, so positive) with the cells beside it fixed, then over-relaxed.
  void lineSweepScaled(const std::vector<detail::Run>& runs, bool row, bool stats, double& maxd) {
    const long S = static_cast<long>(stride_);
    const long along = row ? 1 : S, across = row ? S : 1;
    const double* cA = row ? cW_.data() : cS_.data();  // to p - along
    const double* cB = row ? cE_.data() : cN_.data();  // to p + along
    const double* cX1 = row ? cN_.data() : cE_.data();  // to p + across
    const double* cX2 = row ? cS_.data() : cW_.data();  // to p - across
    double* v = v_.data();
    double* cp = tmp2_.data();
    double* dp = tmp_.data();
    const double *om = omega_cell_.data(), *us = sU_.data();
    auto at = [](long p) { return static_cast<std::size_t>(p); };
    for (const detail::Run& run : runs) {
      const long p0 = static_cast<long>(row ? pad(run.a, run.line) : pad(run.line, run.a));
      const int len = run.b - run.a;
      bool ok = true;
      for (int t = 0; t < len && ok; ++t) {
        const long p = p0 + t * along;
        double b = cX1[p] * v[at(p + across)] + cX2[p] * v[at(p - across)];
        if (t == 0) b += cA[p] * v[at(p - along)];
        if (t == len - 1) b += cB[p] * v[at(p + along)];
        const double a = t == 0 ? 0.0 : cA[p];
        const double den = 1.0 - (t == 0 ? 0.0 : a * cp[at(p - along)]);
        if (!(den > 1e-12)) {
          ok = false;
          break;
        }
        cp[p] = (t == len - 1 ? 0.0 : cB[p]) / den;
        dp[p] = (b + (t == 0 ? 0.0 : a * dp[at(p - along)])) / den;
      }
      if (!ok) {  // point relaxation instead
        for (int t = 0; t < len; ++t) {
          const std::size_t p = at(p0 + t * along);
          const double g = scaledMean(p);
          double nv = v[p] + om[p] * (g - v[p]);
          if (nv < 0.0) nv = g;
          if (stats) maxd = std::max(maxd, std::abs(nv - v[p]) * us[p]);
          v[p] = nv;
        }
        continue;
      }
      double xnext = 0.0;
      for (int t = len - 1; t >= 0; --t) {
        const std::size_t p = at(p0 + t * along);
        const double x = dp[p] + cp[p] * xnext;
        xnext = x;
        double nv = v[p] + om[p] * (x - v[p]);
        if (nv < 0.0) nv = x;
        if (stats) maxd = std::max(maxd, std::abs(nv - v[p]) * us[p]);
        dp[p] = nv;
      }
      for (int t = 0; t < len; ++t) {
        const std::size_t p = at(p0 + t * along);
        v[p] = dp[p];
      }
    }
  }

  // Gauss-Seidel in w over the row runs, forward (+x+y) or backward (-x-y).
  void gsScaled(bool fwd) {
    const long S = static_cast<long>(stride_);
    double* v = v_.data();
    const double *ce = cE_.data(), *cw = cW_.data(), *cn = cN_.data(), *cs = cS_.data();
    // the freshly updated neighbour last: one multiply-add on the loop-carried chain
    auto upF = [&](std::size_t p) { v[p] = (ce[p] * v[p + 1] + cn[p] * v[p + S] + cs[p] * v[p - S]) + cw[p] * v[p - 1]; };
    auto upB = [&](std::size_t p) { v[p] = (cw[p] * v[p - 1] + cn[p] * v[p + S] + cs[p] * v[p - S]) + ce[p] * v[p + 1]; };
    const std::size_t nr = rows_.size();
    if (fwd) {
      for (std::size_t r = 0; r < nr; ++r)
        for (int x = rows_[r].a; x < rows_[r].b; ++x) upF(pad(x, rows_[r].line));
    } else {
      for (std::size_t r = nr; r-- > 0;)
        for (int x = rows_[r].b - 1; x >= rows_[r].a; --x) upB(pad(x, rows_[r].line));
    }
  }

  // Aggregation multigrid hierarchy on the scaled system (rebuilt with every rebase).
  void mgBuild() {
    // keep the old levels' storage for reuse (a rebase rebuilds the hierarchy)
    for (std::size_t i = 0; i < mg_.size(); ++i) {
      if (mg_spare_.size() <= i) mg_spare_.resize(i + 1);
      mg_spare_[i] = std::move(mg_[i]);
    }
    mg_.clear();
    const std::size_t n = v_.size();
    if (mg_act0_.size() != n) {
      mg_act0_.assign(n, 0);
      mg_inc0_.assign(n, 0);
      mg_rho0_.assign(n, 0.0);
    } else {
      std::fill(mg_act0_.begin(), mg_act0_.end(), 0);
    }
    for (std::size_t k : unknowns_) mg_act0_[k] = 1;
    if (unknowns_.size() <= kMgCoarsest) return;
    detail::MgFine f{info_.width, info_.height, static_cast<long>(stride_), mg_act0_.data(), nullptr,
                     cE_.data(), cW_.data(), cN_.data(), cS_.data(), sD_.data(), mg_inc0_.data(),
                     mg_rho0_.data()};
    auto next = [&]() {
      detail::MgLevel c;
      if (mg_.size() < mg_spare_.size()) c = std::move(mg_spare_[mg_.size()]);
      return c;
    };
    {
      detail::MgLevel c = next();
      detail::mgCoarsen(f, kMgExclude, c);
      mg_.push_back(std::move(c));
    }
    while (mg_.back().active > kMgCoarsest && mg_.back().W >= 4 && mg_.back().H >= 4 && mg_.size() < 24) {
      detail::MgLevel& b = mg_.back();
      detail::MgFine g{b.W, b.H, b.S, b.act.data(), b.d.data(), b.cE.data(), b.cW.data(), b.cN.data(),
                       b.cS.data(), b.D.data(), b.inc.data(), b.rho.data()};
      detail::MgLevel c = next();
      detail::mgCoarsen(g, kMgExclude, c);
      mg_.push_back(std::move(c));
    }
  }

  double mgUpdatesPerCycle() const {
    const double per = 2.0 * options_.mg_smoothing + 2.0;  // sweeps + residual + transfers
    double u = static_cast<double>(unknowns_.size()) * (mg_.empty() ? 2.0 * options_.mg_smoothing : per);
    double visits = 1.0;  // a W-cycle visits level l 2^l times
    for (std::size_t l = 0; l < mg_.size(); ++l) {
      visits *= options_.mg_cycle;
      u += visits * static_cast<double>(mg_[l].active) * (l + 1 == mg_.size() ? kMgCoarseSweeps : per);
    }
    return u;
  }

  void mgCycle(std::size_t l) {
    detail::MgLevel& f = mg_[l];
    const int sm = options_.mg_smoothing;
    if (l + 1 == mg_.size()) {
      for (int k = 0; k < kMgCoarseSweeps; ++k) f.sweep(k % 2 == 0);
      return;
    }
    for (int k = 0; k < sm; ++k) f.sweep(k % 2 == 0);
    f.residual();
    detail::MgLevel& c = mg_[l + 1];
    std::fill(c.b.begin(), c.b.end(), 0.0);
    std::fill(c.x.begin(), c.x.end(), 0.0);
    for (int Y = 0; Y < f.H; ++Y)
      for (int X = 0; X < f.W; ++X) {
        const std::size_t p = f.pad(X, Y);
        if (f.inc[p]) c.b[c.pad(X / 2, Y / 2)] += f.rho[p] * f.r[p];
      }
    for (int k = 0; k < options_.mg_cycle; ++k) mgCycle(l + 1);  // V (1) or W (2)
    const double alpha = options_.mg_correction;
    for (int Y = 0; Y < f.H; ++Y)
      for (int X = 0; X < f.W; ++X) {
        const std::size_t p = f.pad(X, Y);
        if (f.inc[p]) f.x[p] += alpha * c.x[c.pad(X / 2, Y / 2)];
      }
    for (int k = 0; k < sm; ++k) f.sweep(k % 2 == 1);
  }

  // One cycle (V or W, mg_cycle): Gauss-Seidel in w, the coarse correction (limited to w/2 down and 2w up per
  // cycle, so w stays positive while the scale is still far off), Gauss-Seidel; then a rebase
  // when w has left [e^-2, e^2] (measured: [1/e, e] rebased 15 times in 63 cycles on Willow,
  // [e^-2, e^2] 8 times in 65, 9% less CPU; on maze512 27 instead of 52 rebases, 17% less).
  double mgIterate(bool stats) {
    if (stats) std::copy(v_.begin(), v_.end(), tmp2_.begin());
    const int sm = options_.mg_smoothing;
    for (int k = 0; k < sm; ++k) gsScaled(k % 2 == 0);
    if (!mg_.empty()) {
      for (std::size_t k : unknowns_) tmp_[k] = scaledMean(k) - v_[k];
      detail::MgLevel& c = mg_[0];
      std::fill(c.b.begin(), c.b.end(), 0.0);
      std::fill(c.x.begin(), c.x.end(), 0.0);
      const int W = info_.width, H = info_.height;
      for (int Y = 0; Y < H; ++Y)
        for (int X = 0; X < W; ++X) {
          const std::size_t p = pad(X, Y);
          if (mg_inc0_[p]) c.b[c.pad(X / 2, Y / 2)] += mg_rho0_[p] * tmp_[p];
        }
      for (int k = 0; k < options_.mg_cycle; ++k) mgCycle(0);
      const double alpha = options_.mg_correction;
      for (int Y = 0; Y < H; ++Y)
        for (int X = 0; X < W; ++X) {
          const std::size_t p = pad(X, Y);
          if (!mg_inc0_[p]) continue;
          double e = alpha * c.x[c.pad(X / 2, Y / 2)];
          const double w = v_[p];
          if (w > 0.0 && e > 2.0 * w) e = 2.0 * w;
          if (e < -0.5 * w) e = -0.5 * w;
          v_[p] = w + e;
        }
    }
    for (int k = 0; k < sm; ++k) gsScaled(k % 2 == 1);
    double maxd = 0.0;
    if (stats)
      for (std::size_t k : unknowns_) maxd = std::max(maxd, std::abs(v_[k] - tmp2_[k]) * sU_[k]);
    // Stagnation guard: the limited correction can settle into a 2-cycle (measured on a 128^2
    // intel_lab window: residual stuck at 2.4e-2, no rebase due); a rebase rebuilds the hierarchy
    // on the current field and breaks it. Residuals of the last three checks (every cycle).
    const bool stagnant = res_hist_[0] < std::numeric_limits<double>::infinity() && res_hist_[2] >= 0.99 * res_hist_[0];
    if (stagnant || needsRebase(1.0 / 7.38905609893065, 7.38905609893065)) {
      rebaseScale();
      res_hist_[0] = res_hist_[1] = res_hist_[2] = std::numeric_limits<double>::infinity();
    }
    return maxd;
  }

  // Residual and unreached count; then the stopping rule.
  bool converged(SolveResult& r) {
    r.max_change = last_max_change_;
    if (options_.stop_rule == StopRule::kMaxChange) {
      residualPass(r);
      return last_max_change_ <= options_.max_change_tolerance;
    }
    residualPass(r);
    if (options_.stop_rule == StopRule::kCertificate) return r.unreached == 0 && certify(r);
    if (r.unreached > 0 || !(r.residual <= options_.residual_tolerance)) return false;
    if (options_.stop_rule == StopRule::kResidual) return true;
    return certify(r);
  }

  void residualPass(SolveResult& r) const {
    double res = 0.0;
    std::size_t unreached = 0;
    const bool lg = options_.representation == Representation::kLog;
    const bool goal_low = options_.representation == Representation::kLinearGoalLow;
    for (std::size_t p : unknowns_) {
      const double g = meanAt(p);
      const double vp = v_[p];
      if (scaled()) {  // exactly |mean(u_n) - u_i| / u_i
        if (vp == 0.0) {
          ++unreached;
          if (g != 0.0) res = std::numeric_limits<double>::infinity();
          continue;
        }
        res = std::max(res, std::abs(g - vp) / vp);
      } else if (lg) {
        if (vp == kNegInf) {
          ++unreached;
          if (g != kNegInf) res = std::numeric_limits<double>::infinity();
          continue;
        }
        res = std::max(res, std::abs(g - vp));
      } else {
        if (goal_low ? vp == 1.0 : vp == 0.0) ++unreached;
        res = std::max(res, std::abs(g - vp));
      }
    }
    r.residual = res;
    r.unreached = unreached;
    res_hist_[0] = res_hist_[1];
    res_hist_[1] = res_hist_[2];
    res_hist_[2] = res;
  }

  // The discrete descent certificate on log u: every unknown has an allowed 8-neighbour move to
  // a strictly larger value (the goal counts; sinks and blocked cells do not).
  bool certify(SolveResult& r) const {
    std::size_t bad = 0;
    const long S = static_cast<long>(stride_);
    const bool sc = scaled() || deferred_;  // deferred: the field lives in fast_dist_
    if (sc) {
      lg_.resize(kind_.size());
      for (std::size_t p : unknowns_) lg_[p] = logValueAt(p);
    }
    auto lv = [&](std::size_t p) {
      return kind_[p] == kGoal ? 0.0 : (kind_[p] == kFree ? (sc ? lg_[p] : toLogValue(v_[p])) : kNegInf);
    };
    auto open = [&](std::size_t p) { return kind_[p] == kFree || kind_[p] == kGoal; };
    for (std::size_t p : unknowns_) {
      const double here = lv(p);
      bool ok = false;
      for (int k = 0; k < 8 && !ok; ++k) {
        const int dx = kNeighbourDx[k], dy = kNeighbourDy[k];
        const std::size_t q = static_cast<std::size_t>(static_cast<long>(p) + dx + dy * S);
        if (!open(q)) continue;
        if (dx != 0 && dy != 0 &&
            (!open(static_cast<std::size_t>(static_cast<long>(p) + dx)) ||
             !open(static_cast<std::size_t>(static_cast<long>(p) + dy * S))))
          continue;
        if (lv(q) > here) ok = true;
      }
      if (!ok) ++bad;
    }
    r.no_descent = bad;
    r.descent_certified = bad == 0;
    return bad == 0;
  }

  SolverOptions options_;
  GridInfo info_;
  Cell goal_;
  std::vector<Cell> sinks_, goal_region_;
  std::vector<std::uint8_t> blocked_;  // unpadded, 1 blocked
  bool goal_valid_ = false;
  bool sink_connected_ = false;
  std::size_t stride_ = 0;
  std::vector<std::uint8_t> kind_;     // padded
  std::vector<double> v_, tmp_, weight_, thomas_row_, thomas_col_, omega_cell_;
  // kScaled: the scale D, exp(-D), the four coefficients, scratch; kMultigrid: the hierarchy
  std::vector<double> sD_, sU_, cE_, cW_, cN_, cS_, tmp2_;
  mutable std::vector<double> lg_;
  std::vector<std::uint8_t> mg_act0_, mg_inc0_;
  std::vector<double> mg_rho0_;
  std::vector<detail::MgLevel> mg_, mg_spare_;
  int rebases_ = 0;
  bool deferred_ = false;  // kFastDistance: setup() not yet run
  std::unique_ptr<std::int32_t[]> fast_dist_;  // kFastDistance while deferred: D [1/5 cell] on kFree cells
  mutable double res_hist_[3] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                                 std::numeric_limits<double>::infinity()};
  std::vector<std::size_t> unknowns_;
  std::vector<detail::Run> rows_, cols_;
  std::vector<std::uint8_t> run_singular_row_, run_singular_col_;
  double omega_ = 1.0;
  int total_iterations_ = 0;
  double last_max_change_ = std::numeric_limits<double>::infinity();
};

}  // namespace harmonic
}  // namespace harmonic_nav
