// The quadtree of the free space with the seed's variable-size kernel (seed 000, Eq. 3):
// each free leaf is the inverse-distance-weighted mean of its neighbour leaves,
//     u = sum(u_n / R_n) / sum(1 / R_n),   R_n the distance between leaf centres,
// blocked leaves and the map border held at u = 0, the goal (a 1x1 leaf) at u = 1. Solved in log
// space by Gauss-Seidel over the leaves (the same storage argument as the grid solver), then
// interpolated back to the grid cells with the same kernel (each cell the inverse-distance
// weighted mean of its own leaf and that leaf's neighbours), which gives the grid field whose
// interpolated gradient is followed. The grid field can also seed HarmonicSolver::setLogField.
//
//   harmonic::QuadtreeField qt(cls, goal);         // leaves of up to 2^max_level cells a side
//   harmonic::QuadtreeResult r = qt.solve();
//   Grid<double> logu = qt.toGrid();
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "harmonic_nav/core/grid.hpp"
#include "harmonic_nav/core/harmonic/descent.hpp"
#include "harmonic_nav/core/harmonic/field.hpp"

namespace harmonic_nav {
namespace harmonic {

struct QuadtreeOptions {
  int max_level = 5;                 ///< largest leaf 2^max_level cells a side (0..12)
  double residual_tolerance = 1e-6;  ///< [relative] largest log-space residual over the leaves
  int max_iterations = 100000;       ///< Gauss-Seidel sweeps over the leaves
  void validate() const {
    if (max_level < 0 || max_level > 12)
      throw std::invalid_argument("QuadtreeOptions.max_level must be in 0..12 (got " +
                                  std::to_string(max_level) + ")");
    if (!(residual_tolerance > 0.0))
      throw std::invalid_argument("QuadtreeOptions.residual_tolerance must be > 0");
    if (max_iterations < 1)
      throw std::invalid_argument("QuadtreeOptions.max_iterations must be >= 1 (got " +
                                  std::to_string(max_iterations) + ")");
  }
};

enum class QuadtreeStatus { kConverged, kIterationBudget, kInvalidGoal };
inline const char* toString(QuadtreeStatus s) {
  switch (s) {
    case QuadtreeStatus::kConverged: return "converged";
    case QuadtreeStatus::kIterationBudget: return "iteration_budget";
    case QuadtreeStatus::kInvalidGoal: return "invalid_goal";
  }
  return "?";
}

struct QuadtreeResult {
  QuadtreeStatus status = QuadtreeStatus::kIterationBudget;
  std::size_t free_cells = 0;   ///< free grid cells (all leaves' cells)
  std::size_t free_leaves = 0;  ///< unknowns of the quadtree problem
  int iterations = 0;
  double residual = std::numeric_limits<double>::infinity();
  double updates = 0.0;  ///< leaf updates
  double time_ms = 0.0;
  double reduction() const { return free_leaves ? double(free_cells) / double(free_leaves) : 0.0; }
  std::string summary() const {
    std::ostringstream s;
    s << toString(status) << ": " << free_leaves << " free leaves for " << free_cells
      << " free cells (" << reduction() << "x fewer unknowns), " << iterations
      << " iterations, residual " << residual << ", " << time_ms << " ms";
    return s.str();
  }
};

class QuadtreeField {
 public:
  struct Leaf {
    int x0, y0, size;
    std::uint8_t kind;  // 0 blocked, 1 free, 2 goal
    double cx() const { return x0 + size * 0.5; }
    double cy() const { return y0 + size * 0.5; }
  };

  /// `cls`: 0 free, anything else blocked (CSpace::cls).
  QuadtreeField(const Grid<std::uint8_t>& cls, Cell goal, const QuadtreeOptions& options = {})
      : options_(options), info_(cls.info()), goal_(goal) {
    options_.validate();
    goal_valid_ = cls.inBounds(goal) && cls[goal] == 0;
    leaf_of_.assign(cls.size(), -1);
    int side = 1;
    while (side < std::max(info_.width, info_.height)) side *= 2;
    build(cls, 0, 0, side);
    // neighbours across the four edges (unique), plus the map border as a blocked neighbour
    nbr_begin_.assign(leaves_.size() + 1, 0);
    std::vector<int> scratch;
    for (std::size_t i = 0; i < leaves_.size(); ++i) {
      nbr_begin_[i] = static_cast<int>(nbr_.size());
      const Leaf& L = leaves_[i];
      if (L.kind != 1) continue;
      scratch.clear();
      border_weight_.push_back(0.0);
      auto visit = [&](int x, int y) {
        if (!info_.inBounds(x, y)) {
          // a border cell: a blocked neighbour at the distance from the leaf centre
          border_weight_.back() += 1.0 / std::hypot(x + 0.5 - L.cx(), y + 0.5 - L.cy());
          return;
        }
        scratch.push_back(leaf_of_[info_.index(x, y)]);
      };
      for (int t = 0; t < L.size; ++t) {
        visit(L.x0 + t, L.y0 - 1);
        visit(L.x0 + t, L.y0 + L.size);
        visit(L.x0 - 1, L.y0 + t);
        visit(L.x0 + L.size, L.y0 + t);
      }
      std::sort(scratch.begin(), scratch.end());
      scratch.erase(std::unique(scratch.begin(), scratch.end()), scratch.end());
      double wsum = border_weight_.back();
      for (int n : scratch) {
        const Leaf& N = leaves_[static_cast<std::size_t>(n)];
        const double R = std::hypot(N.cx() - L.cx(), N.cy() - L.cy());
        nbr_.push_back(n);
        nbr_logw_.push_back(-std::log(R));
        wsum += 1.0 / R;
      }
      leaf_logwsum_.resize(i + 1, 0.0);
      leaf_logwsum_[i] = std::log(wsum);
    }
    nbr_begin_[leaves_.size()] = static_cast<int>(nbr_.size());
    leaf_logwsum_.resize(leaves_.size(), 0.0);
    v_.assign(leaves_.size(), kNegInf);
    for (std::size_t i = 0; i < leaves_.size(); ++i)
      if (leaves_[i].kind == 2) v_[i] = 0.0;
  }

  const std::vector<Leaf>& leaves() const { return leaves_; }

  QuadtreeResult solve() {
    const auto t0 = std::chrono::steady_clock::now();
    QuadtreeResult r;
    for (const Leaf& L : leaves_)
      if (L.kind != 0) {
        r.free_cells += static_cast<std::size_t>(L.size) * static_cast<std::size_t>(L.size);
        if (L.kind == 1) ++r.free_leaves;
      }
    if (!goal_valid_) {
      r.status = QuadtreeStatus::kInvalidGoal;
      return r;
    }
    std::vector<double> terms;
    for (int it = 0; it < options_.max_iterations; ++it) {
      const bool forward = it % 2 == 0;
      double res = 0.0;
      const std::size_t n = leaves_.size();
      for (std::size_t k = 0; k < n; ++k) {
        const std::size_t i = forward ? k : n - 1 - k;
        if (leaves_[i].kind != 1) continue;
        const double nv = kernel(i, terms);
        const double d = nv == v_[i] ? 0.0
                                     : (v_[i] == kNegInf || nv == kNegInf
                                            ? std::numeric_limits<double>::infinity()
                                            : std::abs(nv - v_[i]));
        res = std::max(res, d);
        v_[i] = nv;
        r.updates += 1.0;
      }
      r.iterations = it + 1;
      r.residual = res;  // Gauss-Seidel change = residual against partly updated neighbours
      if (res <= options_.residual_tolerance) {
        r.status = QuadtreeStatus::kConverged;
        break;
      }
    }
    r.time_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return r;
  }

  /// The field on the grid as log u: each free cell the inverse-distance weighted mean
  /// (Eq. 3 again) of its own leaf's centre value and the leaf's neighbours; 1x1 leaves keep
  /// their value. -inf on blocked cells and cells not reached.
  Grid<double> toGrid() const {
    Grid<double> out(info_, kNegInf);
    std::vector<double> terms;
    for (std::size_t i = 0; i < leaves_.size(); ++i) {
      const Leaf& L = leaves_[i];
      if (L.kind == 0) continue;
      for (int y = L.y0; y < L.y0 + L.size; ++y)
        for (int x = L.x0; x < L.x0 + L.size; ++x) {
          if (!info_.inBounds(x, y)) continue;
          if (L.size == 1 || L.kind == 2) {
            out(x, y) = v_[i];
            continue;
          }
          const double px = x + 0.5, py = y + 0.5;
          terms.clear();
          double wsum = 0.0;
          auto add = [&](std::size_t j) {
            const Leaf& N = leaves_[j];
            const double d = std::max(0.5, std::hypot(N.cx() - px, N.cy() - py));
            wsum += 1.0 / d;
            if (N.kind != 0 && v_[j] > kNegInf) terms.push_back(v_[j] - std::log(d));
          };
          add(i);
          for (int k = nbr_begin_[i]; k < nbr_begin_[i + 1]; ++k)
            add(static_cast<std::size_t>(nbr_[static_cast<std::size_t>(k)]));
          out(x, y) = lse(terms) - std::log(wsum);
        }
    }
    return out;
  }

 private:
  static double lse(const std::vector<double>& t) {
    double m = kNegInf;
    for (double v : t) m = std::max(m, v);
    if (m == kNegInf) return kNegInf;
    double s = 0.0;
    for (double v : t) s += std::exp(v - m);
    return m + std::log(s);
  }

  double kernel(std::size_t i, std::vector<double>& terms) const {
    terms.clear();
    for (int k = nbr_begin_[i]; k < nbr_begin_[i + 1]; ++k) {
      const std::size_t n = static_cast<std::size_t>(nbr_[static_cast<std::size_t>(k)]);
      if (leaves_[n].kind != 0 && v_[n] > kNegInf)
        terms.push_back(v_[n] + nbr_logw_[static_cast<std::size_t>(k)]);
    }
    return lse(terms) - leaf_logwsum_[i];
  }

  // Leaves: uniform squares of free or blocked cells of side <= 2^max_level; the goal cell is
  // always a leaf of its own.
  void build(const Grid<std::uint8_t>& cls, int x0, int y0, int size) {
    if (x0 >= info_.width || y0 >= info_.height) return;
    const bool has_goal = goal_valid_ && goal_.x >= x0 && goal_.x < x0 + size && goal_.y >= y0 &&
                          goal_.y < y0 + size;
    bool uniform = true, inside = x0 + size <= info_.width && y0 + size <= info_.height;
    const std::uint8_t first = cls(x0, y0) != 0;
    for (int y = y0; y < std::min(y0 + size, info_.height) && uniform; ++y)
      for (int x = x0; x < std::min(x0 + size, info_.width); ++x)
        if ((cls(x, y) != 0) != first) {
          uniform = false;
          break;
        }
    const bool leaf =
        size == 1 || (uniform && inside && !has_goal && size <= (1 << options_.max_level));
    if (!leaf) {
      const int h = size / 2;
      build(cls, x0, y0, h);
      build(cls, x0 + h, y0, h);
      build(cls, x0, y0 + h, h);
      build(cls, x0 + h, y0 + h, h);
      return;
    }
    Leaf L{x0, y0, size, static_cast<std::uint8_t>(first ? 0 : 1)};
    if (has_goal) L.kind = 2;
    const int id = static_cast<int>(leaves_.size());
    leaves_.push_back(L);
    for (int y = y0; y < y0 + size; ++y)
      for (int x = x0; x < x0 + size; ++x) leaf_of_[info_.index(x, y)] = id;
  }

  QuadtreeOptions options_;
  GridInfo info_;
  Cell goal_;
  bool goal_valid_ = false;
  std::vector<Leaf> leaves_;
  std::vector<int> leaf_of_;
  std::vector<int> nbr_begin_, nbr_;
  std::vector<double> nbr_logw_, leaf_logwsum_, border_weight_, v_;
};

}  // namespace harmonic
}  // namespace harmonic_nav
