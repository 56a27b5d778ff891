// HarmonicSolver (harmonic/solver.hpp): construction, the padded layout and the stencil
// (setup), the deferred setup of kFastDistance (fastSetup, ensureSetup), field access and the
// warm starts (setLogField, applyInitialGuess, updateMap).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

#include "harmonic_nav/core/harmonic/detail/solver_inline.hpp"
#include "harmonic_nav/core/harmonic/detail/storage.hpp"
#include "harmonic_nav/core/harmonic/solver.hpp"

namespace harmonic_nav {
namespace harmonic {

HarmonicSolver::HarmonicSolver(const Grid<std::uint8_t>& cls, Cell goal,
                               const SolverOptions& options, std::vector<Cell> sinks,
                               std::vector<Cell> goal_region)
    : options_(options),
      info_(cls.info()),
      goal_(goal),
      sinks_(std::move(sinks)),
      goal_region_(std::move(goal_region)) {
  options_.method = options_.resolvedMethod();
  options_.validate();
  blocked_.assign(cls.size(), 0);
  for (std::size_t i = 0; i < cls.size(); ++i) blocked_[i] = cls[i] != 0;
  if (options_.kernel == Kernel::kQuadtree) {
    fastSetup();  // the unknowns and the goal-connectivity; the uniform setup is never run
    qtBuild();
  } else if (options_.initial_guess == InitialGuess::kFastDistance) {
    fastSetup();  // the usable field now, the rest at the first call that needs it
  } else {
    setup();
    applyInitialGuess(options_.initial_guess);
  }
}

Grid<double> HarmonicSolver::logField() const {
  Grid<double> out(info_, kNegInf);
  if (qt_) {
    qtField();
    for (int y = 0; y < info_.height; ++y)
      for (int x = 0; x < info_.width; ++x) {
        const std::size_t p = pad(x, y);
        if (kind_[p] == kFree || kind_[p] == kGoal) out(x, y) = logValueAt(p);
      }
    return out;
  }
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

void HarmonicSolver::setLogField(const Grid<double>& log_u) {
  if (!log_u.info().sameFrame(info_) &&
      (log_u.width() != info_.width || log_u.height() != info_.height))
    throw std::invalid_argument("HarmonicSolver::setLogField: grid size differs from the map");
  if (qt_)
    throw std::invalid_argument(
        "HarmonicSolver::setLogField: not available with SolverOptions.kernel quadtree");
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
  kr_.restartFromPlain();  // mg_krylov: a new field, plain cycles first
}

void HarmonicSolver::applyInitialGuess(InitialGuess g) {
  if (qt_) {  // the leaves restart from their own scale
    qtBuild();
    return;
  }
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
  setLogField(g == InitialGuess::kDistanceTransform ? distanceTransformGuess()
                                                    : summedPotentialGuess());
}

void HarmonicSolver::updateMap(const std::vector<CellChange>& changes) {
  if (qt_) {  // the leaves are rebuilt for the new map, their scale the old cell field
    qtField();
    const std::vector<double> old = qt_log_;
    for (const CellChange& ch : changes)
      if (info_.inBounds(ch.cell)) blocked_[info_.index(ch.cell)] = ch.blocked ? 1 : 0;
    fastSetup();
    qtBuild(&old);
    return;
  }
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
          else if (kind_[q] == kFree && std::isfinite(sD_[q]))
            best = std::min(best, sD_[q] + std::log(4.0));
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

Grid<std::uint8_t> HarmonicSolver::blockedGrid() const {
  Grid<std::uint8_t> b(info_, 0);
  for (int y = 0; y < info_.height; ++y)
    for (int x = 0; x < info_.width; ++x)
      b(x, y) = kind_[pad(x, y)] == kFree || kind_[pad(x, y)] == kGoal ? 0 : 1;
  return b;
}

double HarmonicSolver::lowValue() const {
  switch (options_.representation) {
    case Representation::kLog: return detail::LogRep::low();
    case Representation::kLinear: return detail::LinearRep::low();
    case Representation::kLinearGoalLow: return detail::LinearGoalLowRep::low();
    case Representation::kScaled: return 0.0;
  }
  return 0.0;
}

double HarmonicSolver::highValue() const {
  switch (options_.representation) {
    case Representation::kLog: return detail::LogRep::high();
    case Representation::kLinear: return detail::LinearRep::high();
    case Representation::kLinearGoalLow: return detail::LinearGoalLowRep::high();
    case Representation::kScaled: return 1.0;
  }
  return 0.0;
}

// The runs of unknowns along rows and columns.
void HarmonicSolver::buildRuns(std::vector<detail::Run>& rows,
                               std::vector<detail::Run>& cols) const {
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
void HarmonicSolver::fastSetup() {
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
void HarmonicSolver::ensureSetup() {
  if (!deferred_) return;
  deferred_ = false;
  fast_dist_.reset();
  setup();
  applyInitialGuess(InitialGuess::kDistanceTransform);
}

// Builds the padded kind/value arrays, the connectivity, the runs and the stencil weights.
void HarmonicSolver::setup() {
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
    weight_[p] = options_.representation == Representation::kLog
                     ? std::log(static_cast<double>(deg))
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
  const bool relaxing = options_.method == Method::kSor ||
                        options_.method == Method::kRedBlackSor || options_.method == Method::kAdi;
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

}  // namespace harmonic
}  // namespace harmonic_nav
