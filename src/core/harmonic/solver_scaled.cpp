// HarmonicSolver (harmonic/solver.hpp): the scaled storage u = exp(-D) w. The scale D starts
// as the distance-transform guess and is rebased onto the field (D <- D - log w, w <- 1) when
// w drifts; the relaxations work on w with the coefficients c_pn = exp(D_p - D_n) / deg_p.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "harmonic_nav/core/harmonic/detail/solver_inline.hpp"
#include "harmonic_nav/core/harmonic/solver.hpp"

namespace harmonic_nav {
namespace harmonic {

// The scale D: the distance-transform guess on the unknowns, 0 at the goal, +inf elsewhere.
void HarmonicSolver::initScale() {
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
void HarmonicSolver::buildScaled() {
  const std::size_t n = v_.size();
  for (auto* a : {&cE_, &cW_, &cN_, &cS_, &sU_, &tmp2_}) {
    if (a->size() == n)
      std::fill(a->begin(), a->end(), 0.0);  // no new pages (rebases are frequent)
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
  cmp_stale_ = true;
  kr_.restartFromPlain();  // a new scale or field: GMRES starts over after a plain cycle
}

// D <- D - log w, w <- 1 (w kept within 1e+-250 of 1 per rebase). The coefficients follow
// without exp: c_pn <- c_pn s_n / s_p (s = the factor taken out of w; 1 at the goal and where
// w = 0), exp(-D) <- exp(-D) s.
void HarmonicSolver::rebaseScale() {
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
  cmp_stale_ = true;
  kr_.reset();  // a diagonal similarity of the system: GMRES restarts
}

detail::ScaledView HarmonicSolver::scaledView() const {
  static_assert(kFree == 1 && kGoal == 2, "detail::ScaledView's kind codes");
  detail::ScaledView view;
  if (!scaled() || deferred_ || qt_ || cE_.size() != v_.size()) return view;
  view.width = info_.width;
  view.height = info_.height;
  view.stride = stride_;
  view.kind = kind_.data();
  view.v = v_.data();
  view.cE = cE_.data();
  view.cW = cW_.data();
  view.cN = cN_.data();
  view.cS = cS_.data();
  return view;
}

bool HarmonicSolver::needsRebase(double lo, double hi) const {
  for (std::size_t k : unknowns_)
    if (v_[k] > 0.0 && (v_[k] < lo || v_[k] > hi)) return true;
  return false;
}

double HarmonicSolver::iterateScaled(bool stats) {
  const long S = static_cast<long>(stride_);
  double* v = v_.data();
  const double *ce = cE_.data(), *cw = cW_.data(), *cn = cN_.data(), *cs = cS_.data();
  const double *om = omega_cell_.data(), *us = sU_.data();
  auto g_at = [&](std::size_t p) {
    return ce[p] * v[p + 1] + cw[p] * v[p - 1] + cn[p] * v[p + S] + cs[p] * v[p - S];
  };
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
      const detail::SweepOrder order = detail::sweepOrder(options_.alternate_orderings, it);
      const bool fx = order.forward_x, fy = order.forward_y;
      const std::size_t nr = rows_.size();
      // The cell just updated (p - 1 going +x, p + 1 going -x) enters last, so the loop-carried
      // chain is one multiply-add instead of the whole sum and relaxation (measured 10.7 ->
      // see docs/harmonic.md ns per update on Willow): u' = (1 - om) u + om (rest + c v_prev).
      auto sweepRun = [&](std::size_t p0, int len, long dir, const double* cprev,
                          const double* cnext) {
        double md = 0.0;
        for (int t = 0; t < len; ++t) {
          const std::size_t p = static_cast<std::size_t>(static_cast<long>(p0) + dir * t);
          const double rest =
              cnext[p] * v[p + static_cast<std::size_t>(dir)] + cn[p] * v[p + S] + cs[p] * v[p - S];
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
          detail::forEachOfColour(rows_, r_begin, r_end, colour,
                                  [&](int x, int y) { update(pad(x, y), md); });
        };
        detail::splitRows(rows_.size(), twoThreadSweep(), pass, maxd);
      }
      break;
    }
    case Method::kAdi:
      lineSweepScaled(rows_, true, stats, maxd);
      lineSweepScaled(cols_, false, stats, maxd);
      break;
    case Method::kMultigrid:
    case Method::kAuto:  // resolved at construction
      return options_.mg_krylov > 0 ? krylovIterate(stats) : mgIterate(stats);
  }
  // far from 1 only after many iterations from a poor guess: move the scale onto the field
  if (stats && needsRebase(1e-100, 1e100)) rebaseScale();
  return maxd;
}

// Line relaxation in w: each run solved exactly (Thomas; the pivots are those of the u-space
// M-matrix, so positive) with the cells beside it fixed, then over-relaxed.
void HarmonicSolver::lineSweepScaled(const std::vector<detail::Run>& runs, bool row, bool stats,
                                     double& maxd) {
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

}  // namespace harmonic
}  // namespace harmonic_nav
