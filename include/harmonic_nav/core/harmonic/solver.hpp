// The harmonic potential solver: Laplace's equation on the free cells of an occupancy grid,
// solved iteratively (DESIGN.md section 4 and docs/harmonic.md for the numerics and figures).
//
//   Grid<std::uint8_t> cls = ...;               // 0 free, anything else blocked (cspace::kFree)
//   harmonic::SolverOptions opt;                 // scaled storage, multigrid, descent stopping
//   rule harmonic::HarmonicSolver solver(cls, goal, opt); harmonic::SolveResult r = solver.solve();
//   // or solve(budget) repeatedly: anytime const Grid<double> logu = solver.logField();    // log
//   u, goal 0, -inf on blocked cells
//
// The unknowns are the free cells 4-connected to the goal (the 5-point stencil's connectivity);
// other free cells are unreachable and stay at u = 0. Boundary conditions: Dirichlet (obstacles,
// unknown cells and the map border u = 0, the goal u = 1), or Neumann at obstacles (zero normal
// derivative: a cell is the mean of its non-blocked neighbours) with the goal u = 1 and one or
// more sink cells u = 0 (a pure-Neumann problem has the constant solution).
//
// Storage (Representation, field.hpp): log u, u, 1 - u, or scaled u = exp(-D) w (the default:
// D a scale from the distance-transform guess, rebased onto the field as it converges; the same
// iterations as log storage without exp/log per update).
//
// Methods (one iteration = one sweep over all unknowns, except ADI: one row pass + one column
// pass, and multigrid: one cycle): Jacobi (reference), Gauss-Seidel, SOR (omega automatic per
// cell or given), red-black SOR (optionally on two threads), ADI line relaxation (tridiagonal
// line solves by the Thomas algorithm, alternating rows and columns, over-relaxed), and
// aggregation multigrid on the scaled storage (V- or W-cycles of Gauss-Seidel smoothing and
// 2x2-aggregate Galerkin coarse corrections); kAuto (the default) picks multigrid on the scaled
// storage and SOR on the others. GS and SOR alternate the four sweep orderings (+x+y, -x-y,
// +x-y, -x+y) so that the field spreads from the goal in every direction. In log space every
// Thomas step adds positive terms only (the system is an M-matrix), so the line solve is done
// exactly with log-sum-exp as well.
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
//
// This header is the API; the implementation is compiled into harmonic_nav_core, by concern,
// in src/core/harmonic/: solver_setup.cpp (construction, the deferred setup, field access, warm
// starts), solver_guess.cpp (the initial guesses and their searches, chamferClearance),
// solver_relax.cpp (solve() and the relaxations of the log and linear storages),
// solver_scaled.cpp (the scaled storage), solver_multigrid.cpp (the multigrid hierarchy and
// cycle), solver_krylov.cpp (FGMRES around the cycle, mg_krylov), solver_certificate.cpp
// (residual, stopping rules, descent certificate), solver_quadtree.cpp (Kernel::kQuadtree: the
// leaves, their multigrid and the cell field; detail/leaf_kernel.hpp) and
// solver_options.cpp (names, validate()). Internal headers in harmonic/detail/: storage.hpp
// (the storage policies), multigrid.hpp (the levels), solver_inline.hpp (inline helpers).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "harmonic_nav/core/geometry.hpp"
#include "harmonic_nav/core/grid.hpp"
#include "harmonic_nav/core/harmonic/detail/compact.hpp"
#include "harmonic_nav/core/harmonic/detail/leaf_kernel.hpp"
#include "harmonic_nav/core/harmonic/detail/multigrid.hpp"
#include "harmonic_nav/core/harmonic/detail/storage.hpp"
#include "harmonic_nav/core/harmonic/field.hpp"

namespace harmonic_nav {
namespace harmonic {

/// kAuto (the default) resolves at construction: kMultigrid on the scaled storage, kSor on the
/// others (HarmonicSolver::options() reports the resolved method).
enum class Method { kJacobi, kGaussSeidel, kSor, kRedBlackSor, kAdi, kMultigrid, kAuto };
enum class Boundary { kDirichlet, kNeumann };
/// The iteration kernel: the 5-point stencil on every cell, or seed 000's variable kernel
/// (Eq. 3) on the leaves of a quadtree of the free space (leaves merged over free space,
/// refined next to obstacles and the goal; the field interpolated back to the cells;
/// docs/harmonic.md "Quadtree kernel").
enum class Kernel { kUniform, kQuadtree };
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

const char* toString(Method m);
/// Accepts the toString names and the short forms gs, rbsor, mg; throws std::invalid_argument.
Method methodFromString(const std::string& s);
const char* toString(Boundary b);
const char* toString(StopRule r);
/// Throws std::invalid_argument on an unknown name.
StopRule stopRuleFromString(const std::string& s);
const char* toString(InitialGuess g);
/// Throws std::invalid_argument on an unknown name.
InitialGuess initialGuessFromString(const std::string& s);
const char* toString(SolveStatus s);
const char* toString(Kernel k);
/// Accepts uniform and quadtree; throws std::invalid_argument.
Kernel kernelFromString(const std::string& s);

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
  /// kMultigrid: Krylov acceleration. 0 (default): plain cycles. m > 0: flexible GMRES with
  /// restart length m, right-preconditioned by one (unlimited, linear) cycle per iteration, in
  /// w-space (the system is non-symmetric in w; its symmetric form weights cells by exp(-2 D),
  /// which underflows far from the goal, so CG does not apply). It takes over from the plain
  /// cycles once the residual is below 1e-2 (measured: docs/harmonic.md "Multigrid convergence:
  /// what was tried"); one iteration is still one cycle.
  int mg_krylov = 0;
  /// kMultigrid (plain cycles, uniform kernel): the finest level's smoothing sweeps and residual
  /// on the compact layout (detail/compact.hpp: the unknowns only, double coefficients; the same
  /// values as the padded sweeps), w copied in and out around them (issue 16 item 2; measured
  /// in docs/harmonic.md "Compact layout").
  bool mg_compact = false;
  /// The iteration kernel (default uniform). kQuadtree needs the scaled storage, Dirichlet
  /// boundaries and method multigrid (kAuto), gauss_seidel or sor (on the leaf graph; sor with
  /// omega 0 uses 1.9); mg_krylov is ignored there.
  Kernel kernel = Kernel::kUniform;
  /// kQuadtree: the largest leaf is 2^quadtree_max_level cells a side (0..12; 0 = every cell
  /// its own leaf, exactly the 5-point stencil).
  int quadtree_max_level = 5;
  /// kQuadtree: a leaf of side s keeps ceil(quadtree_margin * s) free cells between itself and
  /// any blocked cell, goal cell or the map border ([0, 4]; > 0 makes only 1x1 leaves touch them).
  double quadtree_margin = 0.5;
  /// kQuadtree: start the leaf problem from the uniform solver's guess (the clearance-weighted
  /// distance of InitialGuess::kDistanceTransform, its mean over each leaf) instead of the
  /// leaf-graph distance (default). Measured (docs/harmonic.md "Quadtree kernel"): 189 -> 101
  /// cycles on the maze, 1.5-3x more cycles on the rooms maps and Willow.
  bool quadtree_uniform_scale = false;

  /// Throws std::invalid_argument naming the bad field.
  void validate() const;

  /// The method the solver runs: `method`, or for kAuto the one rule of this library, multigrid
  /// on the scaled storage and SOR on the others.
  Method resolvedMethod() const {
    if (method != Method::kAuto) return method;
    return representation == Representation::kScaled ? Method::kMultigrid : Method::kSor;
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
  std::size_t leaves = 0;      ///< kQuadtree: free leaves, the unknowns of the leaf problem

  bool converged() const { return status == SolveStatus::kConverged; }
  std::string summary() const;
};

/// A change of the map for warm starts: the cell becomes blocked or free.
struct CellChange {
  Cell cell;
  bool blocked = true;
};

using harmonic_nav::kPi;  // core/geometry.hpp

/// Chamfer distance [cells] (unit steps 1 and sqrt 2, two raster passes) from every cell to the
/// nearest blocked cell or the map border (the cell just outside the grid); blocked cells 0. Used
/// by the guesses and the automatic omega.
Grid<float> chamferClearance(const Grid<std::uint8_t>& blocked_mask);

/// The free cell (mask value 0) of largest chamfer clearance, the first in row-major order on
/// ties: a goal deep in open space (the tests and benchmarks put the goal there). {0, 0} when
/// no cell is free.
Cell widestFreeCell(const Grid<std::uint8_t>& blocked_mask);

class HarmonicSolver {
 public:
  /// `cls`: 0 free, anything else blocked (CSpace::cls). `sinks`: extra cells held at u = 0
  /// (needed for Neumann boundaries; with Dirichlet they act as obstacles).
  /// `goal_region`: further free cells held at u = 1 with the goal (e.g. a boundary ring).
  HarmonicSolver(const Grid<std::uint8_t>& cls, Cell goal, const SolverOptions& options = {},
                 std::vector<Cell> sinks = {}, std::vector<Cell> goal_region = {});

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
  /// Kernel::kQuadtree: the free leaves (the unknowns of the leaf problem); 0 otherwise.
  std::size_t leaves() const { return qt_ ? qt_->leaves() : 0; }
  /// Kernel::kQuadtree: cells relaxed by the last interpolation's certificate repair.
  std::size_t repairedCells() const { return qt_ ? qt_repaired_ : 0; }
  double omega() const { return omega_; }
  int totalIterations() const { return total_iterations_; }
  /// Whether the cell is free and 4-connected to the goal (an unknown of the problem).
  bool connected(const Cell& c) const {
    return info_.inBounds(c) && kind_[pad(c.x, c.y)] == kFree;
  }

  /// Runs iterations until the stopping rule holds or a budget ends; resumable (the state,
  /// sweep ordering included, carries over, so two half budgets give the field one budget gives).
  SolveResult solve(const Budget& budget = {});

  /// Evaluates the stopping quantities now (residual, unreached, descent) without iterating.
  SolveResult evaluate();

  /// The discrete descent certificate (and the unreached count) of the current field, without
  /// the residual and without running a deferred setup (kFastDistance: the fast guess itself).
  SolveResult certificate() const;

  /// The field as log u on the grid (goal 0, -inf on blocked and unreachable cells).
  Grid<double> logField() const;

  /// Replaces the field by a guess given as log u (values on blocked cells are ignored).
  /// kScaled: the scale is rebased to the guess where it is finite (D = -log u, w = 1).
  void setLogField(const Grid<double>& log_u);

  /// Restarts from an initial guess (iteration count kept).
  void applyInitialGuess(InitialGuess g);

  /// Warm start after a map change: the changed cells become blocked or free; the rest of the
  /// field is kept. Newly connected cells start from the mean of their neighbours. kQuadtree:
  /// the leaves are rebuilt; a leaf of the old tree keeps its value, a new one starts from the
  /// old cell field's mean over it (newly connected cells: the uniform guess).
  void updateMap(const std::vector<CellChange>& changes);

  /// The guess log u = -D, D the geodesic distance to the goal (8-neighbour Dijkstra over the
  /// unknowns) weighted by pi / (2 * clearance): in a corridor of width w (clearance (w+1)/2)
  /// the harmonic function falls by e^(-pi/(w+1)) per cell, which this reproduces.
  Grid<double> distanceTransformGuess() const;

  /// The fast guess as log u (see InitialGuess::kFastDistance): -kFastDecay * D, D the 5/7
  /// chamfer geodesic distance [cells] over the unknowns (no corner cutting).
  Grid<double> fastDistanceGuess() const;

  /// kScaled on the uniform kernel, set up: the padded scaled state (w, the coefficients, the
  /// cell kinds) for the compact layout (detail/compact.hpp); an empty view otherwise. Valid
  /// until the solver changes.
  detail::ScaledView scaledView() const;

  /// The seed's classical summed potential (Khatib 1986) as a guess: a conic attractive well
  /// k_att * |x - goal| plus the repulsion eta/2 (1/rho - 1/rho0)^2 within rho0 of obstacles;
  /// log u = -(that). It ignores walls between cell and goal, so it is poor in mazes (measured).
  Grid<double> summedPotentialGuess(double k_att = 0.1, double eta = 1.0, double rho0 = 5.0) const;

 private:
  enum Kind : std::uint8_t { kBlocked = 0, kFree = 1, kGoal = 2, kSink = 3 };
  // kOpen: free, not yet known to be goal-connected (the fast guess's search).
  static constexpr std::uint8_t kOpen = 4;
  static constexpr std::size_t kMgCoarsest = 64;  // active cells on the coarsest level
  static constexpr double kMgExclude = 3.0;        // aggregate members at most this above its D
  static constexpr int kMgCoarseSweeps = 20;

  // The padded layout (one blocked cell around the map) and the stored values.
  std::size_t pad(int x, int y) const {
    return static_cast<std::size_t>(y + 1) * stride_ + static_cast<std::size_t>(x + 1);
  }
  Cell unpad(std::size_t p) const {
    return Cell{static_cast<int>(p % stride_) - 1, static_cast<int>(p / stride_) - 1};
  }
  bool scaled() const { return options_.representation == Representation::kScaled; }
  double toLogValue(double v) const { return harmonic::toLog(v, options_.representation); }
  double fromLogValue(double lv) const { return harmonic::fromLog(lv, options_.representation); }
  /// log u of padded cell p (goal 0; for kScaled log w - D).
  double logValueAt(std::size_t p) const {
    if (kind_[p] == kGoal) return 0.0;
    if (qt_) return kind_[p] == kFree ? qt_log_[p] : kNegInf;
    if (deferred_) return kind_[p] == kFree ? -kFastDecay * 0.2 * fast_dist_[p] : kNegInf;
    if (!scaled()) return toLogValue(v_[p]);
    return v_[p] > 0.0 ? std::log(v_[p]) - sD_[p] : kNegInf;
  }
  double lowValue() const;
  double highValue() const;
  Grid<std::uint8_t> blockedGrid() const;
  inline double meanAt(std::size_t p) const;      // detail/solver_inline.hpp
  inline double scaledMean(std::size_t p) const;  // detail/solver_inline.hpp

  // solver_setup.cpp
  void buildRuns(std::vector<detail::Run>& rows, std::vector<detail::Run>& cols) const;
  void fastSetup();
  void ensureSetup();
  void setup();
  // solver_guess.cpp
  std::size_t fastDistance(std::vector<std::uint8_t>& kind, std::unique_ptr<std::int32_t[]>& dist,
                           std::vector<std::size_t>* settled_cells) const;
  // solver_relax.cpp
  double iterate(bool stats);
  template <class Rep>
  double iterateRep(bool stats);
  template <class Rep>
  void lineSweep(const std::vector<detail::Run>& runs, const std::vector<double>& mult,
                 const std::vector<std::uint8_t>& singular, bool row, bool stats, double& maxd);
  bool hasNaN() const;
  // solver_scaled.cpp: u = exp(-D) w
  void initScale();
  void buildScaled();
  void rebaseScale();
  bool needsRebase(double lo, double hi) const;
  double iterateScaled(bool stats);
  void lineSweepScaled(const std::vector<detail::Run>& runs, bool row, bool stats, double& maxd);
  // solver_multigrid.cpp
  void gsScaled(bool fwd);
  void mgBuild();
  double mgUpdatesPerCycle() const;
  void mgCycle(std::size_t l);
  /// Restricts the fine residual in tmp_ to the first coarse level and runs mg_cycle cycles
  /// there (the coarse correction is then in mg_[0].x).
  void mgCoarseSolve();
  /// add(p, e) for each fine unknown p of the hierarchy: mg_correction times the coarse
  /// correction of p's aggregate (detail/solver_inline.hpp).
  template <class Add>
  void forEachCoarseCorrection(Add&& add) const;
  double mgIterate(bool stats);
  // solver_krylov.cpp: FGMRES(mg_krylov) preconditioned by one cycle
  void gsCorrection(double* e, const double* q, bool fwd) const;
  void mgPrecondition(const double* q, double* e);
  double krylovIterate(bool stats);
  bool twoThreadSweep() const;       // detail/solver_inline.hpp
  /// Whether unknown p has an allowed 8-neighbour move (no corner cut past a blocked cell) to
  /// an open cell of strictly larger lv(q) (detail/solver_inline.hpp).
  template <class LogValue>
  bool hasBetterNeighbour(std::size_t p, const LogValue& lv) const;
  /// Sets r.status and returns true when the next iteration would pass the iteration budget
  /// (max_iterations or budget.iterations) or the time budget (elapsed() in ms).
  template <class Elapsed>
  bool outOfBudget(const Budget& budget, const Elapsed& elapsed, SolveResult& r) const;
  SolveResult resultHeader() const;  // detail/solver_inline.hpp
  // solver_quadtree.cpp: Kernel::kQuadtree
  void qtBuild(const std::vector<double>* warm = nullptr);  // warm: the old cell field
  void qtField() const;
  SolveResult qtResult() const;
  bool qtConverged(SolveResult& r) const;
  SolveResult qtSolve(const Budget& budget);
  SolveResult qtEvaluate() const;
  // solver_certificate.cpp
  bool converged(SolveResult& r);
  void residualPass(SolveResult& r) const;
  bool certify(SolveResult& r) const;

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
  detail::KrylovState kr_;
  detail::CompactScaled<double> cmp_;  // mg_compact: the finest level, compact
  bool cmp_stale_ = true;              // the coefficients changed since cmp_ was built
  int rebases_ = 0;
  std::unique_ptr<detail::LeafKernel> qt_;  // Kernel::kQuadtree
  mutable std::vector<double> qt_log_;      // its cell field (padded log u)
  mutable bool qt_stale_ = true;
  mutable std::size_t qt_repaired_ = 0;
  bool deferred_ = false;  // kFastDistance: setup() not yet run
  std::unique_ptr<std::int32_t[]>
      fast_dist_;  // kFastDistance while deferred: D [1/5 cell] on kFree cells
  mutable double res_hist_[3] = {std::numeric_limits<double>::infinity(),
                                 std::numeric_limits<double>::infinity(),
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
