// HarmonicSolver (harmonic/solver.hpp), Method::kMultigrid: the aggregation multigrid on the
// scaled system (the levels of harmonic/detail/multigrid.hpp: their sweeps, residual and
// Galerkin coarsening; the hierarchy, the V/W cycle and the limited coarse correction).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "harmonic_nav/core/harmonic/detail/multigrid.hpp"
#include "harmonic_nav/core/harmonic/detail/solver_inline.hpp"
#include "harmonic_nav/core/harmonic/solver.hpp"

namespace harmonic_nav {
namespace harmonic {

namespace detail {

void MgLevel::sweep(bool fwd) {
  const long N = S * (H + 2);
  double* X = x.data();
  // the cell just updated enters last (one multiply-add on the loop-carried chain)
  if (fwd) {
    for (long p = S; p < N - S; ++p)
      if (act[p])
        X[p] =
            ((b[p] + cE[p] * X[p + 1] + cN[p] * X[p + S] + cS[p] * X[p - S]) + cW[p] * X[p - 1]) *
            id[p];
  } else {
    for (long p = N - S - 1; p >= S; --p)
      if (act[p])
        X[p] =
            ((b[p] + cW[p] * X[p - 1] + cN[p] * X[p + S] + cS[p] * X[p - S]) + cE[p] * X[p + 1]) *
            id[p];
  }
}

void MgLevel::residual() {
  const long N = S * (H + 2);
  for (long p = S; p < N - S; ++p)
    r[p] = act[p] ? b[p] + cE[p] * x[p + 1] + cW[p] * x[p - 1] + cN[p] * x[p + S] +
                        cS[p] * x[p - S] - d[p] * x[p]
                  : 0.0;
}

void mgCoarsen(const MgFine& f, double thr, MgLevel& c) {
  c.active = 0;
  c.alloc((f.W + 1) / 2, (f.H + 1) / 2);
  auto fp = [&](int X, int Y) {
    return static_cast<std::size_t>(Y + 1) * static_cast<std::size_t>(f.S) +
           static_cast<std::size_t>(X + 1);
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

// Gauss-Seidel in w over the row runs, forward (+x+y) or backward (-x-y).
void HarmonicSolver::gsScaled(bool fwd) {
  const long S = static_cast<long>(stride_);
  double* v = v_.data();
  const double *ce = cE_.data(), *cw = cW_.data(), *cn = cN_.data(), *cs = cS_.data();
  // the freshly updated neighbour last: one multiply-add on the loop-carried chain
  auto upF = [&](std::size_t p) {
    v[p] = (ce[p] * v[p + 1] + cn[p] * v[p + S] + cs[p] * v[p - S]) + cw[p] * v[p - 1];
  };
  auto upB = [&](std::size_t p) {
    v[p] = (cw[p] * v[p - 1] + cn[p] * v[p + S] + cs[p] * v[p - S]) + ce[p] * v[p + 1];
  };
  if (fwd) {
    detail::forEachInSweep(rows_, {true, true}, [&](int x, int y) { upF(pad(x, y)); });
  } else {
    detail::forEachInSweep(rows_, {false, false}, [&](int x, int y) { upB(pad(x, y)); });
  }
}

// Aggregation multigrid hierarchy on the scaled system (rebuilt with every rebase).
void HarmonicSolver::mgBuild() {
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
  while (mg_.back().active > kMgCoarsest && mg_.back().W >= 4 && mg_.back().H >= 4 &&
         mg_.size() < 24) {
    detail::MgLevel& b = mg_.back();
    detail::MgFine g{b.W, b.H, b.S, b.act.data(), b.d.data(), b.cE.data(), b.cW.data(), b.cN.data(),
                     b.cS.data(), b.D.data(), b.inc.data(), b.rho.data()};
    detail::MgLevel c = next();
    detail::mgCoarsen(g, kMgExclude, c);
    mg_.push_back(std::move(c));
  }
}

double HarmonicSolver::mgUpdatesPerCycle() const {
  const double per = 2.0 * options_.mg_smoothing + 2.0;  // sweeps + residual + transfers
  double u =
      static_cast<double>(unknowns_.size()) * (mg_.empty() ? 2.0 * options_.mg_smoothing : per);
  double visits = 1.0;  // a W-cycle visits level l 2^l times
  for (std::size_t l = 0; l < mg_.size(); ++l) {
    visits *= options_.mg_cycle;
    u +=
        visits * static_cast<double>(mg_[l].active) * (l + 1 == mg_.size() ? kMgCoarseSweeps : per);
  }
  return u;
}

void HarmonicSolver::mgCycle(std::size_t l) {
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

// One cycle (V or W, mg_cycle): Gauss-Seidel in w, the coarse correction (limited to w/2 down and
// 2w up per cycle, so w stays positive while the scale is still far off), Gauss-Seidel; then a
// rebase when w has left [e^-2, e^2] (measured: [1/e, e] rebased 15 times in 63 cycles on Willow,
// [e^-2, e^2] 8 times in 65, 9% less CPU; on maze512 27 instead of 52 rebases, 17% less).
void HarmonicSolver::mgCoarseSolve() {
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
}

double HarmonicSolver::mgIterate(bool stats) {
  if (stats) std::copy(v_.begin(), v_.end(), tmp2_.begin());
  const int sm = options_.mg_smoothing;
  // mg_compact: the same sweeps and residual on the compact layout (w copied in and out)
  const bool cmp = options_.mg_compact && !qt_;
  if (cmp && cmp_stale_) {
    cmp_ = detail::CompactScaled<double>(scaledView(), detail::CompactOrder::kLexicographic);
    cmp_stale_ = false;
  }
  if (cmp) {
    cmp_.gather(v_.data());
    for (int k = 0; k < sm; ++k) cmp_.gaussSeidel(k % 2 == 0);
    if (!mg_.empty()) cmp_.residual(tmp_.data());
    cmp_.scatter(v_.data());
  } else {
    for (int k = 0; k < sm; ++k) gsScaled(k % 2 == 0);
    if (!mg_.empty())
      for (std::size_t k : unknowns_) tmp_[k] = scaledMean(k) - v_[k];
  }
  if (!mg_.empty()) {
    mgCoarseSolve();
    forEachCoarseCorrection([&](std::size_t p, double e) {
      const double w = v_[p];  // limited: the field stays positive and within a factor 3
      if (w > 0.0 && e > 2.0 * w) e = 2.0 * w;
      if (e < -0.5 * w) e = -0.5 * w;
      v_[p] = w + e;
    });
  }
  if (cmp) {
    cmp_.gather(v_.data());
    for (int k = 0; k < sm; ++k) cmp_.gaussSeidel(k % 2 == 1);
    cmp_.scatter(v_.data());
  } else {
    for (int k = 0; k < sm; ++k) gsScaled(k % 2 == 1);
  }
  double maxd = 0.0;
  if (stats)
    for (std::size_t k : unknowns_) maxd = std::max(maxd, std::abs(v_[k] - tmp2_[k]) * sU_[k]);
  // Stagnation guard: the limited correction can settle into a 2-cycle (measured on a 128^2
  // intel_lab window: residual stuck at 2.4e-2, no rebase due); a rebase rebuilds the hierarchy
  // on the current field and breaks it. Residuals of the last three checks (every cycle).
  const bool stagnant =
      res_hist_[0] < std::numeric_limits<double>::infinity() && res_hist_[2] >= 0.99 * res_hist_[0];
  if (stagnant || needsRebase(1.0 / 7.38905609893065, 7.38905609893065)) {
    rebaseScale();
    res_hist_[0] = res_hist_[1] = res_hist_[2] = std::numeric_limits<double>::infinity();
  }
  return maxd;
}

}  // namespace harmonic
}  // namespace harmonic_nav
