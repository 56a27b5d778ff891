// HarmonicSolver (harmonic/solver.hpp): the solve loop and the relaxations of the log and
// linear storages (Jacobi, Gauss-Seidel / SOR in four orderings, red-black SOR on one or two
// threads, ADI line relaxation by the Thomas algorithm, exact in log space by log-sum-exp).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <vector>

#include "harmonic_nav/core/harmonic/detail/solver_inline.hpp"
#include "harmonic_nav/core/harmonic/detail/storage.hpp"
#include "harmonic_nav/core/harmonic/solver.hpp"

namespace harmonic_nav {
namespace harmonic {

SolveResult HarmonicSolver::solve(const Budget& budget) {
  if (qt_) return qtSolve(budget);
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
    if (outOfBudget(budget, elapsed, r)) break;
    // a multigrid cycle costs about as much as 8 sweeps: its stop rule is checked every cycle
    const bool regular = (total_iterations_ + 1) % options_.check_every == 0;
    const bool check = options_.method == Method::kMultigrid || regular;
    // the largest change (an extra pass for multigrid) only at the regular checks or for its rule
    const bool stats = regular || (check && options_.stop_rule == StopRule::kMaxChange);
    const double max_change_u = iterate(stats);
    ++total_iterations_;
    ++r.iterations;
    r.updates +=
        options_.method == Method::kMultigrid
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

// One iteration; returns the largest change of u (linear units) when `stats`, else 0.
double HarmonicSolver::iterate(bool stats) {
  switch (options_.representation) {
    case Representation::kLog: return iterateRep<detail::LogRep>(stats);
    case Representation::kLinear: return iterateRep<detail::LinearRep>(stats);
    case Representation::kLinearGoalLow: return iterateRep<detail::LinearGoalLowRep>(stats);
    case Representation::kScaled: return iterateScaled(stats);
  }
  return 0.0;
}

template <class Rep>
double HarmonicSolver::iterateRep(bool stats) {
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
      for (std::size_t p : unknowns_)
        tmp_[p] = Rep::mean4(v[p - 1], v[p + 1], v[p - S], v[p + S], w[p]);
      for (std::size_t p : unknowns_) {
        if (stats) maxd = std::max(maxd, Rep::linearDelta(v[p], tmp_[p]));
        v[p] = tmp_[p];
      }
      break;
    }
    case Method::kGaussSeidel:
    case Method::kSor: {
      const detail::SweepOrder order = detail::sweepOrder(options_.alternate_orderings, it);
      detail::forEachInSweep(rows_, order, [&](int x, int y) { update(pad(x, y)); });
      break;
    }
    case Method::kRedBlackSor: {
      for (int colour = 0; colour < 2; ++colour) {
        auto pass = [&](std::size_t r_begin, std::size_t r_end, double& md) {
          detail::forEachOfColour(rows_, r_begin, r_end, colour, [&](int x, int y) {
            const std::size_t p = pad(x, y);
            const double g = Rep::mean4(v[p - 1], v[p + 1], v[p - S], v[p + S], w[p]);
            const double nv = Rep::relax(v[p], g, om_cell[p]);
            if (stats) md = std::max(md, Rep::linearDelta(v[p], nv));
            v[p] = nv;
          });
        };
        detail::splitRows(rows_.size(), twoThreadSweep(), pass, maxd);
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
void HarmonicSolver::lineSweep(const std::vector<detail::Run>& runs,
                               const std::vector<double>& mult,
                               const std::vector<std::uint8_t>& singular, bool row, bool stats,
                               double& maxd) {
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
      if (t == len - 1)
        b = Rep::add(b, side(static_cast<std::size_t>(static_cast<long>(p) + along)));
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

bool HarmonicSolver::hasNaN() const {
  const bool sc = scaled();
  for (std::size_t p : unknowns_)
    if (std::isnan(v_[p]) || (sc && !std::isfinite(v_[p]))) return true;
  return false;
}

}  // namespace harmonic
}  // namespace harmonic_nav
