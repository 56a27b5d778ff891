// HarmonicSolver (harmonic/solver.hpp): evaluate() and certificate(), the residual pass, the
// stopping rules and the discrete descent certificate.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "harmonic_nav/core/harmonic/detail/solver_inline.hpp"
#include "harmonic_nav/core/harmonic/solver.hpp"

namespace harmonic_nav {
namespace harmonic {

SolveResult HarmonicSolver::evaluate() {
  if (qt_) return qtEvaluate();
  ensureSetup();
  SolveResult r = resultHeader();
  if (!goal_valid_) {
    r.status = SolveStatus::kInvalidGoal;
    return r;
  }
  r.status = converged(r) ? SolveStatus::kConverged : SolveStatus::kIterationBudget;
  certify(r);
  return r;
}

SolveResult HarmonicSolver::certificate() const {
  if (qt_) qtField();
  SolveResult r = resultHeader();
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

// Residual and unreached count; then the stopping rule.
bool HarmonicSolver::converged(SolveResult& r) {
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

void HarmonicSolver::residualPass(SolveResult& r) const {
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
bool HarmonicSolver::certify(SolveResult& r) const {
  std::size_t bad = 0;
  const bool sc = scaled() || deferred_;  // deferred: the field lives in fast_dist_
  if (sc) {
    lg_.resize(kind_.size());
    for (std::size_t p : unknowns_) lg_[p] = logValueAt(p);
  }
  auto lv = [&](std::size_t p) {
    return kind_[p] == kGoal ? 0.0
                             : (kind_[p] == kFree ? (sc ? lg_[p] : toLogValue(v_[p])) : kNegInf);
  };
  for (std::size_t p : unknowns_)
    if (!hasBetterNeighbour(p, lv)) ++bad;
  r.no_descent = bad;
  r.descent_certified = bad == 0;
  return bad == 0;
}

}  // namespace harmonic
}  // namespace harmonic_nav
