// Grid Dijkstra and A*, and Dijkstra on a general weighted graph.
//
// GridSearch holds a traversability mask (and optionally a graded penalty grid) in a padded
// layout (one blocked cell around the map, so the inner loop has no bounds checks) and answers
// queries:
//   GridSearch gs(mask);                          // or GridSearch(mask, &penalty)
//   GridPlan p = gs.dijkstra(start, goal, opt);   // optimal, early exit at the goal
//   GridPlan q = gs.astar(start, goal, opt);      // optimal (opt.weight 1) or weighted A*
//   gs.potential(goal);  gs.descend(start);        // navfn style: whole-map field, then path
//
// Move costs: length (1 or sqrt 2, no corner cutting) * (1 + (pen[a] + pen[b]) / 2), pen >= 0.
// Every move costs at least 1, so Dijkstra uses Dinitz's bucket queue with bucket width 1:
// every cell in the lowest non-empty bucket [k, k+1) is final (a cell reached from it gets at
// least k + 1), so cells are settled in O(1) each and the result is exact, not approximate.
// A* (opt.weight = 1) uses a bucket queue on f = g + h, buckets 1/kAStarScale cells wide, with
// re-opening: f never decreases along a move (consistent heuristic), a cell closed a fraction
// of a bucket too early is opened again when a cheaper way to it appears, and the search stops
// only when the bucket holding the goal is empty, so the result is exact (see runAStar).
// Weighted A* (opt.weight W > 1, f = g + W h) uses buckets on f (a move may lower f) without
// re-opening; the path costs at most W times the optimum (the proof at runAStar).
// All buffers (field, state bytes, queues) live in the object and are reused: one
// allocation per grid, none per query once the queues have grown.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "harmonic_nav/core/planning/common.hpp"

namespace harmonic_nav {
namespace planning {

struct GridSearchOptions {
  Connectivity connectivity = Connectivity::kEight;
  /// [m] navfn's default_tolerance: when the goal is blocked or unreachable, plan to the
  /// reachable traversable cell nearest to the goal within this radius. 0 = the goal only.
  double goal_tolerance = 0.0;
  /// When the start cell is blocked (robot inside inflated space), treat it as traversable for
  /// this query, so the robot may leave it (navfn clears the start cell the same way).
  bool clear_start = false;
  /// A* only: f = g + weight * h. 1 = optimal A*; W > 1 = weighted A*, the path costs at most
  /// W times the optimum and the search usually expands far fewer cells.
  double weight = 1.0;

  void validate() const {
    if (connectivity != Connectivity::kFour && connectivity != Connectivity::kEight)
      throw std::invalid_argument("GridSearchOptions.connectivity must be 4 or 8");
    if (!(goal_tolerance >= 0.0) || !std::isfinite(goal_tolerance))
      throw std::invalid_argument(
          "GridSearchOptions.goal_tolerance must be finite and >= 0 [m] (got " +
          std::to_string(goal_tolerance) + ")");
    if (!(weight >= 1.0) || !std::isfinite(weight))
      throw std::invalid_argument("GridSearchOptions.weight must be finite and >= 1 (got " +
                                  std::to_string(weight) + ")");
  }
};

namespace detail {

/// Weighted A*'s open list: buckets of width 1 / kScale on f by absolute index (with W > 1 a
/// move may lower f, so a push may land below the current bucket: the lowest non-empty bucket
/// moves back), cells taken last in, first out from the lowest non-empty bucket, so every pop
/// is within one bucket width of the smallest f in the queue. (An exact heap order costs twice
/// the time on Willow; runAStar pays for the bucket width with a slightly smaller weight.)
class BucketQueue {
 public:
  static constexpr double kScale = 64.0;
  /// Empties the queue; keys pushed from now on are >= fmin (bucket 0 starts there).
  void clear(double fmin = 0.0) {
    for (std::size_t b = lowest_; b <= highest_ && b < buckets_.size(); ++b) buckets_[b].clear();
    base_ = fmin;
    size_ = 0;
    lowest_ = std::numeric_limits<std::size_t>::max();
    highest_ = 0;
  }
  bool empty() const { return size_ == 0; }
  void push(double f, std::int32_t cell) {
    const std::size_t b = static_cast<std::size_t>(std::max(0.0, f - base_) * kScale);
    if (b >= buckets_.size()) buckets_.resize(b + b / 2 + 64);
    buckets_[b].push_back(cell);
    ++size_;
    lowest_ = std::min(lowest_, b);
    highest_ = std::max(highest_, b);
  }
  /// Removes and returns the cell pushed last into the lowest non-empty bucket.
  std::int32_t pop() {
    while (buckets_[lowest_].empty()) ++lowest_;
    std::vector<std::int32_t>& v = buckets_[lowest_];
    const std::int32_t cell = v.back();
    v.pop_back();
    --size_;
    return cell;
  }

 private:
  std::vector<std::vector<std::int32_t>> buckets_;
  double base_ = 0.0;
  std::size_t size_ = 0, lowest_ = std::numeric_limits<std::size_t>::max(), highest_ = 0;
};

}  // namespace detail

/// Real: the type of the cost field. double (GridSearch) keeps MovingAI lengths exact to
/// ~1e-12; float (GridSearchF) halves the memory traffic of whole-map fields (relative error
/// ~1e-7 per move, fine for navigation, not for benchmark scoring).
template <class Real>
class BasicGridSearch {
 public:
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  explicit BasicGridSearch(const Grid<std::uint8_t>& mask, const Grid<float>* penalty = nullptr)
      : info_(mask.info()), w_(mask.width()), h_(mask.height()), pw_(w_ + 2) {
    if (penalty && !penalty->info().sameFrame(info_) &&
        !(penalty->width() == w_ && penalty->height() == h_))
      throw std::invalid_argument("GridSearch: penalty grid size differs from the mask");
    const std::size_t n = static_cast<std::size_t>(pw_) * static_cast<std::size_t>(h_ + 2);
    if (n > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
      throw std::invalid_argument("GridSearch: grid of " + std::to_string(w_) + " x " +
                                  std::to_string(h_) +
                                  " cells is too large (padded cell indices must fit in 32 bits)");
    mask_.assign(n, 0);
    for (int y = 0; y < h_; ++y)
      for (int x = 0; x < w_; ++x) mask_[pad(x, y)] = mask(x, y) ? 1 : 0;
    max_weight_ = kSqrt2;
    if (penalty) {
      half_pen_.assign(n, 0.0f);
      float maxp = 0.0f;
      for (int y = 0; y < h_; ++y)
        for (int x = 0; x < w_; ++x) {
          const float p = (*penalty)(x, y);
          if (!(p >= 0.0f) || !std::isfinite(p))
            throw std::invalid_argument("GridSearch: penalty must be finite and >= 0 (cell " +
                                        std::to_string(x) + ", " + std::to_string(y) + ")");
          half_pen_[pad(x, y)] = 0.5f * p;
          maxp = std::max(maxp, p);
        }
      max_weight_ = kSqrt2 * (1.0 + static_cast<double>(maxp));
    }
    dist_.assign(n, static_cast<Real>(kInf));
    state_.assign(n, 0);
    inv_pw_ = 1.0 / static_cast<double>(pw_);
    const int o[8] = {1, pw_, -1, -pw_, pw_ + 1, pw_ - 1, -pw_ - 1, -pw_ + 1};
    for (int k = 0; k < 8; ++k) off_[k] = o[k];
  }

  const GridInfo& info() const { return info_; }
  bool traversable(const Cell& c) const { return info_.inBounds(c) && mask_[pad(c.x, c.y)]; }

  /// Replaces the mask (same size; e.g. a costmap update) without reallocating the buffers.
  void updateMask(const Grid<std::uint8_t>& mask) {
    if (mask.width() != w_ || mask.height() != h_)
      throw std::invalid_argument("GridSearch::updateMask: the mask size differs");
    info_ = mask.info();  // same size; the frame (origin, resolution) may have moved
    for (int y = 0; y < h_; ++y) {
      const std::uint8_t* row = &mask(0, y);
      std::uint8_t* out = mask_.data() + pad(0, y);
      for (int x = 0; x < w_; ++x) out[x] = row[x] ? 1 : 0;
    }
  }

  /// Optimal path by Dijkstra from start, stopping when the goal is settled.
  /// expansions = cells settled.
  GridPlan dijkstra(const Cell& start, const Cell& goal, const GridSearchOptions& opt = {}) {
    return query(start, goal, opt, false);
  }
  /// Optimal path by A* with the octile (8) / Manhattan (4) heuristic. expansions = cells closed.
  GridPlan astar(const Cell& start, const Cell& goal, const GridSearchOptions& opt = {}) {
    return query(start, goal, opt, true);
  }

  /// Whole-map Dijkstra field from `source` (cost to reach `source`, infinite where not
  /// connected). Returns the number of cells settled. Read it with distance() / field().
  std::size_t potential(const Cell& source, Connectivity conn = Connectivity::kEight) {
    if (!traversable(source)) {
      state_ = mask_;  // nothing reached
      return 0;
    }
    return runDijkstra(pad(source.x, source.y), -1, conn);
  }

  /// The cost field of the last search (dijkstra(): from the start; potential(): from the
  /// source). Infinite where not reached.
  double distance(const Cell& c) const {
    return info_.inBounds(c) ? val(pad(c.x, c.y)) : kInf;
  }
  Grid<double> field() const {
    Grid<double> g(info_, kInf);
    for (int y = 0; y < h_; ++y)
      for (int x = 0; x < w_; ++x) g(x, y) = val(pad(x, y));
    return g;
  }

  /// Path from `from` down the last field to its source: at each cell the neighbour n that
  /// minimises field(n) + cost(n, c), which is the exact Bellman predecessor. Empty when `from`
  /// is not reached.
  std::vector<Cell> descend(const Cell& from, Connectivity conn = Connectivity::kEight) const {
    std::vector<Cell> out;
    if (!info_.inBounds(from)) return out;
    std::int64_t c = pad(from.x, from.y);
    if (!(val(c) < kInf)) return out;
    out.push_back(from);
    const int nk = conn == Connectivity::kFour ? 4 : 8;
    const std::size_t limit = static_cast<std::size_t>(w_) * static_cast<std::size_t>(h_) + 1;
    while (dist_[c] > 0 && out.size() <= limit) {
      Real best = dist_[c];
      std::int64_t bn = -1;
      for (int k = 0; k < nk; ++k) {
        const std::int64_t n = c + off_[k];
        if (!mask_[n] || !(val(n) < dist_[c])) continue;
        if (k >= 4 && !(mask_[c + off_[kDiagA[k - 4]]] && mask_[c + off_[kDiagB[k - 4]]])) continue;
        const Real v = dist_[n] + static_cast<Real>(weight(c, n, k));
        if (bn < 0 || v < best) {
          best = v;
          bn = n;
        }
      }
      if (bn < 0) break;  // cannot happen on an exact field; guards against a broken one
      c = bn;
      out.push_back(unpad(c));
    }
    if (dist_[c] > 0) out.clear();
    return out;
  }

 private:
  // A*'s buckets per cell of f, and the relative gain that opens a closed cell again (above
  // the rounding of sums of 1 and sqrt 2 in the field's type).
  static constexpr double kAStarScale = 64.0;
  static constexpr double kReopenRel = sizeof(Real) >= 8 ? 1e-12 : 1e-6;

  // Orthogonal pair of each diagonal (offset order E, N, W, S, NE, NW, SW, SE).
  static constexpr int kDiagA[4] = {0, 2, 2, 0};  // NE: E, NW: W, SW: W, SE: E
  static constexpr int kDiagB[4] = {1, 1, 3, 3};  // NE: N, NW: N, SW: S, SE: S

  // The field value of a padded index: the cost where reached (state 2 settled, 3 tentative),
  // infinity elsewhere. dist_ is only meaningful where state_ says so, which saves filling it.
  double val(std::int64_t p) const {
    return state_[static_cast<std::size_t>(p)] >= 2
               ? static_cast<double>(dist_[static_cast<std::size_t>(p)])
               : kInf;
  }

  std::int64_t pad(int x, int y) const {
    return static_cast<std::int64_t>(y + 1) * pw_ + (x + 1);
  }
  Cell unpad(std::int64_t p) const {
    return Cell{static_cast<int>(p % pw_) - 1, static_cast<int>(p / pw_) - 1};
  }
  double weight(std::int64_t a, std::int64_t b, int k) const {
    const double len = k < 4 ? 1.0 : kSqrt2;
    if (half_pen_.empty()) return len;
    return len * (1.0 + static_cast<double>(half_pen_[a]) + static_cast<double>(half_pen_[b]));
  }

  // Dinitz bucket Dijkstra from src; stops when `target` (padded index, or -1) is settled.
  // state_: 0 blocked, 1 traversable and not reached, 3 reached (dist tentative), 2 settled;
  // odd = may still be relaxed, nonzero = traversable. Bucket slot of a cost d:
  // floor(d) modulo nb, kept as an offset from the current slot (a move adds 1 .. nb - 1).
  std::size_t runDijkstra(std::int64_t src, std::int64_t target, Connectivity conn) {
    state_ = mask_;
    const int nb = static_cast<int>(std::floor(max_weight_)) + 2;
    if (static_cast<int>(buckets_.size()) < nb) buckets_.resize(static_cast<std::size_t>(nb));
    for (auto& b : buckets_) b.clear();
    std::uint8_t* st = state_.data();
    Real* dist = dist_.data();
    dist[src] = 0;
    st[src] = 3;
    buckets_[0].push_back(static_cast<std::int32_t>(src));
    std::size_t pending = 1, count = 0;
    const int nk = conn == Connectivity::kFour ? 4 : 8;
    const bool uniform = half_pen_.empty();
    std::int64_t k = 0;  // floor of the costs in the current bucket
    int slot = 0;        // k modulo nb
    while (pending > 0) {
      std::vector<std::int32_t>& bucket = buckets_[static_cast<std::size_t>(slot)];
      for (std::size_t i = 0; i < bucket.size(); ++i) {
        const std::int64_t c = bucket[i];
        --pending;
        if (st[c] != 3) continue;  // settled already (a stale duplicate)
        st[c] = 2;
        ++count;
        if (c == target) {
          for (auto& b : buckets_) b.clear();
          return count;
        }
        const Real dc = dist[c];
        auto relax = [&](std::int64_t n, Real w) {
          const Real nd = dc + w;
          if (st[n] == 1 || nd < dist[n]) {
            dist[n] = nd;
            st[n] = 3;
            int s2 = slot + static_cast<int>(static_cast<std::int64_t>(nd) - k);
            if (s2 >= nb) s2 -= nb;
            buckets_[static_cast<std::size_t>(s2)].push_back(static_cast<std::int32_t>(n));
            ++pending;
          }
        };
        if (uniform) {
          // Unrolled: orthogonal neighbours, then diagonals gated by their two orthogonals.
          const std::int64_t pw = pw_;
          const std::uint8_t e = st[c + 1], no = st[c + pw], we = st[c - 1], so = st[c - pw];
          if (e & 1) relax(c + 1, Real(1));
          if (no & 1) relax(c + pw, Real(1));
          if (we & 1) relax(c - 1, Real(1));
          if (so & 1) relax(c - pw, Real(1));
          if (nk == 8) {
            const Real d = static_cast<Real>(kSqrt2);
            if (e && no && (st[c + pw + 1] & 1)) relax(c + pw + 1, d);
            if (we && no && (st[c + pw - 1] & 1)) relax(c + pw - 1, d);
            if (we && so && (st[c - pw - 1] & 1)) relax(c - pw - 1, d);
            if (e && so && (st[c - pw + 1] & 1)) relax(c - pw + 1, d);
          }
          continue;
        }
        const std::uint8_t* sc = st + c;
        for (int j = 0; j < nk; ++j) {
          const std::int64_t n = c + off_[j];
          if (!(st[n] & 1)) continue;
          if (j >= 4 && !(sc[off_[kDiagA[j - 4]]] && sc[off_[kDiagB[j - 4]]])) continue;
          relax(n, static_cast<Real>(weight(c, n, j)));
        }
      }
      bucket.clear();
      ++k;
      if (++slot == nb) slot = 0;
    }
    return count;
  }

  // A* from src to target (the path: descent on dist_). weight 1: exact bucket queue on f with
  // re-opening; weight > 1: detail::BucketQueue, no re-opening (see the header comment).
  //
  // Exactness of the bucket queue (bucket k holds keys floor(f * kAStarScale) = k): a move
  // never lowers f (consistent heuristic; a push a rounding below the current bucket goes into
  // it), so buckets below the current one stay empty. Cells of one bucket are taken in any
  // order, so one may be closed before a cheaper way to it is found inside the same bucket; it
  // is then opened again (a gain larger than a rounding, kReopenRel). The search stops when the
  // bucket in which the goal was closed is empty: every cell still open has f at least the
  // next bucket's floor, above the goal's cost, so no open cell leads to a cheaper goal.
  //
  // Bound of the weighted search (no re-opening; pops within d = 1 / BucketQueue::kScale of the
  // smallest key g + w h in the queue, w >= 1, h consistent, every move costs >= 1): when a cell s
  // is closed, g(s) <= w g*(s) + d (g*(s) + 1). Proof as for weighted A* (Likhachev et al. 2003):
  // take the first open cell s' on an optimal path to s; its predecessor p on that path was closed
  // earlier, so g(s') <= g(p) + c(p, s'); s was popped before s', so g(s) + w h(s) < g(s') + w
  // h(s')
  // + d, and consistency gives h(s') <= g*(s) - g*(s') + h(s); hence the bound of p plus d, along
  // a chain of at most g*(s) + 1 such cells down to the start. For the goal, with opt >= 1, the
  // cost is <= (w + 2 d) opt: the search runs with w = W - 2 d, so the path costs <= W opt; where
  // W - 2 d < 1 it runs the exact search instead.
  std::size_t runAStar(std::int64_t src, std::int64_t target, Connectivity conn, double wgt) {
    if (wgt > 1.0) {
      const double d = 1.0 / detail::BucketQueue::kScale;
      wgt = wgt - 2.0 * d > 1.0 ? wgt - 2.0 * d : 1.0;
    }
    state_ = mask_;
    std::uint8_t* st = state_.data();
    Real* dist = dist_.data();
    const std::int64_t pw = pw_;
    const double inv = inv_pw_;
    const int ty = static_cast<int>(target / pw), tx = static_cast<int>(target - ty * pw);
    const bool four = conn == Connectivity::kFour;
    const double ha = wgt, hb = wgt * (kSqrt2 - 1.0);
    auto h = [&](int x, int y) {  // weighted octile (8) / Manhattan (4) distance to the target
      const int dx = std::abs(x - tx), dy = std::abs(y - ty);
      if (four) return ha * static_cast<double>(dx + dy);
      return dx > dy ? ha * dx + hb * dy : ha * dy + hb * dx;
    };
    const bool uniform = half_pen_.empty();
    const Real reopen_rel = static_cast<Real>(kReopenRel);
    // Relaxes the moves out of c and hands each improved neighbour to push(n, f, g).
    auto expand = [&](std::int64_t c, bool reopen, auto&& push) {
      const int cy = static_cast<int>((static_cast<double>(c) + 0.5) * inv);
      const int cx = static_cast<int>(c - cy * pw);
      const Real dc = dist[c];
      auto relax = [&](std::int64_t n, int dx, int dy, Real w) {
        const std::uint8_t sn = st[n];
        const Real nd = dc + w;
        if (sn == 1 || (sn == 3 && nd < dist[n]) ||
            (reopen && sn == 2 && nd < dist[n] - dist[n] * reopen_rel)) {
          dist[n] = nd;
          st[n] = 3;
          push(n, static_cast<double>(nd) + h(cx + dx, cy + dy), nd);
        }
      };
      const std::uint8_t e = st[c + 1], no = st[c + pw], we = st[c - 1], so = st[c - pw];
      if (uniform) {
        if (e) relax(c + 1, 1, 0, Real(1));
        if (no) relax(c + pw, 0, 1, Real(1));
        if (we) relax(c - 1, -1, 0, Real(1));
        if (so) relax(c - pw, 0, -1, Real(1));
        if (four) return;
        const Real d = static_cast<Real>(kSqrt2);
        if (e && no && st[c + pw + 1]) relax(c + pw + 1, 1, 1, d);
        if (we && no && st[c + pw - 1]) relax(c + pw - 1, -1, 1, d);
        if (we && so && st[c - pw - 1]) relax(c - pw - 1, -1, -1, d);
        if (e && so && st[c - pw + 1]) relax(c - pw + 1, 1, -1, d);
        return;
      }
      const int nk = four ? 4 : 8;
      for (int j = 0; j < nk; ++j) {
        const std::int64_t n = c + off_[j];
        if (!st[n]) continue;
        if (j >= 4 && !(st[c + off_[kDiagA[j - 4]]] && st[c + off_[kDiagB[j - 4]]])) continue;
        relax(n, kNeighbourDx[j], kNeighbourDy[j], static_cast<Real>(weight(c, n, j)));
      }
    };
    dist[src] = 0;
    st[src] = 3;
    const int sy = static_cast<int>(src / pw), sx = static_cast<int>(src - sy * pw);
    std::size_t count = 0;
    if (wgt > 1.0) {
      detail::BucketQueue& queue = wqueue_;
      // Every key g + w h >= g + h >= h(start) (consistency): the first bucket starts there.
      queue.clear(h(sx, sy) / wgt);
      auto push = [&](std::int64_t n, double f, Real) {
        queue.push(f, static_cast<std::int32_t>(n));
      };
      push(src, h(sx, sy), Real(0));
      while (!queue.empty()) {
        const std::int64_t c = queue.pop();
        if (st[c] != 3) continue;  // closed already: a stale entry
        st[c] = 2;
        ++count;
        if (c == target) break;
        expand(c, false, push);
      }
      return count;
    }
    const double scale = kAStarScale;
    const int nb = static_cast<int>(std::ceil((max_weight_ + kSqrt2) * scale)) + 2;
    if (static_cast<int>(abuckets_.size()) < nb) abuckets_.resize(static_cast<std::size_t>(nb));
    std::int64_t k = static_cast<std::int64_t>(h(sx, sy) * scale);  // key of the current bucket
    int slot = 0;                                                   // its slot, k modulo nb
    std::size_t pending = 0;
    auto push = [&](std::int64_t n, double f, Real) {
      std::int64_t key = static_cast<std::int64_t>(f * scale);
      if (key < k) key = k;
      int s2 = slot + static_cast<int>(key - k);
      if (s2 >= nb) s2 -= nb;
      abuckets_[static_cast<std::size_t>(s2)].push_back(static_cast<std::int32_t>(n));
      ++pending;
    };
    abuckets_[0].push_back(static_cast<std::int32_t>(src));
    pending = 1;
    bool goal_closed = false;
    while (pending > 0) {
      std::vector<std::int32_t>& bucket = abuckets_[static_cast<std::size_t>(slot)];
      while (!bucket.empty()) {  // LIFO: among equal f the cell reached last (deepest) first
        const std::int64_t c = bucket.back();
        bucket.pop_back();
        --pending;
        if (st[c] != 3) continue;  // closed already: a stale entry
        st[c] = 2;
        ++count;
        if (c == target) {
          goal_closed = true;  // finish this bucket: a cell in it may still reach the goal cheaper
          continue;
        }
        expand(c, true, push);
      }
      if (goal_closed) break;
      ++k;
      if (++slot == nb) slot = 0;
    }
    if (pending > 0)
      for (auto& b : abuckets_) b.clear();  // leave the queue empty for the next query
    return count;
  }

  GridPlan query(const Cell& start, const Cell& goal, const GridSearchOptions& opt,
                 bool use_astar) {
    opt.validate();
    const auto t0 = std::chrono::steady_clock::now();
    GridPlan r;
    r.goal_used = goal;
    auto finish = [&](PlanStatus s, std::string why) {
      r.status = s;
      r.summary = std::move(why);
      r.time_ms = msSince(t0);
      return r;
    };
    if (!info_.inBounds(start))
      return finish(PlanStatus::kInvalidStart, "start (" + std::to_string(start.x) + ", " +
                                                   std::to_string(start.y) +
                                                   ") is outside the grid");
    if (!info_.inBounds(goal))
      return finish(PlanStatus::kInvalidGoal, "goal (" + std::to_string(goal.x) + ", " +
                                                  std::to_string(goal.y) + ") is outside the grid");
    const std::int64_t ps = pad(start.x, start.y);
    bool cleared = false;
    if (!mask_[ps]) {
      if (!opt.clear_start)
        return finish(PlanStatus::kInvalidStart, "start cell is blocked (clear_start is off)");
      mask_[ps] = 1;
      cleared = true;
    }
    const std::int64_t pg = pad(goal.x, goal.y);
    const bool goal_free = mask_[pg] != 0;
    const double tol_cells = opt.goal_tolerance / info_.resolution;
    if (!goal_free && !(tol_cells > 0.0)) {
      if (cleared) mask_[ps] = 0;
      return finish(PlanStatus::kInvalidGoal, "goal cell is blocked (goal_tolerance is 0)");
    }
    // A search that misses the goal has covered the start's whole component with final costs,
    // so the nearest cell within the tolerance can be picked from its field. A* needs a goal
    // cell to aim at; with a blocked goal Dijkstra runs instead.
    bool reached = false;
    if (use_astar && goal_free) {
      r.expansions = runAStar(ps, pg, opt.connectivity, opt.weight);
    } else {
      use_astar = false;
      r.expansions = runDijkstra(ps, goal_free ? pg : -1, opt.connectivity);
    }
    reached = goal_free && val(pg) < kInf;
    std::int64_t end = reached ? pg : -1;
    if (!reached && tol_cells > 0.0) {
      // navfn's default_tolerance: the reachable cell nearest to the goal within the radius.
      const int rr = static_cast<int>(std::ceil(tol_cells));
      double best_d2 = kInf, best_cost = kInf;
      for (int dy = -rr; dy <= rr; ++dy)
        for (int dx = -rr; dx <= rr; ++dx) {
          const int x = goal.x + dx, y = goal.y + dy;
          const double d2 = static_cast<double>(dx) * dx + static_cast<double>(dy) * dy;
          if (!info_.inBounds(x, y) || d2 > tol_cells * tol_cells) continue;
          const std::int64_t p = pad(x, y);
          if (!(val(p) < kInf) || !mask_[p]) continue;
          if (d2 < best_d2 || (d2 == best_d2 && val(p) < best_cost)) {
            best_d2 = d2;
            best_cost = val(p);
            end = p;
          }
        }
    }
    if (end < 0) {
      if (cleared) mask_[ps] = 0;
      if (!goal_free)
        return finish(
            PlanStatus::kInvalidGoal,
            "goal cell is blocked and no reachable traversable cell lies within the tolerance");
      return finish(PlanStatus::kUnreachable, std::string("goal not connected to the start (") +
                                                  std::to_string(r.expansions) +
                                                  " cells searched)");
    }
    r.goal_used = unpad(end);
    // Dijkstra and A* alike: descent on the field from the end. A*'s values are costs of real
    // paths (exact on the closed cells, upper bounds on the open ones) and a cell's value never
    // rises, so the cell it was reached from still qualifies and the descent ends at the start,
    // on a path no dearer than val(end).
    r.cells = descend(r.goal_used, opt.connectivity);
    std::reverse(r.cells.begin(), r.cells.end());
    if (cleared) mask_[ps] = 0;
    r.cost = val(end);
    r.length = pathLength(r.cells);
    r.length_m = r.length * info_.resolution;
    r.status = PlanStatus::kFound;
    r.time_ms = msSince(t0);
    const std::string algo = !use_astar ? "Dijkstra"
                             : opt.weight > 1.0
                                 ? "weighted A* (W = " + std::to_string(opt.weight) + ")"
                                 : "A*";
    r.summary = algo + ": found, " + std::to_string(r.cells.size()) + " cells, length " +
                std::to_string(r.length_m) + " m, " + std::to_string(r.expansions) +
                " expansions, " + std::to_string(r.time_ms) + " ms" +
                (r.goal_used != goal ? " (goal moved within tolerance)" : "") +
                (cleared ? " (start cell cleared)" : "");
    return r;
  }

  GridInfo info_;
  int w_, h_, pw_;
  std::vector<std::uint8_t> mask_;
  std::vector<float> half_pen_;
  double max_weight_ = kSqrt2;
  std::vector<Real> dist_;
  std::vector<std::uint8_t> state_;
  detail::BucketQueue wqueue_;                       // weighted A*'s open list
  std::vector<std::vector<std::int32_t>> abuckets_;  // A*'s bucket queue on f
  double inv_pw_ = 0.0;                              // 1 / padded width (index -> row)
  std::vector<std::vector<std::int32_t>> buckets_;
  std::int64_t off_[8] = {0, 0, 0, 0, 0, 0, 0, 0};
};

using GridSearch = BasicGridSearch<double>;
using GridSearchF = BasicGridSearch<float>;

// --------------------------------------------------------------------------------------------
// General weighted graph (coarse grids, quadtree leaves, roadmaps).

/// A directed graph with non-negative edge weights; addEdge(a, b, w, true) adds both ways.
class WeightedGraph {
 public:
  struct Edge {
    int to;
    double weight;
  };
  explicit WeightedGraph(int nodes = 0) : adj_(static_cast<std::size_t>(nodes)) {}
  int addNode() {
    adj_.emplace_back();
    return static_cast<int>(adj_.size()) - 1;
  }
  void addEdge(int a, int b, double weight, bool both_ways = true) {
    if (a < 0 || b < 0 || a >= size() || b >= size())
      throw std::out_of_range("WeightedGraph::addEdge: node " + std::to_string(a) + " or " +
                              std::to_string(b) + " not in 0.." + std::to_string(size() - 1));
    if (!(weight >= 0.0) || !std::isfinite(weight))
      throw std::invalid_argument("WeightedGraph::addEdge: weight must be finite and >= 0 (got " +
                                  std::to_string(weight) + ")");
    adj_[static_cast<std::size_t>(a)].push_back({b, weight});
    if (both_ways) adj_[static_cast<std::size_t>(b)].push_back({a, weight});
  }
  int size() const { return static_cast<int>(adj_.size()); }
  const std::vector<Edge>& edges(int a) const { return adj_[static_cast<std::size_t>(a)]; }

 private:
  std::vector<std::vector<Edge>> adj_;
};

struct GraphPath {
  PlanStatus status = PlanStatus::kUnreachable;
  std::string summary;
  std::vector<int> nodes;   ///< source ... target
  double cost = 0.0;
  std::size_t expansions = 0;
  std::vector<double> dist;  ///< cost from the source to every node (infinity: not reached)
};

/// Dijkstra (binary heap) from `source`; stops when `target` is settled (target < 0: whole
/// graph).
inline GraphPath graphDijkstra(const WeightedGraph& g, int source, int target = -1) {
  GraphPath r;
  const double inf = std::numeric_limits<double>::infinity();
  if (source < 0 || source >= g.size()) {
    r.status = PlanStatus::kInvalidStart;
    r.summary = "source node " + std::to_string(source) + " not in the graph";
    return r;
  }
  if (target >= g.size()) {
    r.status = PlanStatus::kInvalidGoal;
    r.summary = "target node " + std::to_string(target) + " not in the graph";
    return r;
  }
  r.dist.assign(static_cast<std::size_t>(g.size()), inf);
  std::vector<int> parent(static_cast<std::size_t>(g.size()), -1);
  std::vector<std::uint8_t> done(static_cast<std::size_t>(g.size()), 0);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  r.dist[static_cast<std::size_t>(source)] = 0.0;
  open.push({0.0, source});
  while (!open.empty()) {
    const auto [d, u] = open.top();
    open.pop();
    if (done[static_cast<std::size_t>(u)]) continue;
    done[static_cast<std::size_t>(u)] = 1;
    ++r.expansions;
    if (u == target) break;
    for (const auto& e : g.edges(u)) {
      const double nd = d + e.weight;
      if (nd < r.dist[static_cast<std::size_t>(e.to)]) {
        r.dist[static_cast<std::size_t>(e.to)] = nd;
        parent[static_cast<std::size_t>(e.to)] = u;
        open.push({nd, e.to});
      }
    }
  }
  if (target < 0) {
    r.status = PlanStatus::kFound;
    r.summary = "settled " + std::to_string(r.expansions) + " nodes";
    return r;
  }
  if (!(r.dist[static_cast<std::size_t>(target)] < inf)) {
    r.status = PlanStatus::kUnreachable;
    r.summary = "target not connected to the source";
    return r;
  }
  for (int v = target; v >= 0; v = parent[static_cast<std::size_t>(v)]) r.nodes.push_back(v);
  std::reverse(r.nodes.begin(), r.nodes.end());
  r.cost = r.dist[static_cast<std::size_t>(target)];
  r.status = PlanStatus::kFound;
  r.summary = "found, " + std::to_string(r.nodes.size()) + " nodes, cost " + std::to_string(r.cost);
  return r;
}

}  // namespace planning
}  // namespace harmonic_nav
