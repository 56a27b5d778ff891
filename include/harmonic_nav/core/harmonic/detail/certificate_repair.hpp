// The repair of the quadtree kernel's interpolated cell field (docs/harmonic.md "Quadtree
// kernel"): the cells without a strictly better allowed 8-neighbour (the descent certificate's
// move rule) made certified. First cheap local rounds (the 5-point mean, as before); then, if
// cells are left, a priority flood with epsilon (Barnes, Lehman & Mulla 2014, "Priority-flood:
// an optimal depression-filling and watershed-labeling algorithm", here in log u with the goal
// highest) over a box around each cell left, grown until it certifies, the whole grid at last.
// Internal to the solver (src/core/harmonic/solver_quadtree.cpp); a free function so that it is
// tested on its own (test/core/test_harmonic_qtrepair.cpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <queue>
#include <utility>
#include <vector>

#include "harmonic_nav/core/grid.hpp"

namespace harmonic_nav {
namespace harmonic {
namespace detail {

// The kinds the repair reads (HarmonicSolver::Kind's values; anything else is closed).
constexpr std::uint8_t kRepairFree = 1, kRepairGoal = 2;

// The descent certificate's move rule: an allowed 8-neighbour q of p (open: free or goal; a
// diagonal only when both cells beside it are open) with lv(q) > lv(p). The rule is symmetric:
// p -> q is allowed exactly when q -> p is.
template <class Open, class LogValue>
inline bool hasStrictlyBetterNeighbour(std::size_t p, long stride, const Open& open,
                                       const LogValue& lv) {
  auto at = [&](long off) { return static_cast<std::size_t>(static_cast<long>(p) + off); };
  const double here = lv(p);
  for (int k = 0; k < 8; ++k) {
    const int dx = kNeighbourDx[k], dy = kNeighbourDy[k];
    const std::size_t q = at(dx + dy * stride);
    if (!open(q)) continue;
    if (dx != 0 && dy != 0 && (!open(at(dx)) || !open(at(dy * stride)))) continue;
    if (lv(q) > here) return true;
  }
  return false;
}

struct CertificateRepair {
  std::size_t mean_repairs = 0;   // 5-point means taken by the local rounds
  std::size_t left = 0;           // cells the local rounds left uncertified
  std::size_t flood_changed = 0;  // cells the flood lowered
  std::size_t floods = 0;         // boxes flooded (a grown box counts again)
  std::size_t flooded_cells = 0;  // cells visited by the floods, all boxes
  bool whole_grid = false;        // a box grew to the whole grid
  std::size_t changed() const { return mean_repairs + flood_changed; }
};

// kind: the padded grid (row stride `stride`, a closed ring around it), log: log u per cell
// (goal cells count as 0, closed ones as -inf; only free cells are written), cand: cells to
// re-check (every free cell without a strictly better neighbour must be among them). With
// `flood` the result is certified on every goal-connected free cell with a finite log u; cells
// with a strictly ascending allowed path to the goal (after the local rounds) keep their value
// bit for bit, a lowered cell goes to just below the value of the cell that reached it.
inline CertificateRepair repairCertificate(const std::vector<std::uint8_t>& kind,
                                           std::size_t stride, std::vector<double>& log,
                                           std::vector<std::size_t> cand, int rounds = 64,
                                           bool flood = true, int margin = 8) {
  constexpr double kNegInf = -std::numeric_limits<double>::infinity();
  const long S = static_cast<long>(stride);
  const long H = static_cast<long>(kind.size() / stride);
  auto open = [&](std::size_t q) { return kind[q] == kRepairFree || kind[q] == kRepairGoal; };
  auto lv = [&](std::size_t p) {
    return kind[p] == kRepairGoal ? 0.0 : (kind[p] == kRepairFree ? log[p] : kNegInf);
  };
  auto ok = [&](std::size_t p) { return hasStrictlyBetterNeighbour(p, S, open, lv); };
  CertificateRepair r;
  std::vector<std::size_t> next;
  for (int round = 0; round < rounds && !cand.empty(); ++round) {
    next.clear();
    for (std::size_t p : cand) {
      if (kind[p] != kRepairFree || ok(p)) continue;
      double t[4];
      const long off[4] = {1, -1, S, -S};
      for (int k = 0; k < 4; ++k)
        t[k] = lv(static_cast<std::size_t>(static_cast<long>(p) + off[k]));
      const double m = std::max({t[0], t[1], t[2], t[3]});
      if (m == kNegInf) continue;
      double s = 0.0;
      for (double v : t) s += std::exp(v - m);
      log[p] = m + std::log(s / 4.0);
      ++r.mean_repairs;
      for (int k = 0; k < 8; ++k)
        next.push_back(
            static_cast<std::size_t>(static_cast<long>(p) + kNeighbourDx[k] + kNeighbourDy[k] * S));
      next.push_back(p);
    }
    std::sort(next.begin(), next.end());
    next.erase(std::unique(next.begin(), next.end()), next.end());
    cand.swap(next);
  }
  std::vector<std::size_t> left;
  for (std::size_t p : cand)
    if (kind[p] == kRepairFree && !ok(p)) left.push_back(p);
  r.left = left.size();
  if (!flood || left.empty()) return r;

  // Priority flood over the box [x0, x1] x [y0, y1]: seeds are the goal cells in it and the open
  // cells of its outer ring (kept as they are); popped highest first, each unvisited allowed
  // neighbour in the box at or above the popped value goes to just below it. Every visited cell
  // but a seed then has a strictly higher allowed neighbour (the one that reached it), and only
  // the inner cells can change, so the cells outside the box keep their certificate.
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item> pq;
  std::vector<std::uint8_t> seen;
  std::vector<std::pair<std::size_t, double>> undo;
  auto below = [](double v) {
    const double e = v - 1e-12 * std::abs(v);
    return e < v ? e : std::nextafter(v, kNegInf);
  };
  auto floodBox = [&](long x0, long y0, long x1, long y1) {
    const long w = x1 - x0 + 1;
    seen.assign(static_cast<std::size_t>(w * (y1 - y0 + 1)), 0);
    auto local = [&](long x, long y) { return static_cast<std::size_t>((y - y0) * w + (x - x0)); };
    undo.clear();
    for (long y = y0; y <= y1; ++y)
      for (long x = x0; x <= x1; ++x) {
        const std::size_t p = static_cast<std::size_t>(y * S + x);
        const bool ring = x == x0 || x == x1 || y == y0 || y == y1;
        if (!open(p) || !(ring || kind[p] == kRepairGoal)) continue;
        seen[local(x, y)] = 1;
        pq.emplace(lv(p), p);
      }
    while (!pq.empty()) {
      const auto [v, p] = pq.top();
      pq.pop();
      ++r.flooded_cells;
      if (v == kNegInf) continue;  // unreached: nothing is below it
      const long px = static_cast<long>(p) % S, py = static_cast<long>(p) / S;
      for (int k = 0; k < 8; ++k) {
        const int dx = kNeighbourDx[k], dy = kNeighbourDy[k];
        const long qx = px + dx, qy = py + dy;
        if (qx < x0 || qx > x1 || qy < y0 || qy > y1 || seen[local(qx, qy)]) continue;
        const std::size_t q = static_cast<std::size_t>(qy * S + qx);
        if (!open(q)) continue;
        if (dx != 0 && dy != 0 &&
            (!open(static_cast<std::size_t>(py * S + qx)) ||
             !open(static_cast<std::size_t>(qy * S + px))))
          continue;
        seen[local(qx, qy)] = 1;
        if (log[q] >= v) {
          undo.emplace_back(q, log[q]);
          log[q] = below(v);
        }
        pq.emplace(log[q], q);
      }
    }
  };
  for (std::size_t c : left) {
    if (ok(c)) continue;  // certified by an earlier box
    const long cx = static_cast<long>(c) % S, cy = static_cast<long>(c) / S;
    for (long m = margin;; m *= 4) {
      const long x0 = std::max(0L, cx - m), x1 = std::min(S - 1, cx + m);
      const long y0 = std::max(0L, cy - m), y1 = std::min(H - 1, cy + m);
      const bool whole = x0 == 0 && y0 == 0 && x1 == S - 1 && y1 == H - 1;
      floodBox(x0, y0, x1, y1);
      ++r.floods;
      bool good = ok(c);
      for (long y = y0; good && y <= y1; ++y)
        for (long x = x0; good && x <= x1; ++x) {
          const std::size_t p = static_cast<std::size_t>(y * S + x);
          if ((x == x0 || x == x1 || y == y0 || y == y1) && kind[p] == kRepairFree && !ok(p))
            good = false;
        }
      if (good || whole) {
        r.whole_grid = r.whole_grid || whole;
        r.flood_changed += undo.size();
        break;
      }
      for (auto it = undo.rbegin(); it != undo.rend(); ++it) log[it->first] = it->second;
    }
  }
  return r;
}

}  // namespace detail
}  // namespace harmonic
}  // namespace harmonic_nav
