// The quadtree variable kernel of HarmonicSolver (SolverOptions::kernel = Kernel::kQuadtree):
// seed 000's Eq. 3 on the leaves of a quadtree of the free space, in the scaled storage
// u = exp(-D) w, relaxed by Gauss-Seidel / SOR on the leaf graph or by an aggregation multigrid
// on it, and interpolated back to the cells. Internal: HarmonicSolver owns one; the
// implementation is src/core/harmonic/solver_leaf_kernel.cpp (the solver's side:
// solver_quadtree.cpp). docs/harmonic.md "Quadtree kernel".
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "harmonic_nav/core/grid.hpp"

namespace harmonic_nav {
namespace harmonic {
namespace detail {

// One level of the leaf multigrid: d_i x_i - sum_k c_k x_{col_k} = b_i (CSR rows).
struct LeafLevel {
  std::size_t n = 0;
  std::vector<int> begin, col;
  std::vector<double> c, d, id, x, b, r, D, rho;
  std::vector<int> X, Y;             // block coordinates of the node at this level
  std::vector<int> agg;              // the coarser node of each node, -1 when left out
  void sweep(bool fwd);
  void residual();
};

struct LeafKernelOptions {
  int max_level = 5;     // largest leaf 2^max_level cells a side
  double margin = 0.5;   // a leaf of side s keeps ceil(margin s) free cells around it
  Cell goal{-1, -1};     // the goal: a leaf of side s stays goal_margin s cells away from it
  double goal_margin = 2.0;
  bool multigrid = true; // else Gauss-Seidel / SOR over the leaves
  double omega = 1.0;    // relaxation (not multigrid)
  int smoothing = 2;
  double correction = 1.5;
  int cycle = 2;
  /// The starting scale D: false the leaf-graph Dijkstra distance, true the mean of
  /// `cell_guess` (the uniform guess) over the leaf's cells.
  bool from_guess = false;
};

class LeafKernel {
 public:
  /// `kind`: the solver's padded kind array (stride W + 2): 1 a free goal-connected cell (an
  /// unknown), 2 a goal cell (u = 1), anything else blocked (u = 0).
  /// `cell_guess`: a log u guess per cell (padded like `kind`), the source of the starting
  /// scale with LeafKernelOptions::from_guess or `old` (null: the leaf-graph distance).
  /// `old`: a warm start after a map change, the leaf problem of the old map (same grid): a
  /// leaf that is one of its leaves starts from that leaf's value, the others from the mean of
  /// `cell_guess` (then required: the old cell field, holes filled) over the leaf.
  LeafKernel(const std::vector<std::uint8_t>& kind, const GridInfo& info,
             const LeafKernelOptions& o, const std::vector<double>* cell_guess = nullptr,
             const LeafKernel* old = nullptr);

  std::size_t leaves() const { return n_; }
  std::size_t goalLeaves() const { return ngoal_; }
  int rebases() const { return rebases_; }
  /// One iteration (a multigrid cycle or a relaxation sweep); the largest change of u when
  /// `stats`.
  double iterate(bool stats);
  /// Leaf updates per iteration (for flop counts).
  double updatesPerIteration() const;
  /// The largest relative residual |sum a w + b - w| / w over the free leaves; `unreached`
  /// counts leaves at w <= 0.
  double residual(std::size_t& unreached) const;
  /// log u of every cell (padded, stride W + 2) from the leaves: a 1x1 leaf its own value; a
  /// larger leaf bilinear in log u between its corners (each corner the Eq. 3 mean of the
  /// leaves around it), which has no interior extremum; goal cells 0; others -inf.
  void cellField(std::vector<double>& out) const;

 private:
  struct Leaf {
    int x0, y0, size;
  };
  double cx(std::size_t i) const { return leaf_[i].x0 + 0.5 * leaf_[i].size; }
  double cy(std::size_t i) const { return leaf_[i].y0 + 0.5 * leaf_[i].size; }
  void build(const std::vector<std::uint8_t>& kind);
  void initScale(const std::vector<std::uint8_t>& kind, const std::vector<double>* cell_guess,
                 const LeafKernel* old);
  void scaleFinish(std::vector<double> D);  // level 0 from the scale D (w = 1)
  void coefficients();  // level 0's a = g exp(D_i - D_n), b = gb exp(D_i)
  void rebase();
  void hierarchy();
  void coarsen(LeafLevel& c);  // the Galerkin product of lv_.back() into c
  void cycle(std::size_t l);
  void relax(bool fwd, double omega);

  LeafKernelOptions o_;
  GridInfo info_;
  int W_ = 0, H_ = 0;
  std::size_t n_ = 0, ngoal_ = 0;
  std::vector<Leaf> leaf_;        // free leaves 0..n_-1 in Z-order
  std::vector<int> node_;         // per cell: free leaf index, -2 goal, -1 blocked
  std::vector<int> begin_, col_;  // level-0 graph over the free leaves
  std::vector<double> g_, gb_, wsum_;  // kernel weights (1/R)/sum(1/R), to goals, sum(1/R)
  std::vector<LeafLevel> lv_;     // lv_[0] the leaves themselves (w = lv_[0].x)
  std::vector<double> tmp_;
  mutable double res_hist_[3];  // residuals of the last three checks (stagnation guard)
  int rebases_ = 0, iterations_ = 0;
};

}  // namespace detail
}  // namespace harmonic
}  // namespace harmonic_nav
