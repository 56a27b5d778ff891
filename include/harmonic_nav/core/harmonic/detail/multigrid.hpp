// The aggregation multigrid levels of HarmonicSolver (Method::kMultigrid on the scaled storage,
// u = exp(-D) w). Internal: the solver's declaration holds the levels; the sweeps, the residual
// and the Galerkin coarsening are defined in src/core/harmonic/solver_multigrid.cpp.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace harmonic_nav {
namespace harmonic {
namespace detail {

// One coarse level of the aggregation multigrid on the scaled system (Method::kMultigrid): a
// padded (W+2) x (H+2) grid like the solver's; on active cells d_p x_p - sum_n c_pn x_n = b_p.
struct MgLevel {
  int W = 0, H = 0;
  long S = 0;
  std::size_t active = 0;
  std::vector<std::uint8_t> act, inc;  // inc: the cell takes part in the next coarser aggregate
  std::vector<double> d, cE, cW, cN, cS, x, b, r, D, rho, id;  // id = 1 / d
  std::size_t pad(int X, int Y) const {
    return static_cast<std::size_t>(Y + 1) * static_cast<std::size_t>(S) +
           static_cast<std::size_t>(X + 1);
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
  /// One Gauss-Seidel sweep in storage order (forward) or reversed.
  void sweep(bool fwd);
  /// r = b - A x on the active cells, 0 elsewhere.
  void residual();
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

// The state of flexible GMRES (SolverOptions::mg_krylov) between iterations: the Krylov basis V
// and the preconditioned vectors Z (compact: by unknown index), the Hessenberg matrix in
// Givens-rotated form, the rotations, the rotated right-hand side g, the start x0 of the
// restart and the step j within it (j < 0: restart before the next step).
struct KrylovState {
  int m = 0, j = -1;
  bool active = false;  // taken over from the plain cycles
  bool fresh = true;    // the last residual check predates the field: one plain cycle first
  // float: half the traffic (the true residual is recomputed after every step)
  std::vector<std::vector<float>> V, Z;
  std::vector<double> H, cs, sn, g, y, x0, w;
  std::vector<double> pq, pe;  // padded scratch: preconditioner input and output
  void reset() { j = -1; }
  void restartFromPlain() {
    j = -1;
    active = false;
    fresh = true;
  }
};

// Galerkin coarsening by 2x2 aggregates. The coarse scale is the smallest D of the aggregate;
// restriction weights rho_p = exp(-2 (D_p - D_I)) make the coarse operator the scaled image of
// the symmetric u-space Galerkin product (so its diagonal is positive); prolongation is piecewise
// constant in w. Cells whose scale lies more than `thr` above the aggregate's (the other side of
// a thin wall, far downstream) are left out of it: a constant correction would be wrong there.
// c's storage is reused.
void mgCoarsen(const MgFine& f, double thr, MgLevel& c);

}  // namespace detail
}  // namespace harmonic
}  // namespace harmonic_nav
