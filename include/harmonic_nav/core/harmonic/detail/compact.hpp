// The compact layout of the finest scaled level (issue 16, item 2; docs/harmonic.md "Compact
// layout"): the unknowns only, in row-major order of the grid, with the coefficients of their
// four neighbours in float or double and the vertical neighbours as int32 indices, so that a
// sweep streams only what it updates. Internal: built from HarmonicSolver::scaledView() (the
// padded scaled state u = exp(-D) w); the sweeps are defined in src/core/harmonic/compact.cpp.
//
// Two orders:
//   kLexicographic  the unknowns (and the goal cells) sorted by padded index. The west and east
//                   neighbours of cell i are i - 1 and i + 1 (coefficient 0 where the neighbour
//                   is not open); north and south by index. One sweep is exactly the solver's
//                   forward Gauss-Seidel sweep (Method::kGaussSeidel, alternate_orderings off).
//   kRedBlack       the red cells ((x + y) even) in row-major order, then the black ones; the
//                   west neighbour by index, the east one is the next cell of the other colour
//                   (west + 1). One sweep is the solver's red-black sweep at a constant omega.
//                   Two ways to find the neighbours: int32 indices per cell, or segments (runs
//                   of cells whose open neighbours lie at constant offsets: the loop then reads
//                   contiguous streams only, and the compiler vectorises it).
// The slots of w: kLexicographic [0] = 0, [1, m] the cells, [m + 1] = 0, [m + 2] = 1;
// kRedBlack [0] = 0, [1, r] the red cells, [r + 1] = 0, [r + 2, m + 1] the black cells,
// [m + 2] = 0, [m + 3] = 1. A goal cell is a cell whose only coefficient is 1 toward the slot
// holding 1, so it keeps w = 1 without a branch; neighbours that are blocked, sinks or the
// border have coefficient 0 and read a slot of the other colour or a 0 slot (never one that the
// pass writes, so that the two threads of a pass share nothing they write).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace harmonic_nav {
namespace harmonic {
namespace detail {

/// The padded scaled state of HarmonicSolver (kind: 1 free unknown, 2 goal, other fixed at 0).
struct ScaledView {
  int width = 0, height = 0;
  std::size_t stride = 0;
  const std::uint8_t* kind = nullptr;
  const double *v = nullptr, *cE = nullptr, *cW = nullptr, *cN = nullptr, *cS = nullptr;
};

enum class CompactOrder { kLexicographic, kRedBlack };

template <class C>
class CompactScaled {
 public:
  CompactScaled() = default;
  /// The layout of the view's cells in `order`, w copied from the view.
  CompactScaled(const ScaledView& view, CompactOrder order);

  CompactOrder order() const { return order_; }
  /// Cells swept (unknowns + goal cells).
  std::size_t cells() const { return cell_.size(); }
  std::size_t unknowns() const { return unknowns_; }
  /// Bytes one cell update streams: 4 coefficients, the int32 indices (or the segments' share)
  /// and w (read and written once); red-black + the other colour's w, read once per pass as
  /// neighbours.
  double bytesPerUpdate(bool indexed = true) const;
  /// kRedBlack: the segments (mean cells per segment = cells() / segments()).
  std::size_t segments() const { return segs_.size(); }

  /// One Gauss-Seidel sweep in the layout's order (kLexicographic only), forward (+x +y) or
  /// backward (-x -y), in the padded sweeps' order of operations (HarmonicSolver::gsScaled).
  void gaussSeidel(bool forward = true);
  /// The forward sweep with the west term fused (FMA; a different rounding, the same iteration);
  /// only where fusedAvailable() (x86 CPUs with FMA).
  void gaussSeidelFused();
  static bool fusedAvailable();
  /// w of the unknowns from / to a padded array (the view's layout); goal cells keep 1.
  void gather(const double* padded);
  void scatter(double* padded) const;
  /// r_p = g_p - w_p (g: the weighted mean of the neighbours) into a padded array, unknowns only.
  void residual(double* padded) const;
  /// One red-black sweep (kRedBlack only): w <- w + omega (g - w), unrelaxed where that would
  /// be negative; each colour split over `threads` (1 or 2) std::threads.
  /// `indexed`: neighbours by the per-cell indices, else by the segments (the same values).
  void redBlack(double omega = 1.0, int threads = 1, bool indexed = false);

  /// w of the unknowns in the view's order (ascending padded index).
  std::vector<double> unknownValues() const;
  /// Padded index of each cell, in layout order.
  const std::vector<std::size_t>& paddedCells() const { return cell_; }

 private:
  struct Segment {
    std::int32_t begin, end;    // cells [begin, end) of one colour
    std::int32_t dw, dn, ds;    // cell i reads slots i + dw, i + dw + 1 (east), i + dn, i + ds
  };
  std::size_t slotOf(std::size_t i) const { return i + 1 + (i >= red_ ? shift_ : 0); }
  void colourPass(std::size_t begin, std::size_t end, double omega);
  void segmentPass(std::size_t s_begin, std::size_t s_end, double omega);
  void buildSegments();
  bool isGoal(std::size_t i) const;

  CompactOrder order_ = CompactOrder::kLexicographic;
  std::size_t unknowns_ = 0;
  std::size_t red_ = 0;             // kRedBlack: cells [0, red_) are red (else red_ = m)
  std::size_t shift_ = 0;           // kRedBlack: 1 (the 0 slot between the colours)
  std::size_t red_segs_ = 0;        // segments [0, red_segs_) are red
  std::vector<Segment> segs_;
  std::vector<double> w_;           // slots, see above
  std::vector<C> cw_, ce_, cn_, cs_;  // per cell
  std::vector<std::int32_t> iw_, in_, is_;  // slot indices (iw_ only for kRedBlack)
  std::vector<std::size_t> cell_;   // padded index per cell
  std::vector<std::int32_t> slot_of_unknown_;  // view order -> slot
};

extern template class CompactScaled<float>;
extern template class CompactScaled<double>;

}  // namespace detail
}  // namespace harmonic
}  // namespace harmonic_nav
