// Inline private helpers of HarmonicSolver shared by several of its sources in
// src/core/harmonic/ (the FCL x-inl.h pattern): the 5-point means the relaxations, the warm
// start, the residual and the multigrid transfer use per cell. Internal: include it from the
// solver's sources only, after harmonic/solver.hpp.
#pragma once

#include <algorithm>
#include <cstddef>
#include <thread>

#include "harmonic_nav/core/harmonic/detail/certificate_repair.hpp"
#include "harmonic_nav/core/harmonic/detail/multigrid.hpp"
#include "harmonic_nav/core/harmonic/detail/storage.hpp"
#include "harmonic_nav/core/harmonic/solver.hpp"

namespace harmonic_nav {
namespace harmonic {

// The mean of the four neighbours in the storage's algebra (scaled: sum c_pn w_n).
inline double HarmonicSolver::meanAt(std::size_t p) const {
  const long S = static_cast<long>(stride_);
  const double a = v_[p - 1], b = v_[p + 1],
               c = v_[static_cast<std::size_t>(static_cast<long>(p) - S)],
               d = v_[static_cast<std::size_t>(static_cast<long>(p) + S)];
  if (scaled()) return cE_[p] * b + cW_[p] * a + cS_[p] * c + cN_[p] * d;
  if (options_.representation == Representation::kLog)
    return detail::LogRep::mean4(a, b, c, d, weight_[p]);
  return detail::LinearRep::mean4(a, b, c, d, weight_[p]);
}

// The scaled storage's mean sum c_pn w_n.
inline double HarmonicSolver::scaledMean(std::size_t p) const {
  const long S = static_cast<long>(stride_);
  return cE_[p] * v_[p + 1] + cW_[p] * v_[p - 1] +
         cN_[p] * v_[static_cast<std::size_t>(static_cast<long>(p) + S)] +
         cS_[p] * v_[static_cast<std::size_t>(static_cast<long>(p) - S)];
}

// Runs pass(begin, end, max_change) over the rows [0, rows) of one red-black colour: on two
// threads, each with half of the rows, when options.threads == 2 and the grid is large enough for
// that to pay (a thread's start costs about 20 us); the largest change goes into maxd. The rows of
// one colour do not read each other's cells, so the halves are independent.
namespace detail {
// The direction of a Gauss-Seidel / SOR sweep: +x or -x within each run, +y or -y over the runs
// (rows_ is sorted by y then x). With alternate orderings the four combinations take turns by
// iteration (+x+y, -x-y, +x-y, -x+y), which removes the bias of one fixed ordering.
struct SweepOrder {
  bool forward_x = true, forward_y = true;
};
inline SweepOrder sweepOrder(bool alternate, int iteration) {
  const int ord = alternate ? iteration % 4 : 0;
  return SweepOrder{ord == 0 || ord == 2, ord == 0 || ord == 3};
}

// The cells of the row runs in a sweep's order: the runs in +y order or reversed (forward_y),
// each run's cells in +x or -x order (forward_x); visit(x, y). With -y and +x the runs of one row
// come in reverse order: harmless (they meet only at their ends, which are blocked).
template <class Visit>
inline void forEachInSweep(const std::vector<Run>& rows, SweepOrder order, Visit&& visit) {
  const std::size_t nr = rows.size();
  for (std::size_t r0 = 0; r0 < nr; ++r0) {
    const Run& run = rows[order.forward_y ? r0 : nr - 1 - r0];
    if (order.forward_x) {
      for (int x = run.a; x < run.b; ++x) visit(x, run.line);
    } else {
      for (int x = run.b - 1; x >= run.a; --x) visit(x, run.line);
    }
  }
}

// The cells of one colour ((x + y) % 2 == colour) of the runs [r_begin, r_end); visit(x, y).
template <class Visit>
inline void forEachOfColour(const std::vector<Run>& rows, std::size_t r_begin, std::size_t r_end,
                            int colour, Visit&& visit) {
  for (std::size_t r = r_begin; r < r_end; ++r) {
    const Run& run = rows[r];
    for (int x = run.a + ((run.a + run.line + colour) & 1); x < run.b; x += 2) visit(x, run.line);
  }
}

template <class Pass>
inline void splitRows(std::size_t rows, bool two_threads, Pass&& pass, double& maxd) {
  if (!two_threads) {
    pass(std::size_t{0}, rows, maxd);
    return;
  }
  const std::size_t half = rows / 2;
  double md1 = 0.0, md2 = 0.0;
  std::thread t([&] { pass(half, rows, md2); });
  pass(std::size_t{0}, half, md1);
  t.join();
  maxd = std::max({maxd, md1, md2});
}
}  // namespace detail

template <class Add>
inline void HarmonicSolver::forEachCoarseCorrection(Add&& add) const {
  const detail::MgLevel& c = mg_[0];
  const double alpha = options_.mg_correction;
  for (int Y = 0; Y < info_.height; ++Y)
    for (int X = 0; X < info_.width; ++X) {
      const std::size_t p = pad(X, Y);
      if (mg_inc0_[p]) add(p, alpha * c.x[c.pad(X / 2, Y / 2)]);
    }
}

template <class LogValue>
inline bool HarmonicSolver::hasBetterNeighbour(std::size_t p, const LogValue& lv) const {
  auto open = [&](std::size_t q) { return kind_[q] == kFree || kind_[q] == kGoal; };
  return detail::hasStrictlyBetterNeighbour(p, static_cast<long>(stride_), open, lv);
}

template <class Elapsed>
inline bool HarmonicSolver::outOfBudget(const Budget& budget, const Elapsed& elapsed,
                                        SolveResult& r) const {
  if (total_iterations_ >= options_.max_iterations ||
      (budget.iterations > 0 && r.iterations >= budget.iterations)) {
    r.status = SolveStatus::kIterationBudget;
    return true;
  }
  if (budget.time_ms > 0.0 && elapsed() >= budget.time_ms) {
    r.status = SolveStatus::kTimeBudget;
    return true;
  }
  return false;
}

// Whether a sweep splits its rows over two threads (see splitRows).
inline bool HarmonicSolver::twoThreadSweep() const {
  return options_.threads == 2 && unknowns_.size() > 50000;
}

// The fields every result starts with: size, omega, iterations, the last change.
inline SolveResult HarmonicSolver::resultHeader() const {
  SolveResult r;
  r.unknowns = unknowns_.size();
  r.omega = omega_;
  r.total_iterations = total_iterations_;
  r.max_change = last_max_change_;
  return r;
}

}  // namespace harmonic
}  // namespace harmonic_nav
