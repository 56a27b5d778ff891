// HarmonicSolver (harmonic/solver.hpp): the initial guesses (distance transform, fast 5/7
// chamfer distance, summed potential), the fast guess's integer bucket-queue search that also
// finds the unknowns, and the chamfer clearance they use.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "harmonic_nav/core/harmonic/solver.hpp"

namespace harmonic_nav {
namespace harmonic {

Grid<float> chamferClearance(const Grid<std::uint8_t>& blocked_mask) {
  const GridInfo& info = blocked_mask.info();
  const int W = info.width, H = info.height;
  const float big = 1e9f;
  Grid<float> d(info, big);
  for (std::size_t i = 0; i < d.size(); ++i)
    if (blocked_mask[i]) d[i] = 0.0f;
  auto at = [&](int x, int y) -> float {
    if (x < 0 || y < 0 || x >= W || y >= H) return 0.0f;  // the border is an obstacle
    return d(x, y);
  };
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      float v = d(x, y);
      if (v == 0.0f) continue;
      v = std::min({v, at(x - 1, y) + 1.0f, at(x, y - 1) + 1.0f, at(x - 1, y - 1) + 1.41421356f,
                    at(x + 1, y - 1) + 1.41421356f});
      d(x, y) = v;
    }
  for (int y = H - 1; y >= 0; --y)
    for (int x = W - 1; x >= 0; --x) {
      float v = d(x, y);
      if (v == 0.0f) continue;
      v = std::min({v, at(x + 1, y) + 1.0f, at(x, y + 1) + 1.0f, at(x + 1, y + 1) + 1.41421356f,
                    at(x - 1, y + 1) + 1.41421356f});
      d(x, y) = v;
    }
  return d;
}

Cell widestFreeCell(const Grid<std::uint8_t>& blocked_mask) {
  const Grid<float> c = chamferClearance(blocked_mask);
  Cell best{0, 0};
  float bv = -1.0f;
  for (int y = 0; y < blocked_mask.height(); ++y)
    for (int x = 0; x < blocked_mask.width(); ++x)
      if (!blocked_mask(x, y) && c(x, y) > bv) {
        bv = c(x, y);
        best = Cell{x, y};
      }
  return best;
}

Grid<double> HarmonicSolver::distanceTransformGuess() const {
  Grid<double> out(info_, kNegInf);
  if (!goal_valid_) return out;
  const Grid<float> clear = chamferClearance(blockedGrid());
  const std::size_t n = kind_.size();
  const long S = static_cast<long>(stride_);
  // half the move weight per cell: a move costs len * (h_a + h_b). The decay rate per cell in
  // a strip of width w (w + 1 between the blocked cell centres that hold u = 0) is exactly
  // acosh(2 - cos(pi / (w + 1))) for the 5-point stencil. The half-width (w + 1) / 2 is
  // estimated as min(c + 1/2, (shorter run through the cell + 1) / 2), c the chamfer clearance:
  // c alone is w / 2 in an even-width corridor (measured: a 4-cell maze corridor then decays at
  // pi / 4 = 0.79 per cell instead of 0.60, e^-370 off after 2000 cells), the run lengths are
  // exact across axis-aligned corridors and c + 1/2 bounds them elsewhere.
  std::vector<int> run_x(n, 0), run_y(n, 0);
  std::vector<detail::Run> deferred_rows, deferred_cols;
  if (deferred_) buildRuns(deferred_rows, deferred_cols);
  for (const detail::Run& r : deferred_ ? deferred_rows : rows_)
    for (int t = r.a; t < r.b; ++t) run_x[pad(t, r.line)] = r.b - r.a;
  for (const detail::Run& r : deferred_ ? deferred_cols : cols_)
    for (int t = r.a; t < r.b; ++t) run_y[pad(r.line, t)] = r.b - r.a;
  std::vector<double> half(n, 0.0);
  double hmax = 1.0;
  for (int y = 0; y < info_.height; ++y)
    for (int x = 0; x < info_.width; ++x) {
      const std::size_t p = pad(x, y);
      if (kind_[p] != kFree && kind_[p] != kGoal) continue;
      const double c = std::max(1.0f, clear(x, y));
      double hw = c + 0.5;
      if (kind_[p] == kFree) hw = std::min(hw, 0.5 * (std::min(run_x[p], run_y[p]) + 1));
      hw = std::max(1.0, hw);
      half[p] = 0.5 * std::acosh(2.0 - std::cos(kPi / (2.0 * hw)));
      hmax = std::max(hmax, hw);
    }
  // Dinitz's bucket queue: every move costs at least 2 * (the smallest half weight), so with
  // buckets that wide every cell in the lowest non-empty bucket is final (exact Dijkstra, O(1)
  // per cell); the buckets are used cyclically (a move spans at most sqrt2 * 2 * acosh(2)).
  const double width = std::acosh(2.0 - std::cos(kPi / (2.0 * hmax))) * (1.0 - 1e-9);
  const std::size_t nb =
      static_cast<std::size_t>(std::ceil(1.41421356237 * std::acosh(2.0) / width)) + 2;
  std::vector<std::vector<std::size_t>> buckets(nb);
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  std::vector<std::uint8_t> done(n, 0);
  std::size_t pending = 0;
  for (std::size_t p = 0; p < n; ++p)
    if (kind_[p] == kGoal) {
      dist[p] = 0.0;
      buckets[0].push_back(p);
      ++pending;
    }
  const long off[8] = {1, -1, S, -S, S + 1, S - 1, -S + 1, -S - 1};
  const double len[8] = {1, 1, 1, 1, 1.41421356237, 1.41421356237, 1.41421356237, 1.41421356237};
  for (std::size_t cur = 0; pending > 0; ++cur) {
    std::vector<std::size_t>& B = buckets[cur % nb];
    while (!B.empty()) {
      const std::size_t p = B.back();
      B.pop_back();
      --pending;
      if (done[p]) continue;
      done[p] = 1;
      const double d = dist[p];
      for (int k = 0; k < 8; ++k) {
        const std::size_t q = static_cast<std::size_t>(static_cast<long>(p) + off[k]);
        if (kind_[q] != kFree || done[q]) continue;
        if (k >= 4) {  // diagonal: no corner cutting (both side cells free)
          const long dx = (k == 4 || k == 6) ? 1 : -1, dy = k < 6 ? S : -S;
          if (kind_[static_cast<std::size_t>(static_cast<long>(p) + dx)] != kFree ||
              kind_[static_cast<std::size_t>(static_cast<long>(p) + dy)] != kFree)
            continue;
        }
        const double nd = d + len[k] * (half[p] + half[q]);
        if (nd < dist[q]) {
          dist[q] = nd;
          buckets[static_cast<std::size_t>(nd / width) % nb].push_back(q);
          ++pending;
        }
      }
    }
  }
  for (int y = 0; y < info_.height; ++y)
    for (int x = 0; x < info_.width; ++x) {
      const std::size_t p = pad(x, y);
      if (kind_[p] == kGoal) out(x, y) = 0.0;
      else if (kind_[p] == kFree && std::isfinite(dist[p])) out(x, y) = -dist[p];
    }
  return out;
}

Grid<double> HarmonicSolver::fastDistanceGuess() const {
  Grid<double> out(info_, kNegInf);
  if (!goal_valid_) return out;
  std::vector<std::uint8_t> kind = kind_;
  for (std::uint8_t& k : kind)
    if (k == kFree) k = kOpen;
  std::unique_ptr<std::int32_t[]> dist;
  fastDistance(kind, dist, nullptr);
  for (int y = 0; y < info_.height; ++y)
    for (int x = 0; x < info_.width; ++x) {
      const std::size_t p = pad(x, y);
      if (kind_[p] == kGoal) out(x, y) = 0.0;
      else if (kind_[p] == kFree && kind[p] == kFree) out(x, y) = -kFastDecay * 0.2 * dist[p];
    }
  return out;
}

Grid<double> HarmonicSolver::summedPotentialGuess(double k_att, double eta, double rho0) const {
  Grid<double> out(info_, kNegInf);
  if (!goal_valid_) return out;
  const Grid<float> clear = chamferClearance(blockedGrid());
  for (int y = 0; y < info_.height; ++y)
    for (int x = 0; x < info_.width; ++x) {
      const std::size_t p = pad(x, y);
      if (kind_[p] == kGoal) out(x, y) = 0.0;
      if (kind_[p] != kFree) continue;
      const double att = k_att * std::hypot(x - goal_.x, y - goal_.y);
      const double rho = std::max(0.5f, clear(x, y));
      const double rep = rho < rho0 ? 0.5 * eta * std::pow(1.0 / rho - 1.0 / rho0, 2) : 0.0;
      out(x, y) = -(att + rep);
    }
  return out;
}

// The 5/7 chamfer geodesic distance from the goal cells by an exact integer bucket queue
// (8 cyclic buckets: a move costs at most 7), moves without corner cutting between cells whose
// kind is kFree, kOpen or kGoal (kOpen: free, not yet known to be goal-connected; reached
// cells become kFree). dist: valid on the cells made kFree (and 0 on goal cells), left
// uninitialised elsewhere (no pass over the grid). `settled`: if given, receives the settled
// cells. Returns the number of cells settled.
std::size_t HarmonicSolver::fastDistance(std::vector<std::uint8_t>& kind,
                                         std::unique_ptr<std::int32_t[]>& dist,
                                         std::vector<std::size_t>* settled_cells) const {
  const std::size_t n = kind.size();
  dist.reset(new std::int32_t[n]);
  const long S = static_cast<long>(stride_);
  std::vector<std::uint32_t> B[8];
  for (auto& b : B) b.reserve(4096);
  std::size_t pending = 0, settled = 0;
  for (std::size_t p = 0; p < n; ++p)
    if (kind[p] == kGoal) {
      dist[p] = 0;
      B[0].push_back(static_cast<std::uint32_t>(p));
      ++pending;
    }
  auto open = [&](std::size_t q) {
    const std::uint8_t k = kind[q];
    return k == kFree || k == kOpen || k == kGoal;
  };
  const long off[4] = {1, -1, S, -S};
  const long dg[4] = {S + 1, S - 1, -S + 1, -S - 1};
  const long sx[4] = {1, -1, 1, -1}, sy[4] = {S, S, -S, -S};
  for (std::int32_t cur = 0; pending > 0; ++cur) {
    std::vector<std::uint32_t>& b = B[cur & 7];
    for (std::size_t i = 0; i < b.size(); ++i) {  // pushes here go to other buckets (cost >= 5)
      const std::size_t p = b[i];
      --pending;
      if (dist[p] != cur) continue;  // stale entry
      ++settled;
      if (settled_cells && kind[p] == kFree) settled_cells->push_back(p);
      for (int k = 0; k < 4; ++k) {
        const std::size_t q = static_cast<std::size_t>(static_cast<long>(p) + off[k]);
        const std::uint8_t kq = kind[q];
        if (kq == kOpen || (kq == kFree && dist[q] > cur + 5)) {
          kind[q] = kFree;
          dist[q] = cur + 5;
          B[(cur + 5) & 7].push_back(static_cast<std::uint32_t>(q));
          ++pending;
        }
      }
      for (int k = 0; k < 4; ++k) {
        const std::size_t q = static_cast<std::size_t>(static_cast<long>(p) + dg[k]);
        const std::uint8_t kq = kind[q];
        if (!(kq == kOpen || (kq == kFree && dist[q] > cur + 7))) continue;
        if (!open(static_cast<std::size_t>(static_cast<long>(p) + sx[k])) ||
            !open(static_cast<std::size_t>(static_cast<long>(p) + sy[k])))
          continue;
        kind[q] = kFree;
        dist[q] = cur + 7;
        B[(cur + 7) & 7].push_back(static_cast<std::uint32_t>(q));
        ++pending;
      }
    }
    b.clear();
  }
  return settled;
}

}  // namespace harmonic
}  // namespace harmonic_nav
