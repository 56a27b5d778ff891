// Inline private helpers of HarmonicSolver shared by several of its sources in
// src/core/harmonic/ (the FCL x-inl.h pattern): the 5-point means the relaxations, the warm
// start, the residual and the multigrid transfer use per cell. Internal: include it from the
// solver's sources only, after harmonic/solver.hpp.
#pragma once

#include <cstddef>

#include "harmonic_nav/core/harmonic/detail/storage.hpp"
#include "harmonic_nav/core/harmonic/solver.hpp"

namespace harmonic_nav {
namespace harmonic {

// The mean of the four neighbours in the storage's algebra (scaled: sum c_pn w_n).
inline double HarmonicSolver::meanAt(std::size_t p) const {
  const long S = static_cast<long>(stride_);
  const double a = v_[p - 1], b = v_[p + 1], c = v_[static_cast<std::size_t>(static_cast<long>(p) - S)],
               d = v_[static_cast<std::size_t>(static_cast<long>(p) + S)];
  if (scaled()) return cE_[p] * b + cW_[p] * a + cS_[p] * c + cN_[p] * d;
  if (options_.representation == Representation::kLog) return detail::LogRep::mean4(a, b, c, d, weight_[p]);
  return detail::LinearRep::mean4(a, b, c, d, weight_[p]);
}

// The scaled storage's mean sum c_pn w_n.
inline double HarmonicSolver::scaledMean(std::size_t p) const {
  const long S = static_cast<long>(stride_);
  return cE_[p] * v_[p + 1] + cW_[p] * v_[p - 1] + cN_[p] * v_[static_cast<std::size_t>(static_cast<long>(p) + S)] +
         cS_[p] * v_[static_cast<std::size_t>(static_cast<long>(p) - S)];
}

}  // namespace harmonic
}  // namespace harmonic_nav
