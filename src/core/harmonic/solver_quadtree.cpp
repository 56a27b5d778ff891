// HarmonicSolver (harmonic/solver.hpp), Kernel::kQuadtree: the solver's side of the leaf problem
// (harmonic/detail/leaf_kernel.hpp, solver_leaf_kernel.cpp): building it, solve / evaluate on
// the leaves, the field interpolated back to the cells and the cells' descent certificate, with
// the repair of the cells without a strictly better neighbour (docs/harmonic.md "Quadtree
// kernel").
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "harmonic_nav/core/harmonic/detail/certificate_repair.hpp"
#include "harmonic_nav/core/harmonic/detail/leaf_kernel.hpp"
#include "harmonic_nav/core/harmonic/detail/solver_inline.hpp"
#include "harmonic_nav/core/harmonic/solver.hpp"

namespace harmonic_nav {
namespace harmonic {

void HarmonicSolver::qtBuild(const std::vector<double>* warm) {
  detail::LeafKernelOptions o;
  o.max_level = options_.quadtree_max_level;
  o.margin = options_.quadtree_margin;
  o.goal = goal_;
  o.multigrid = options_.method == Method::kMultigrid;
  o.omega = options_.method == Method::kSor ? (options_.omega > 0.0 ? options_.omega : 1.9) : 1.0;
  o.smoothing = options_.mg_smoothing;
  o.correction = options_.mg_correction;
  o.cycle = options_.mg_cycle;
  o.from_guess = options_.quadtree_uniform_scale;
  // the starting scale's source per cell: the old field (warm, holes from the uniform guess)
  // or the uniform guess
  std::vector<double> guess;
  if (goal_valid_ && (warm || o.from_guess)) {
    guess.assign(kind_.size(), kNegInf);
    bool holes = !warm;
    if (warm)
      for (std::size_t p : unknowns_) {
        guess[p] = (*warm)[p];
        holes = holes || !std::isfinite(guess[p]);
      }
    if (holes) {  // cold, or cells the old field did not reach: the uniform guess
      const Grid<double> g = distanceTransformGuess();
      for (std::size_t p : unknowns_)
        if (!std::isfinite(guess[p])) {
          const Cell c = unpad(p);
          guess[p] = g(c.x, c.y);
        }
    }
  }
  qt_ = std::make_unique<detail::LeafKernel>(kind_, info_, o, guess.empty() ? nullptr : &guess,
                                             warm ? qt_.get() : nullptr);
  qt_stale_ = true;
  omega_ = o.omega;
}

// The cell field from the leaves, then the certificate repair (harmonic/detail/
// certificate_repair.hpp): the cells without a strictly better allowed 8-neighbour relaxed by
// the 5-point mean, their neighbours re-checked, up to 64 rounds; the cells left (humps of the
// bilinear interpolation) lowered by a priority flood from the goal, so every goal-connected
// cell is certified.
void HarmonicSolver::qtField() const {
  if (!qt_stale_) return;
  qt_stale_ = false;
  qt_->cellField(qt_log_);
  static_assert(kFree == detail::kRepairFree && kGoal == detail::kRepairGoal,
                "the repair's kinds are the solver's");
  auto lvAt = [&](std::size_t p) {
    return kind_[p] == kGoal ? 0.0 : (kind_[p] == kFree ? qt_log_[p] : kNegInf);
  };
  std::vector<std::size_t> cand;
  for (std::size_t p : unknowns_)
    if (!hasBetterNeighbour(p, lvAt)) cand.push_back(p);
  qt_repaired_ = detail::repairCertificate(kind_, stride_, qt_log_, std::move(cand)).changed();
}

SolveResult HarmonicSolver::qtResult() const {
  SolveResult r = resultHeader();
  r.leaves = qt_->leaves();
  r.rebases = qt_->rebases();
  return r;
}

// Residual over the leaves, then the stop rule with the certificate on the cell field.
bool HarmonicSolver::qtConverged(SolveResult& r) const {
  r.max_change = last_max_change_;
  std::size_t unreached = 0;
  r.residual = qt_->residual(unreached);
  r.unreached = unreached;
  if (options_.stop_rule == StopRule::kMaxChange)
    return last_max_change_ <= options_.max_change_tolerance;
  if (options_.stop_rule == StopRule::kCertificate) {
    qtField();
    return r.unreached == 0 && certify(r);
  }
  if (r.unreached > 0 || !(r.residual <= options_.residual_tolerance)) return false;
  if (options_.stop_rule == StopRule::kResidual) return true;
  qtField();
  return certify(r);
}

SolveResult HarmonicSolver::qtSolve(const Budget& budget) {
  SolveResult r = qtResult();
  if (!goal_valid_) {
    r.status = SolveStatus::kInvalidGoal;
    return r;
  }
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  };
  if (unknowns_.empty() || qt_->leaves() == 0) {
    r.status = SolveStatus::kConverged;
    r.residual = 0.0;
    r.max_change = 0.0;
    r.descent_certified = true;
    return r;
  }
  const bool mg = options_.method == Method::kMultigrid;
  for (;;) {
    if (outOfBudget(budget, elapsed, r)) break;
    const bool regular = (total_iterations_ + 1) % options_.check_every == 0;
    const bool check = mg || regular;
    const bool stats = regular || (check && options_.stop_rule == StopRule::kMaxChange);
    const double mc = qt_->iterate(stats);
    qt_stale_ = true;
    ++total_iterations_;
    ++r.iterations;
    r.updates += qt_->updatesPerIteration();
    if (check) {
      if (stats) last_max_change_ = mc;
      if (qtConverged(r)) {
        r.status = SolveStatus::kConverged;
        break;
      }
      if (!std::isfinite(r.residual) && r.unreached == 0) {
        r.status = SolveStatus::kDiverged;
        break;
      }
    }
  }
  r.total_iterations = total_iterations_;
  r.time_ms = elapsed();
  r.rebases = qt_->rebases();
  return r;
}

SolveResult HarmonicSolver::qtEvaluate() const {
  SolveResult r = qtResult();
  if (!goal_valid_) {
    r.status = SolveStatus::kInvalidGoal;
    return r;
  }
  r.status = qtConverged(r) ? SolveStatus::kConverged : SolveStatus::kIterationBudget;
  qtField();
  certify(r);
  return r;
}

}  // namespace harmonic
}  // namespace harmonic_nav
