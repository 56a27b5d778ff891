// HarmonicSolver (harmonic/solver.hpp), Method::kMultigrid with SolverOptions::mg_krylov = m > 0:
// flexible GMRES(m) on the scaled system A w = b (A w = w - sum c_pn w_n over the unknowns, b
// the goal's terms), right-preconditioned by one multigrid cycle per iteration (the cycle of
// solver_multigrid.cpp applied to the correction equation from zero, without the per-cycle
// limit, so that it is a fixed linear operator between rebases). Flexible (the preconditioned
// vectors Z are kept) so that the iterate w = x0 + Z y can be formed after every step and the
// stop rule checked after every cycle, as for the plain cycles. The plain, limited cycles run
// until the residual is below kKrylovStart (the scale is then close and no limit is needed); a
// rebase (w left [e^-2, e^2]) changes the system by a diagonal similarity and restarts GMRES.
// Why GMRES and not CG: docs/harmonic.md "Multigrid convergence: what was tried".
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "harmonic_nav/core/harmonic/detail/multigrid.hpp"
#include "harmonic_nav/core/harmonic/detail/solver_inline.hpp"
#include "harmonic_nav/core/harmonic/solver.hpp"

namespace harmonic_nav {
namespace harmonic {

namespace {
// The relative residual below which GMRES takes over from the plain (limited) cycles. Measured
// (docs/harmonic.md): 1e-2, 3e-2 and 1e-1 give the same cycles on Willow and the other maps; on
// the maze an earlier start only pays for the restarts (every few cycles a rebase); from the
// first cycle GMRES steps made w negative on Willow (the scale is still far off there).
constexpr double kKrylovStart = 1e-2;
}  // namespace

// Gauss-Seidel on the correction equation e_p = q_p + sum c_pn e_n over the row runs (e is 0
// off the unknowns: goal, sinks, blocked cells), forward (+x+y) or backward (-x-y).
void HarmonicSolver::gsCorrection(double* e, const double* q, bool fwd) const {
  const long S = static_cast<long>(stride_);
  const double *ce = cE_.data(), *cw = cW_.data(), *cn = cN_.data(), *cs = cS_.data();
  auto upF = [&](std::size_t p) {
    e[p] = (q[p] + ce[p] * e[p + 1] + cn[p] * e[p + S] + cs[p] * e[p - S]) + cw[p] * e[p - 1];
  };
  auto upB = [&](std::size_t p) {
    e[p] = (q[p] + cw[p] * e[p - 1] + cn[p] * e[p + S] + cs[p] * e[p - S]) + ce[p] * e[p + 1];
  };
  if (fwd) {
    detail::forEachInSweep(rows_, {true, true}, [&](int x, int y) { upF(pad(x, y)); });
  } else {
    detail::forEachInSweep(rows_, {false, false}, [&](int x, int y) { upB(pad(x, y)); });
  }
}

// e = M^-1 q (padded, q and e on the unknowns): the cycle of mgIterate on A e = q from e = 0,
// the coarse correction unlimited (a fixed linear operator for a fixed hierarchy).
void HarmonicSolver::mgPrecondition(const double* q, double* e) {
  const int sm = options_.mg_smoothing;
  for (std::size_t k : unknowns_) e[k] = 0.0;
  for (int k = 0; k < sm; ++k) gsCorrection(e, q, k % 2 == 0);
  if (!mg_.empty()) {
    const long S = static_cast<long>(stride_);
    for (std::size_t k : unknowns_)
      tmp_[k] = q[k] + cE_[k] * e[k + 1] + cW_[k] * e[k - 1] + cN_[k] * e[k + S] +
                cS_[k] * e[k - S] - e[k];
    mgCoarseSolve();
    forEachCoarseCorrection([&](std::size_t p, double de) { e[p] += de; });
  }
  for (int k = 0; k < sm; ++k) gsCorrection(e, q, k % 2 == 1);
}

// One FGMRES step (one cycle); the plain cycle until the residual is below kKrylovStart.
double HarmonicSolver::krylovIterate(bool stats) {
  detail::KrylovState& K = kr_;
  if (!K.active) {
    if (K.fresh || !(res_hist_[2] <= kKrylovStart)) {
      K.fresh = false;
      return mgIterate(stats);
    }
    K.active = true;
    K.j = -1;
  }
  const std::size_t nu = unknowns_.size();
  const int m = options_.mg_krylov;
  const std::size_t m1 = static_cast<std::size_t>(m) + 1;
  if (K.m != m || K.x0.size() != nu) {
    K.m = m;
    K.V.assign(m1, std::vector<float>(nu, 0.0f));
    K.Z.assign(static_cast<std::size_t>(m), std::vector<float>(nu, 0.0f));
    K.H.assign(m1 * static_cast<std::size_t>(m), 0.0);
    K.cs.assign(m1, 0.0);
    K.sn.assign(m1, 0.0);
    K.g.assign(m1, 0.0);
    K.y.assign(m1, 0.0);
    K.x0.assign(nu, 0.0);
    K.w.assign(nu, 0.0);
    K.j = -1;
  }
  if (K.pq.size() != v_.size()) {
    K.pq.assign(v_.size(), 0.0);
    K.pe.assign(v_.size(), 0.0);
  }
  if (stats) std::copy(v_.begin(), v_.end(), tmp2_.begin());
  auto dot = [&](const auto& a, const auto& b) {
    double s = 0.0;
    for (std::size_t i = 0; i < nu; ++i) s += static_cast<double>(a[i]) * static_cast<double>(b[i]);
    return s;
  };
  if (K.j < 0) {  // restart: x0 = w, v_0 = (b - A x0) / |b - A x0|
    for (std::size_t i = 0; i < nu; ++i) {
      const std::size_t p = unknowns_[i];
      K.x0[i] = v_[p];
      K.w[i] = scaledMean(p) - v_[p];
    }
    const double beta = std::sqrt(dot(K.w, K.w));
    if (!(beta > 0.0)) return 0.0;
    std::vector<float>& v0 = K.V[0];
    for (std::size_t i = 0; i < nu; ++i) v0[i] = static_cast<float>(K.w[i] / beta);
    std::fill(K.g.begin(), K.g.end(), 0.0);
    K.g[0] = beta;
    K.j = 0;
  }
  const int j = K.j;
  const std::size_t ju = static_cast<std::size_t>(j);
  // z_j = M^-1 v_j; w = A z_j
  double* pq = K.pq.data();
  double* pe = K.pe.data();
  for (std::size_t i = 0; i < nu; ++i) pq[unknowns_[i]] = K.V[ju][i];
  mgPrecondition(pq, pe);
  const long S = static_cast<long>(stride_);
  std::vector<float>& z = K.Z[ju];
  for (std::size_t i = 0; i < nu; ++i) {
    const std::size_t p = unknowns_[i];
    z[i] = static_cast<float>(pe[p]);
    pe[p] = z[i];  // A is applied to the direction as stored
  }
  for (std::size_t i = 0; i < nu; ++i) {
    const std::size_t p = unknowns_[i];
    K.w[i] =
        pe[p] - (cE_[p] * pe[p + 1] + cW_[p] * pe[p - 1] + cN_[p] * pe[p + S] + cS_[p] * pe[p - S]);
  }
  // modified Gram-Schmidt; column j of H
  double* h = K.H.data() + ju * m1;
  for (std::size_t i = 0; i <= ju; ++i) {
    h[i] = dot(K.w, K.V[i]);
    const std::vector<float>& vi = K.V[i];
    for (std::size_t t = 0; t < nu; ++t) K.w[t] -= h[i] * static_cast<double>(vi[t]);
  }
  const double hn = std::sqrt(dot(K.w, K.w));
  h[ju + 1] = hn;
  if (hn > 0.0 && ju + 1 < m1)
    for (std::size_t t = 0; t < nu; ++t) K.V[ju + 1][t] = static_cast<float>(K.w[t] / hn);
  // the previous rotations on column j, then the new one
  for (std::size_t i = 0; i < ju; ++i) {
    const double a = h[i], b = h[i + 1];
    h[i] = K.cs[i] * a + K.sn[i] * b;
    h[i + 1] = -K.sn[i] * a + K.cs[i] * b;
  }
  const double rr = std::hypot(h[ju], h[ju + 1]);
  K.cs[ju] = rr > 0.0 ? h[ju] / rr : 1.0;
  K.sn[ju] = rr > 0.0 ? h[ju + 1] / rr : 0.0;
  h[ju] = rr;
  h[ju + 1] = 0.0;
  K.g[ju + 1] = -K.sn[ju] * K.g[ju];
  K.g[ju] = K.cs[ju] * K.g[ju];
  // y = R^-1 g (upper triangular, j + 1), w = x0 + Z y
  for (std::size_t i = ju + 1; i-- > 0;) {
    double s = K.g[i];
    for (std::size_t k = i + 1; k <= ju; ++k) s -= K.H[k * m1 + i] * K.y[k];
    const double d = K.H[i * m1 + i];
    K.y[i] = d != 0.0 ? s / d : 0.0;
  }
  bool positive = true;
  for (std::size_t i = 0; i < nu; ++i) {
    double x = K.x0[i];
    for (std::size_t k = 0; k <= ju; ++k) x += K.y[k] * static_cast<double>(K.Z[k][i]);
    if (!(x > 0.0)) positive = false;
    v_[unknowns_[i]] = x;
  }
  K.j = j + 1;
  if (K.j >= m || !(hn > 1e-14 * std::abs(K.g[0]) + 1e-300)) K.j = -1;
  if (!positive) {  // the scale is still far off somewhere: back to x0, one plain cycle
    for (std::size_t i = 0; i < nu; ++i) v_[unknowns_[i]] = K.x0[i];
    K.j = -1;
    return mgIterate(stats);
  }
  double maxd = 0.0;
  if (stats)
    for (std::size_t k : unknowns_) maxd = std::max(maxd, std::abs(v_[k] - tmp2_[k]) * sU_[k]);
  if (needsRebase(1.0 / 7.38905609893065, 7.38905609893065)) {
    rebaseScale();
    K.j = -1;
  }
  return maxd;
}

}  // namespace harmonic
}  // namespace harmonic_nav
