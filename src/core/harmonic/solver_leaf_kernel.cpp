// The leaf problem of HarmonicSolver's Kernel::kQuadtree (harmonic/detail/leaf_kernel.hpp):
// seed 000's variable kernel (Eq. 3) on the leaves of a quadtree of the free space, its
// multigrid and the field back on the cells. The solver's side (solve / evaluate, the cells'
// certificate) is solver_quadtree.cpp. docs/harmonic.md "Quadtree kernel".
//
// The leaf problem. Leaves are aligned squares of free goal-connected cells, of side up to
// 2^max_level, that keep ceil(margin * side) free cells between them and any blocked cell, goal
// cell or the map border (so the leaves are refined next to obstacles and the goal: with
// margin > 0 only 1x1 leaves touch them, where Eq. 3 is exactly the 5-point stencil). Goal cells
// are 1x1 leaves held at u = 1. Each free leaf i: u_i = sum_n u_n / R_n / sum_n 1 / R_n over its
// edge neighbours (R the distance between centres; a blocked cell or the border a neighbour at
// u = 0). Scaled storage u = exp(-D) w with D a leaf-graph Dijkstra distance weighted by the
// decay of a strip as wide as the leaf's clearance (the uniform guess's weight), so
// w_i = sum a_in w_n + b_i with a_in = g_in exp(D_i - D_n), g_in = (1/R_n) / sum(1/R).
// Multigrid: aggregates are the leaves of one aligned 2^(l+1) block (the geometric 2x2
// aggregation of the uniform solver, with big leaves alone until their own level), Galerkin
// coarse operators with restriction weights sum(1/R)_i exp(-2 (D_i - D_I)) (the scaled image
// of the symmetric u-space product), members more than 3 above the aggregate's scale left out,
// the same W-cycle, limited correction, rebase and stagnation guard as the uniform multigrid.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <queue>
#include <stdexcept>
#include <utility>
#include <vector>

#include "harmonic_nav/core/harmonic/detail/leaf_kernel.hpp"
#include "harmonic_nav/core/harmonic/detail/solver_inline.hpp"
#include "harmonic_nav/core/harmonic/solver.hpp"

namespace harmonic_nav {
namespace harmonic {
namespace detail {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kExclude = 3.0;       // as HarmonicSolver::kMgExclude
constexpr std::size_t kCoarsest = 64;  // as HarmonicSolver::kMgCoarsest
constexpr int kCoarseSweeps = 20;
constexpr double kRebaseLo = 1.0 / 7.38905609893065, kRebaseHi = 7.38905609893065;

double lse(const double* t, int n) {
  double m = -kInf;
  for (int i = 0; i < n; ++i) m = std::max(m, t[i]);
  if (m == -kInf) return m;
  double s = 0.0;
  for (int i = 0; i < n; ++i) s += std::exp(t[i] - m);
  return m + std::log(s);
}
}  // namespace

void LeafLevel::sweep(bool fwd) {
  const long N = static_cast<long>(n);
  const int* bg = begin.data();
  const int* cl = col.data();
  const double* cf = c.data();
  double* xx = x.data();
  auto up = [&](long i) {
    double s = b[static_cast<std::size_t>(i)];
    for (int k = bg[i]; k < bg[i + 1]; ++k) s += cf[k] * xx[cl[k]];
    xx[i] = s * id[static_cast<std::size_t>(i)];
  };
  if (fwd)
    for (long i = 0; i < N; ++i) up(i);
  else
    for (long i = N - 1; i >= 0; --i) up(i);
}

void LeafLevel::residual() {
  for (std::size_t i = 0; i < n; ++i) {
    double s = b[i] - d[i] * x[i];
    for (int k = begin[i]; k < begin[i + 1]; ++k) s += c[static_cast<std::size_t>(k)] * x[col[k]];
    r[i] = id[i] != 0.0 ? s : 0.0;
  }
}

LeafKernel::LeafKernel(const std::vector<std::uint8_t>& kind, const GridInfo& info,
                       const LeafKernelOptions& o, const std::vector<double>* cell_guess,
                       const LeafKernel* old)
    : o_(o), info_(info), W_(info.width), H_(info.height) {
  res_hist_[0] = res_hist_[1] = res_hist_[2] = kInf;
  build(kind);
  initScale(kind, cell_guess, old);
  coefficients();
  hierarchy();
}

// Leaves by summed-area tables of the free cells (kind 1) and the open cells (kind 1 or 2).
void LeafKernel::build(const std::vector<std::uint8_t>& kind) {
  const std::size_t S = static_cast<std::size_t>(W_) + 2;
  auto kd = [&](int x, int y) {
    return kind[static_cast<std::size_t>(y + 1) * S + static_cast<std::size_t>(x + 1)];
  };
  const std::size_t SW = static_cast<std::size_t>(W_) + 1;
  std::vector<std::int32_t> sf(SW * static_cast<std::size_t>(H_ + 1), 0), so(sf.size(), 0);
  for (int y = 0; y < H_; ++y) {
    std::int32_t rf = 0, ro = 0;
    for (int x = 0; x < W_; ++x) {
      const std::uint8_t k = kd(x, y);
      rf += k == 1;
      ro += k == 1 || k == 2;
      const std::size_t q = static_cast<std::size_t>(y + 1) * SW + static_cast<std::size_t>(x + 1);
      sf[q] = sf[q - SW] + rf;
      so[q] = so[q - SW] + ro;
    }
  }
  auto count = [&](const std::vector<std::int32_t>& s, int x0, int y0, int x1, int y1) {
    x0 = std::max(x0, 0);
    y0 = std::max(y0, 0);
    x1 = std::min(x1, W_);
    y1 = std::min(y1, H_);
    if (x1 <= x0 || y1 <= y0) return 0L;
    auto at = [&](int x, int y) {
      return static_cast<long>(s[static_cast<std::size_t>(y) * SW + static_cast<std::size_t>(x)]);
    };
    return at(x1, y1) - at(x0, y1) - at(x1, y0) + at(x0, y0);
  };
  node_.assign(static_cast<std::size_t>(W_) * static_cast<std::size_t>(H_), -1);
  leaf_.clear();
  ngoal_ = 0;
  std::function<void(int, int, int)> rec = [&](int x0, int y0, int s) {
    if (x0 >= W_ || y0 >= H_) return;
    if (count(so, x0, y0, x0 + s, y0 + s) == 0) return;
    if (s == 1) {
      const std::uint8_t k = kd(x0, y0);
      const std::size_t c = info_.index(x0, y0);
      if (k == 2) {
        node_[c] = -2;
        ++ngoal_;
      } else {
        node_[c] = static_cast<int>(leaf_.size());
        leaf_.push_back({x0, y0, 1});
      }
      return;
    }
    const long m = static_cast<long>(std::ceil(o_.margin * s));
    const long e = s + 2 * m;
    const int gdx = std::max({0, x0 - o_.goal.x, o_.goal.x - (x0 + s - 1)});
    const int gdy = std::max({0, y0 - o_.goal.y, o_.goal.y - (y0 + s - 1)});
    const bool near_goal = std::max(gdx, gdy) < o_.goal_margin * s;
    if (!near_goal && x0 + s <= W_ && y0 + s <= H_ &&
        count(sf, x0, y0, x0 + s, y0 + s) == long(s) * s &&
        count(sf, static_cast<int>(x0 - m), static_cast<int>(y0 - m), static_cast<int>(x0 + s + m),
              static_cast<int>(y0 + s + m)) == e * e) {
      const int id = static_cast<int>(leaf_.size());
      leaf_.push_back({x0, y0, s});
      for (int y = y0; y < y0 + s; ++y)
        for (int x = x0; x < x0 + s; ++x) node_[info_.index(x, y)] = id;
      return;
    }
    const int h = s / 2;
    rec(x0, y0, h);
    rec(x0 + h, y0, h);
    rec(x0, y0 + h, h);
    rec(x0 + h, y0 + h, h);
  };
  const int T = 1 << o_.max_level;
  for (int y = 0; y < H_; y += T)
    for (int x = 0; x < W_; x += T) rec(x, y, T);
  n_ = leaf_.size();

  // the kernel: edge neighbours, each once, weight 1 / R
  begin_.assign(n_ + 1, 0);
  col_.clear();
  g_.clear();
  gb_.assign(n_, 0.0);
  wsum_.assign(n_, 0.0);
  std::vector<long> nb;  // free leaf index, or -(cell + 1) for a goal cell
  for (std::size_t i = 0; i < n_; ++i) {
    begin_[i] = static_cast<int>(col_.size());
    const Leaf& L = leaf_[i];
    nb.clear();
    double blocked_w = 0.0;
    auto visit = [&](int x, int y) {
      const int nd = info_.inBounds(x, y) ? node_[info_.index(x, y)] : -1;
      if (nd == -1) {
        blocked_w += 1.0 / std::hypot(x + 0.5 - cx(i), y + 0.5 - cy(i));
      } else if (nd == -2) {
        nb.push_back(-static_cast<long>(info_.index(x, y)) - 1);
      } else {
        nb.push_back(nd);
      }
    };
    for (int t = 0; t < L.size; ++t) {
      visit(L.x0 + t, L.y0 - 1);
      visit(L.x0 + t, L.y0 + L.size);
      visit(L.x0 - 1, L.y0 + t);
      visit(L.x0 + L.size, L.y0 + t);
    }
    std::sort(nb.begin(), nb.end());
    nb.erase(std::unique(nb.begin(), nb.end()), nb.end());
    double ws = blocked_w, wg = 0.0;
    const std::size_t first = g_.size();
    for (long q : nb) {
      double R;
      if (q < 0) {
        const std::size_t c = static_cast<std::size_t>(-q - 1);
        const int gx = static_cast<int>(c % static_cast<std::size_t>(W_));
        const int gy = static_cast<int>(c / static_cast<std::size_t>(W_));
        R = std::hypot(gx + 0.5 - cx(i), gy + 0.5 - cy(i));
        wg += 1.0 / R;
      } else {
        const std::size_t j = static_cast<std::size_t>(q);
        R = std::hypot(cx(j) - cx(i), cy(j) - cy(i));
        col_.push_back(static_cast<int>(j));
        g_.push_back(1.0 / R);
      }
      ws += 1.0 / R;
    }
    for (std::size_t k = first; k < g_.size(); ++k) g_[k] /= ws;
    gb_[i] = wg / ws;
    wsum_[i] = ws;
  }
  begin_[n_] = static_cast<int>(col_.size());
}

// D: Dijkstra over the leaf graph from the goal cells, an edge of length R costing R times the
// mean strip decay acosh(2 - cos(pi / (2h))) of its ends, h = clearance + 1/2 at the leaf centre
// (the default); or (from_guess, or a warm start) -log u of `cell_guess` averaged over the leaf,
// a leaf of the old map's tree (`old`) its old value.
void LeafKernel::initScale(const std::vector<std::uint8_t>& kind,
                           const std::vector<double>* cell_guess, const LeafKernel* old) {
  const std::size_t S = static_cast<std::size_t>(W_) + 2;
  std::vector<double> D(n_, kInf);
  if (cell_guess && (old || o_.from_guess)) {
    const std::vector<double>& g = *cell_guess;
    auto at = [&](int x, int y) {
      return g[static_cast<std::size_t>(y + 1) * S + static_cast<std::size_t>(x + 1)];
    };
    bool ok = true;
    for (std::size_t i = 0; i < n_ && ok; ++i) {
      const Leaf& L = leaf_[i];
      const int j =
          old && old->W_ == W_ && old->H_ == H_ ? old->node_[info_.index(L.x0, L.y0)] : -1;
      if (j >= 0 && old->leaf_[static_cast<std::size_t>(j)].x0 == L.x0 &&
          old->leaf_[static_cast<std::size_t>(j)].y0 == L.y0 &&
          old->leaf_[static_cast<std::size_t>(j)].size == L.size &&
          old->lv_[0].x[static_cast<std::size_t>(j)] > 0.0) {  // the same leaf: its old value
        const LeafLevel& oz = old->lv_[0];
        D[i] = oz.D[static_cast<std::size_t>(j)] - std::log(oz.x[static_cast<std::size_t>(j)]);
      } else {  // the mean of log u over the leaf
        double s = 0.0;
        for (int y = L.y0; y < L.y0 + L.size; ++y)
          for (int x = L.x0; x < L.x0 + L.size; ++x) s += at(x, y);
        D[i] = -s / (static_cast<double>(L.size) * L.size);
      }
      ok = std::isfinite(D[i]);
    }
    if (ok) {
      scaleFinish(std::move(D));
      return;
    }
    std::fill(D.begin(), D.end(), kInf);
  }
  Grid<std::uint8_t> mask(info_, 1);
  for (int y = 0; y < H_; ++y)
    for (int x = 0; x < W_; ++x) {
      const std::uint8_t k =
          kind[static_cast<std::size_t>(y + 1) * S + static_cast<std::size_t>(x + 1)];
      mask(x, y) = (k == 1 || k == 2) ? 0 : 1;
    }
  const Grid<float> cl = chamferClearance(mask);
  std::vector<double> rate(n_);
  auto decay = [](double h) { return std::acosh(2.0 - std::cos(kPi / (2.0 * h))); };
  for (std::size_t i = 0; i < n_; ++i) {
    const Leaf& L = leaf_[i];
    const double c = cl(L.x0 + L.size / 2, L.y0 + L.size / 2);
    rate[i] = decay(std::max(1.0, c + 0.5));
  }
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> pq;
  for (std::size_t i = 0; i < n_; ++i)
    if (gb_[i] > 0.0) {
      // distance to the nearest goal neighbour: the leaf is 1x1 next to it (margin > 0) or the
      // centre distance at most
      const double R = 1.0 / (gb_[i] * wsum_[i]);
      D[i] = std::min(D[i], rate[i] * std::max(1.0, R));
      pq.push({D[i], static_cast<int>(i)});
    }
  while (!pq.empty()) {
    const auto [d, i] = pq.top();
    pq.pop();
    if (d > D[static_cast<std::size_t>(i)]) continue;
    for (int k = begin_[static_cast<std::size_t>(i)]; k < begin_[static_cast<std::size_t>(i) + 1];
         ++k) {
      const std::size_t j = static_cast<std::size_t>(col_[static_cast<std::size_t>(k)]);
      const double R = std::hypot(cx(j) - cx(static_cast<std::size_t>(i)),
                                  cy(j) - cy(static_cast<std::size_t>(i)));
      const double nd = d + R * 0.5 * (rate[j] + rate[static_cast<std::size_t>(i)]);
      if (nd < D[j]) {
        D[j] = nd;
        pq.push({nd, static_cast<int>(j)});
      }
    }
  }
  scaleFinish(std::move(D));
}

void LeafKernel::scaleFinish(std::vector<double> D) {
  lv_.assign(1, LeafLevel{});
  LeafLevel& z = lv_[0];
  z.n = n_;
  z.D = std::move(D);
  z.x.assign(n_, 1.0);
  for (std::size_t i = 0; i < n_; ++i)
    if (!std::isfinite(z.D[i])) {  // not connected (cannot happen for goal-connected cells)
      z.D[i] = 1e300;
      z.x[i] = 0.0;
    }
  z.begin = begin_;
  z.col = col_;
  z.d.assign(n_, 1.0);
  z.id.assign(n_, 1.0);
  z.X.resize(n_);
  z.Y.resize(n_);
  for (std::size_t i = 0; i < n_; ++i) {
    z.X[i] = leaf_[i].x0;
    z.Y[i] = leaf_[i].y0;
  }
  tmp_.assign(n_, 0.0);
}

void LeafKernel::coefficients() {
  LeafLevel& z = lv_[0];
  z.c.resize(g_.size());
  z.b.resize(n_);
  z.r.assign(n_, 0.0);
  for (std::size_t i = 0; i < n_; ++i) {
    for (int k = begin_[i]; k < begin_[i + 1]; ++k) {
      const std::size_t kk = static_cast<std::size_t>(k);
      z.c[kk] =
          g_[kk] * std::exp(std::min(700.0, z.D[i] - z.D[static_cast<std::size_t>(col_[kk])]));
    }
    z.b[i] = gb_[i] > 0.0 ? gb_[i] * std::exp(std::min(700.0, z.D[i])) : 0.0;
  }
}

void LeafKernel::rebase() {
  ++rebases_;
  LeafLevel& z = lv_[0];
  for (std::size_t i = 0; i < n_; ++i)
    if (z.x[i] > 0.0) {
      const double sc = std::clamp(z.x[i], 1e-250, 1e250);
      z.D[i] -= std::log(sc);
      z.x[i] /= sc;
    }
  coefficients();
  hierarchy();
  res_hist_[0] = res_hist_[1] = res_hist_[2] = kInf;
}

void LeafKernel::hierarchy() {
  lv_.resize(1);
  if (!o_.multigrid) return;
  LeafLevel& z = lv_[0];
  z.rho.assign(n_, 0.0);
  z.agg.assign(n_, -1);
  int sh = 1;
  while (lv_.back().n > kCoarsest && lv_.size() < 24) {
    LeafLevel c;
    const LeafLevel& f = lv_.back();
    // aggregates: the nodes of one aligned 2^sh block
    const int cw = (W_ >> sh) + 1, ch = (H_ >> sh) + 1;
    std::vector<int> key(static_cast<std::size_t>(cw) * static_cast<std::size_t>(ch), -1);
    for (std::size_t i = 0; i < f.n; ++i) {
      const std::size_t q = static_cast<std::size_t>(f.Y[i] >> sh) * static_cast<std::size_t>(cw) +
                            static_cast<std::size_t>(f.X[i] >> sh);
      if (key[q] < 0) {
        key[q] = static_cast<int>(c.X.size());
        c.X.push_back(f.X[i]);
        c.Y.push_back(f.Y[i]);
        c.D.push_back(kInf);
      }
      c.D[static_cast<std::size_t>(key[q])] =
          std::min(c.D[static_cast<std::size_t>(key[q])], f.D[i]);
    }
    c.n = c.X.size();
    if (c.n >= f.n) break;  // nothing merges any more
    coarsen(c);             // sets the finer level's aggregates and restriction weights
    lv_.push_back(std::move(c));
    ++sh;
  }
}

// Galerkin product of the finer level f (the last of lv_) into c (node coordinates and scales
// already set).
void LeafKernel::coarsen(LeafLevel& c) {
  LeafLevel& f = lv_.back();
  const int sh = static_cast<int>(lv_.size());
  const int cw = (W_ >> sh) + 1;
  std::vector<int> key(static_cast<std::size_t>(cw) * static_cast<std::size_t>((H_ >> sh) + 1), -1);
  for (std::size_t I = 0; I < c.n; ++I)
    key[static_cast<std::size_t>(c.Y[I] >> sh) * static_cast<std::size_t>(cw) +
        static_cast<std::size_t>(c.X[I] >> sh)] = static_cast<int>(I);
  f.agg.assign(f.n, -1);
  f.rho.assign(f.n, 0.0);
  const bool top = lv_.size() == 1;
  for (std::size_t i = 0; i < f.n; ++i) {
    const int I = key[static_cast<std::size_t>(f.Y[i] >> sh) * static_cast<std::size_t>(cw) +
                      static_cast<std::size_t>(f.X[i] >> sh)];
    const double dd = f.D[i] - c.D[static_cast<std::size_t>(I)];
    if (f.id[i] != 0.0 && dd <= kExclude) {
      f.agg[i] = I;
      f.rho[i] = (top ? wsum_[i] : 1.0) * std::exp(-2.0 * dd);
    }
  }
  // members of each aggregate (counting sort)
  std::vector<int> mb(c.n + 1, 0), mem(f.n);
  for (std::size_t i = 0; i < f.n; ++i)
    if (f.agg[i] >= 0) ++mb[static_cast<std::size_t>(f.agg[i]) + 1];
  for (std::size_t I = 0; I < c.n; ++I) mb[I + 1] += mb[I];
  {
    std::vector<int> pos(mb.begin(), mb.end() - 1);
    for (std::size_t i = 0; i < f.n; ++i)
      if (f.agg[i] >= 0)
        mem[static_cast<std::size_t>(pos[static_cast<std::size_t>(f.agg[i])]++)] =
            static_cast<int>(i);
  }
  c.begin.assign(c.n + 1, 0);
  c.col.clear();
  c.c.clear();
  c.d.assign(c.n, 0.0);
  c.id.assign(c.n, 0.0);
  std::vector<int> where(c.n, -1);
  for (std::size_t I = 0; I < c.n; ++I) {
    c.begin[I] = static_cast<int>(c.col.size());
    const std::size_t row0 = c.col.size();
    for (int m = mb[I]; m < mb[I + 1]; ++m) {
      const std::size_t p = static_cast<std::size_t>(mem[static_cast<std::size_t>(m)]);
      const double rh = f.rho[p];
      c.d[I] += rh * f.d[p];
      for (int k = f.begin[p]; k < f.begin[p + 1]; ++k) {
        const int J = f.agg[static_cast<std::size_t>(f.col[static_cast<std::size_t>(k)])];
        if (J < 0) continue;
        const double cf = rh * f.c[static_cast<std::size_t>(k)];
        if (static_cast<std::size_t>(J) == I) {
          c.d[I] -= cf;
        } else if (where[static_cast<std::size_t>(J)] < 0 ||
                   static_cast<std::size_t>(where[static_cast<std::size_t>(J)]) < row0) {
          where[static_cast<std::size_t>(J)] = static_cast<int>(c.col.size());
          c.col.push_back(J);
          c.c.push_back(cf);
        } else {
          c.c[static_cast<std::size_t>(where[static_cast<std::size_t>(J)])] += cf;
        }
      }
    }
    if (c.d[I] > 1e-300) c.id[I] = 1.0 / c.d[I];
  }
  c.begin[c.n] = static_cast<int>(c.col.size());
  c.x.assign(c.n, 0.0);
  c.b.assign(c.n, 0.0);
  c.r.assign(c.n, 0.0);
  c.rho.assign(c.n, 0.0);
  c.agg.assign(c.n, -1);
}

void LeafKernel::cycle(std::size_t l) {
  LeafLevel& f = lv_[l];
  if (l + 1 == lv_.size()) {
    for (int k = 0; k < kCoarseSweeps; ++k) f.sweep(k % 2 == 0);
    return;
  }
  for (int k = 0; k < o_.smoothing; ++k) f.sweep(k % 2 == 0);
  f.residual();
  LeafLevel& c = lv_[l + 1];
  std::fill(c.b.begin(), c.b.end(), 0.0);
  std::fill(c.x.begin(), c.x.end(), 0.0);
  for (std::size_t i = 0; i < f.n; ++i)
    if (f.agg[i] >= 0) c.b[static_cast<std::size_t>(f.agg[i])] += f.rho[i] * f.r[i];
  for (int k = 0; k < o_.cycle; ++k) cycle(l + 1);
  for (std::size_t i = 0; i < f.n; ++i)
    if (f.agg[i] >= 0) f.x[i] += o_.correction * c.x[static_cast<std::size_t>(f.agg[i])];
  for (int k = 0; k < o_.smoothing; ++k) f.sweep(k % 2 == 1);
}

void LeafKernel::relax(bool fwd, double omega) {
  LeafLevel& z = lv_[0];
  auto up = [&](std::size_t i) {
    double s = z.b[i];
    for (int k = begin_[i]; k < begin_[i + 1]; ++k)
      s += z.c[static_cast<std::size_t>(k)] *
           z.x[static_cast<std::size_t>(col_[static_cast<std::size_t>(k)])];
    double nv = z.x[i] + omega * (s - z.x[i]);
    if (nv < 0.0) nv = s;
    z.x[i] = nv;
  };
  if (fwd)
    for (std::size_t i = 0; i < n_; ++i) up(i);
  else
    for (std::size_t i = n_; i-- > 0;) up(i);
}

double LeafKernel::iterate(bool stats) {
  LeafLevel& z = lv_[0];
  if (stats) std::copy(z.x.begin(), z.x.end(), tmp_.begin());
  if (!o_.multigrid) {
    relax(iterations_ % 2 == 0, o_.omega);
  } else {
    for (int k = 0; k < o_.smoothing; ++k) relax(k % 2 == 0, 1.0);
    if (lv_.size() > 1) {
      z.residual();
      LeafLevel& c = lv_[1];
      std::fill(c.b.begin(), c.b.end(), 0.0);
      std::fill(c.x.begin(), c.x.end(), 0.0);
      for (std::size_t i = 0; i < n_; ++i)
        if (z.agg[i] >= 0) c.b[static_cast<std::size_t>(z.agg[i])] += z.rho[i] * z.r[i];
      for (int k = 0; k < o_.cycle; ++k) cycle(1);
      for (std::size_t i = 0; i < n_; ++i) {
        if (z.agg[i] < 0) continue;
        double e = o_.correction * c.x[static_cast<std::size_t>(z.agg[i])];
        const double w = z.x[i];
        if (w > 0.0 && e > 2.0 * w) e = 2.0 * w;
        if (e < -0.5 * w) e = -0.5 * w;
        z.x[i] = w + e;
      }
    }
    for (int k = 0; k < o_.smoothing; ++k) relax(k % 2 == 1, 1.0);
  }
  ++iterations_;
  double maxd = 0.0;
  if (stats)
    for (std::size_t i = 0; i < n_; ++i)
      maxd = std::max(maxd, std::abs(z.x[i] - tmp_[i]) * std::exp(-z.D[i]));
  const bool stagnant = o_.multigrid && res_hist_[0] < kInf && res_hist_[2] >= 0.99 * res_hist_[0];
  bool out = false;
  for (std::size_t i = 0; i < n_ && !out; ++i)
    out = z.x[i] > 0.0 && (z.x[i] < (o_.multigrid ? kRebaseLo : 1e-100) ||
                           z.x[i] > (o_.multigrid ? kRebaseHi : 1e100));
  if (stagnant || out) rebase();
  return maxd;
}

double LeafKernel::updatesPerIteration() const {
  if (!o_.multigrid) return static_cast<double>(n_);
  const double per = 2.0 * o_.smoothing + 2.0;
  double u = static_cast<double>(n_) * per, visits = 1.0;
  for (std::size_t l = 1; l < lv_.size(); ++l) {
    visits *= o_.cycle;
    u += visits * static_cast<double>(lv_[l].n) * (l + 1 == lv_.size() ? kCoarseSweeps : per);
  }
  return u;
}

double LeafKernel::residual(std::size_t& unreached) const {
  const LeafLevel& z = lv_[0];
  double res = 0.0;
  unreached = 0;
  for (std::size_t i = 0; i < n_; ++i) {
    double s = z.b[i];
    for (int k = begin_[i]; k < begin_[i + 1]; ++k)
      s += z.c[static_cast<std::size_t>(k)] *
           z.x[static_cast<std::size_t>(col_[static_cast<std::size_t>(k)])];
    if (!(z.x[i] > 0.0)) {
      ++unreached;
      if (s != 0.0) res = kInf;
      continue;
    }
    res = std::max(res, std::abs(s - z.x[i]) / z.x[i]);
  }
  res_hist_[0] = res_hist_[1];
  res_hist_[1] = res_hist_[2];
  res_hist_[2] = res;
  return res;
}

void LeafKernel::cellField(std::vector<double>& out) const {
  const std::size_t S = static_cast<std::size_t>(W_) + 2;
  out.assign(S * static_cast<std::size_t>(H_ + 2), -kInf);
  auto pad = [&](int x, int y) {
    return static_cast<std::size_t>(y + 1) * S + static_cast<std::size_t>(x + 1);
  };
  const LeafLevel& z = lv_[0];
  std::vector<double> lv(n_);
  for (std::size_t i = 0; i < n_; ++i) lv[i] = z.x[i] > 0.0 ? std::log(z.x[i]) - z.D[i] : -kInf;
  for (int y = 0; y < H_; ++y)
    for (int x = 0; x < W_; ++x)
      if (node_[info_.index(x, y)] == -2) out[pad(x, y)] = 0.0;
  // a corner point's value: Eq. 3 over the (up to four) leaves or cells around it
  auto corner = [&](int px, int py) {
    double t[4];
    int nt = 0, seen[4];
    double wsum = 0.0;
    for (int k = 0; k < 4; ++k) {
      const int x = px - 1 + (k & 1), y = py - 1 + (k >> 1);
      const int nd = info_.inBounds(x, y) ? node_[info_.index(x, y)] : -1;
      if (nd >= 0) {
        bool dup = false;
        for (int s = 0; s < nt; ++s) dup = dup || seen[s] == nd;
        if (dup) continue;
        const double R = std::max(0.5, std::hypot(cx(static_cast<std::size_t>(nd)) - px,
                                                  cy(static_cast<std::size_t>(nd)) - py));
        wsum += 1.0 / R;
        seen[nt] = nd;
        t[nt++] = lv[static_cast<std::size_t>(nd)] - std::log(R);
      } else {
        const double R = std::hypot(x + 0.5 - px, y + 0.5 - py);
        wsum += 1.0 / R;
        if (nd == -2) {
          seen[nt] = -2 - k;
          t[nt++] = -std::log(R);
        }
      }
    }
    return lse(t, nt) - std::log(wsum);
  };
  for (std::size_t i = 0; i < n_; ++i) {
    const Leaf& L = leaf_[i];
    if (L.size == 1 || lv[i] == -kInf) {
      for (int y = L.y0; y < L.y0 + L.size; ++y)
        for (int x = L.x0; x < L.x0 + L.size; ++x) out[pad(x, y)] = lv[i];
      continue;
    }
    const double c00 = corner(L.x0, L.y0), c10 = corner(L.x0 + L.size, L.y0),
                 c01 = corner(L.x0, L.y0 + L.size), c11 = corner(L.x0 + L.size, L.y0 + L.size);
    const bool ok = c00 > -kInf && c10 > -kInf && c01 > -kInf && c11 > -kInf;
    const double inv = 1.0 / L.size;
    for (int y = L.y0; y < L.y0 + L.size; ++y) {
      const double eta = (y + 0.5 - L.y0) * inv;
      for (int x = L.x0; x < L.x0 + L.size; ++x) {
        const double xi = (x + 0.5 - L.x0) * inv;
        out[pad(x, y)] = ok ? (1 - xi) * (1 - eta) * c00 + xi * (1 - eta) * c10 +
                                  (1 - xi) * eta * c01 + xi * eta * c11
                            : lv[i];
      }
    }
  }
}

}  // namespace detail

}  // namespace harmonic
}  // namespace harmonic_nav
