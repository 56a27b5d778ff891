// Path extraction from a harmonic field: the follower the planner, the CLI and the local planner
// use, the discrete best-of-8-neighbours descent, and the valid-descent fraction.
//
// All functions take the field as log u (HarmonicSolver::logField(): goal 0, -inf on blocked or
// unreached cells) and work in continuous grid coordinates: cell (i, j) spans [i, i+1) x [j, j+1),
// its centre is (i + 0.5, j + 0.5).
//
// The follower (seed 000: "linear interpolation is used to approximate gradients when the
// position of the robot is in between grid points"): at a point p the four cell centres around
// it are rescaled by their largest value (u_k / u_max = exp(v_k - v_max), exact in double however
// small u is), interpolated bilinearly, and the gradient of that interpolant gives the direction
// of steepest ascent of u (= steepest descent of phi = -log u). A step of `step` cells is taken
// when it stays in free cells (no corner cutting) and strictly increases the interpolated
// log u; otherwise the step is halved down to `min_step`. When no step is accepted, or the path
// has not entered a new best cell for `stall_window` steps (oscillation), the follower reports a
// stall -- or, with `discrete_fallback` on (the default), walks best-neighbour descent until it
// is in a cell better than any visited so far and resumes. Each such episode strictly raises
// the best visited value, so the follower terminates whenever the field has the discrete descent
// certificate; the number of fallback steps is reported.
#pragma once

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numeric>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "harmonic_nav/core/geometry.hpp"
#include "harmonic_nav/core/grid.hpp"
#include "harmonic_nav/core/harmonic/field.hpp"

namespace harmonic_nav {
namespace harmonic {

struct DescentOptions {
  double step = 0.4;          ///< [cells] step length, in (0, 1]
  double min_step = 0.02;     ///< [cells] shortest trial step, in (0, step]
  int stall_window = 64;      ///< [steps] without entering a new best cell = oscillation (>= 4)
  long max_steps = 0;         ///< [steps] 0 = automatic (4 * cells / step)
  bool discrete_fallback = true;  ///< resolve stalls by best-neighbour steps (counted)
  /// Step direction: false (default, measured in docs/harmonic.md) the gradient of the bilinear
  /// interpolant of u; true the bilinear interpolation of central-difference gradients at the
  /// four surrounding cell centres (smoother: continuous across cell-centre lines).
  bool central_gradient = false;

  void validate() const {
    auto bad = [](const std::string& f, double v, const std::string& why) {
      std::ostringstream s;
      s << "DescentOptions." << f << " " << why << " (got " << v << ")";
      throw std::invalid_argument(s.str());
    };
    if (!(step > 0.0 && step <= 1.0)) bad("step", step, "must be in (0, 1] cells");
    if (!(min_step > 0.0 && min_step <= step)) bad("min_step", min_step, "must be in (0, step]");
    if (stall_window < 4) bad("stall_window", stall_window, "must be >= 4");
    if (max_steps < 0) bad("max_steps", static_cast<double>(max_steps), "must be >= 0");
  }
};

enum class DescentStatus {
  kReachedGoal,   ///< the path ends in the goal cell
  kStalled,       ///< no ascending step and no better neighbour (or fallback disabled)
  kOscillating,   ///< no new best cell within stall_window steps (fallback disabled)
  kStepLimit,     ///< max_steps taken
  kInvalidStart,  ///< the start is outside the grid or on a cell with u = 0
};
inline const char* toString(DescentStatus s) {
  switch (s) {
    case DescentStatus::kReachedGoal: return "reached_goal";
    case DescentStatus::kStalled: return "stalled";
    case DescentStatus::kOscillating: return "oscillating";
    case DescentStatus::kStepLimit: return "step_limit";
    case DescentStatus::kInvalidStart: return "invalid_start";
  }
  return "?";
}

using Point2 = harmonic_nav::Point2D;  ///< continuous grid coordinates [cells] (core/geometry.hpp)

struct DescentResult {
  DescentStatus status = DescentStatus::kInvalidStart;
  std::vector<Point2> points;  ///< start first; ends at the goal cell centre when reached
  long steps = 0;              ///< interpolated-gradient steps
  long fallback_steps = 0;     ///< best-neighbour steps taken by the fallback
  double length = 0.0;         ///< [cells]
  bool reached() const { return status == DescentStatus::kReachedGoal; }
  std::string summary() const {
    std::ostringstream s;
    s << toString(status) << ": " << steps << " gradient steps, " << fallback_steps
      << " fallback steps, length " << length << " cells";
    return s.str();
  }
};

namespace detail {

inline double logAt(const Grid<double>& lu, int x, int y) {
  return lu.inBounds(x, y) ? lu(x, y) : kNegInf;
}

// Interpolated log u at p and (optionally) the ascent gradient direction of u (unnormalised,
// scaled by 1/u_max).
inline double interpolate(const Grid<double>& lu, double px, double py, double* gx = nullptr,
                          double* gy = nullptr) {
  const double ax = px - 0.5, ay = py - 0.5;
  const double fx0 = std::floor(ax), fy0 = std::floor(ay);
  const int i0 = static_cast<int>(fx0), j0 = static_cast<int>(fy0);
  const double fx = ax - fx0, fy = ay - fy0;
  const double v00 = logAt(lu, i0, j0), v10 = logAt(lu, i0 + 1, j0), v01 = logAt(lu, i0, j0 + 1),
               v11 = logAt(lu, i0 + 1, j0 + 1);
  const double m = std::max(std::max(v00, v10), std::max(v01, v11));
  if (m == kNegInf) {
    if (gx) *gx = 0.0;
    if (gy) *gy = 0.0;
    return kNegInf;
  }
  const double e00 = std::exp(v00 - m), e10 = std::exp(v10 - m), e01 = std::exp(v01 - m),
               e11 = std::exp(v11 - m);
  const double U =
      (1 - fx) * (1 - fy) * e00 + fx * (1 - fy) * e10 + (1 - fx) * fy * e01 + fx * fy * e11;
  if (gx) *gx = (1 - fy) * (e10 - e00) + fy * (e11 - e01);
  if (gy) *gy = (1 - fx) * (e01 - e00) + fx * (e11 - e10);
  return U > 0.0 ? m + std::log(U) : kNegInf;
}

// Bilinear interpolation of central-difference gradients of u at the four cell centres around p,
// all scaled by the largest u of the 4 x 4 patch (direction only).
inline void centralGradient(const Grid<double>& lu, double px, double py, double& gx, double& gy) {
  const double ax = px - 0.5, ay = py - 0.5;
  const double fx0 = std::floor(ax), fy0 = std::floor(ay);
  const int i0 = static_cast<int>(fx0), j0 = static_cast<int>(fy0);
  const double fx = ax - fx0, fy = ay - fy0;
  double e[4][4];
  double m = kNegInf;
  for (int b = 0; b < 4; ++b)
    for (int a = 0; a < 4; ++a) m = std::max(m, logAt(lu, i0 - 1 + a, j0 - 1 + b));
  for (int b = 0; b < 4; ++b)
    for (int a = 0; a < 4; ++a) {
      const double v = logAt(lu, i0 - 1 + a, j0 - 1 + b);
      e[b][a] = (m == kNegInf || v == kNegInf) ? 0.0 : std::exp(v - m);
    }
  gx = gy = 0.0;
  double wsum = 0.0;
  for (int b = 1; b <= 2; ++b)
    for (int a = 1; a <= 2; ++a) {
      if (e[b][a] == 0.0) continue;  // a blocked corner carries no gradient
      const double w = (a == 1 ? 1 - fx : fx) * (b == 1 ? 1 - fy : fy);
      gx += w * 0.5 * (e[b][a + 1] - e[b][a - 1]);
      gy += w * 0.5 * (e[b + 1][a] - e[b - 1][a]);
      wsum += w;
    }
  if (wsum > 0.0) {
    gx /= wsum;
    gy /= wsum;
  }
}

inline bool freeCell(const Grid<double>& lu, int x, int y) { return logAt(lu, x, y) > kNegInf; }

inline bool allowedMove(const Grid<double>& lu, int x, int y, int nx, int ny) {
  if (!freeCell(lu, nx, ny)) return false;
  const int dx = nx - x, dy = ny - y;
  if (dx < -1 || dx > 1 || dy < -1 || dy > 1) return false;
  if (dx != 0 && dy != 0) return freeCell(lu, x + dx, y) && freeCell(lu, x, y + dy);
  return true;
}

// Best allowed 8-neighbour with strictly larger log u; false when none.
inline bool bestNeighbour(const Grid<double>& lu, int x, int y, int& bx, int& by) {
  const double here = logAt(lu, x, y);
  double best = here;
  bool found = false;
  for (int k = 0; k < 8; ++k) {
    const int nx = x + kNeighbourDx[k], ny = y + kNeighbourDy[k];
    if (!allowedMove(lu, x, y, nx, ny)) continue;
    const double v = lu(nx, ny);
    if (v > best) {
      best = v;
      bx = nx;
      by = ny;
      found = true;
    }
  }
  return found;
}

}  // namespace detail

/// Follows the interpolated gradient from `start` (continuous grid coordinates) to `goal`.
inline DescentResult followGradient(const Grid<double>& log_u, Cell goal, Point2 start,
                                    const DescentOptions& options = {}) {
  options.validate();
  DescentResult r;
  r.points.push_back(start);
  auto cellOf = [](const Point2& p) {
    return Cell{static_cast<int>(std::floor(p.x)), static_cast<int>(std::floor(p.y))};
  };
  Cell c = cellOf(start);
  if (!std::isfinite(start.x) || !std::isfinite(start.y) || !log_u.inBounds(c) ||
      !(log_u[c] > kNegInf)) {
    r.status = DescentStatus::kInvalidStart;
    return r;
  }
  const long max_steps =
      options.max_steps > 0
          ? options.max_steps
          : static_cast<long>(4.0 * static_cast<double>(log_u.size()) / options.step) + 100;
  Point2 p = start;
  double best_cell = log_u[c];
  long since_best = 0;
  auto addPoint = [&](const Point2& q) {
    r.length += std::hypot(q.x - p.x, q.y - p.y);
    p = q;
    r.points.push_back(q);
  };
  double here = kNegInf, gx = 0.0, gy = 0.0;  // interpolated log u and gradient at p
  bool have_here = false;
  // best-neighbour walk from the current cell until a cell better than every visited one
  auto fallback = [&]() -> bool {
    have_here = false;
    if (!options.discrete_fallback) return false;
    Cell cc = cellOf(p);
    for (;;) {
      int bx = 0, by = 0;
      if (!detail::bestNeighbour(log_u, cc.x, cc.y, bx, by)) return false;
      cc = Cell{bx, by};
      ++r.fallback_steps;
      addPoint(Point2{bx + 0.5, by + 0.5});
      if (cc == goal || log_u[cc] > best_cell) {
        best_cell = std::max(best_cell, log_u[cc]);
        since_best = 0;
        return true;
      }
    }
  };
  while (r.steps + r.fallback_steps < max_steps) {
    c = cellOf(p);
    if (c == goal) {
      if (p.x != goal.x + 0.5 || p.y != goal.y + 0.5) addPoint(Point2{goal.x + 0.5, goal.y + 0.5});
      r.status = DescentStatus::kReachedGoal;
      return r;
    }
    if (since_best > options.stall_window) {
      if (!fallback()) {
        r.status =
            options.discrete_fallback ? DescentStatus::kStalled : DescentStatus::kOscillating;
        return r;
      }
      continue;
    }
    // value and gradient at p: reused from the accepted trial point of the last step
    if (!have_here) here = detail::interpolate(log_u, p.x, p.y, &gx, &gy);
    have_here = false;
    if (options.central_gradient) detail::centralGradient(log_u, p.x, p.y, gx, gy);
    const double gn = std::hypot(gx, gy);
    bool moved = false;
    if (gn > 0.0 && std::isfinite(gn)) {
      for (double h = options.step; h >= options.min_step; h *= 0.5) {
        const Point2 q{p.x + h * gx / gn, p.y + h * gy / gn};
        const Cell qc = cellOf(q);
        if (!(qc == c) && !detail::allowedMove(log_u, c.x, c.y, qc.x, qc.y)) continue;
        double qgx = 0.0, qgy = 0.0;
        const double there = detail::interpolate(log_u, q.x, q.y, &qgx, &qgy);
        if (there > here) {
          addPoint(q);
          ++r.steps;
          moved = true;
          here = there;
          gx = qgx;
          gy = qgy;
          have_here = true;
          break;
        }
      }
    }
    if (!moved) {
      if (!fallback()) {
        r.status = DescentStatus::kStalled;
        return r;
      }
      continue;
    }
    const Cell nc = cellOf(p);
    if (log_u[nc] > best_cell) {
      best_cell = log_u[nc];
      since_best = 0;
    } else {
      ++since_best;
    }
  }
  r.status = DescentStatus::kStepLimit;
  return r;
}

/// Best-of-8-neighbours descent (no corner cutting) from a cell; strictly increasing log u.
inline DescentResult descendDiscrete(const Grid<double>& log_u, Cell goal, Cell start) {
  DescentResult r;
  r.points.push_back(Point2{start.x + 0.5, start.y + 0.5});
  if (!log_u.inBounds(start) || !(log_u[start] > kNegInf)) {
    r.status = DescentStatus::kInvalidStart;
    return r;
  }
  Cell c = start;
  while (!(c == goal)) {
    int bx = 0, by = 0;
    if (!detail::bestNeighbour(log_u, c.x, c.y, bx, by)) {
      r.status = DescentStatus::kStalled;
      return r;
    }
    r.length += std::hypot(bx - c.x, by - c.y);
    c = Cell{bx, by};
    ++r.steps;
    r.points.push_back(Point2{c.x + 0.5, c.y + 0.5});
  }
  r.status = DescentStatus::kReachedGoal;
  return r;
}

/// The free cells (cls 0) 4-connected to the goal: the cells a valid field must lead home.
inline std::vector<Cell> goalConnectedCells(const Grid<std::uint8_t>& cls, Cell goal) {
  std::vector<Cell> out;
  if (!cls.inBounds(goal) || cls[goal] != 0) return out;
  std::vector<std::uint8_t> seen(cls.size(), 0);
  std::vector<Cell> stack{goal};
  seen[cls.index(goal)] = 1;
  while (!stack.empty()) {
    const Cell c = stack.back();
    stack.pop_back();
    out.push_back(c);
    for (int k = 0; k < 4; ++k) {
      const Cell n{c.x + kNeighbourDx[k], c.y + kNeighbourDy[k]};
      if (!cls.inBounds(n) || cls[n] != 0 || seen[cls.index(n)]) continue;
      seen[cls.index(n)] = 1;
      stack.push_back(n);
    }
  }
  std::sort(out.begin(), out.end(), [](const Cell& a, const Cell& b) {
    return a.y != b.y ? a.y < b.y : a.x < b.x;
  });
  return out;
}

struct ValidDescentOptions {
  long samples = 0;        ///< start cells to test; 0 = all goal-connected cells
  std::uint32_t seed = 1;  ///< for the sample
  int threads = 1;         ///< follower runs in parallel (1 .. 64)
  DescentOptions descent;  ///< the follower's options
  void validate() const {
    if (samples < 0)
      throw std::invalid_argument("ValidDescentOptions.samples must be >= 0 (got " +
                                  std::to_string(samples) + ")");
    if (threads < 1 || threads > 64)
      throw std::invalid_argument("ValidDescentOptions.threads must be in 1 .. 64 (got " +
                                  std::to_string(threads) + ")");
    descent.validate();
  }
};

struct ValidDescentResult {
  std::size_t connected = 0;      ///< goal-connected free cells (goal included)
  std::size_t cells_tested = 0;   ///< start cells tested (the goal excluded)
  std::size_t reached = 0;        ///< the follower reached the goal
  std::size_t discrete_reached = 0;  ///< best-neighbour descent reached the goal
  std::size_t paths_with_fallback = 0;  ///< reached, but used fallback steps
  long fallback_steps = 0;        ///< over all tested paths
  long gradient_steps = 0;        ///< over all tested paths
  double time_ms = 0.0;
  std::vector<Cell> failures;     ///< the first few start cells the follower failed from
  double fraction() const { return cells_tested ? double(reached) / double(cells_tested) : 1.0; }
  double discreteFraction() const {
    return cells_tested ? double(discrete_reached) / double(cells_tested) : 1.0;
  }
  /// Reached by the pure interpolated gradient, no fallback step.
  double pureFraction() const {
    return cells_tested ? double(reached - paths_with_fallback) / double(cells_tested) : 1.0;
  }
  std::string summary() const {
    std::ostringstream s;
    s << "valid descent " << fraction() << " (pure gradient " << pureFraction() << ", discrete "
      << discreteFraction() << ") over " << cells_tested << " of " << connected
      << " connected cells, " << fallback_steps << " fallback steps, " << time_ms << " ms";
    return s.str();
  }
};

/// The valid-descent fraction: the share of goal-connected free cells (cls 0, 4-connected to the
/// goal) from whose centre the follower reaches the goal, and beside it the discrete fraction.
inline ValidDescentResult validDescent(const Grid<double>& log_u, const Grid<std::uint8_t>& cls,
                                       Cell goal, const ValidDescentOptions& options = {}) {
  options.validate();
  const auto t0 = std::chrono::steady_clock::now();
  ValidDescentResult r;
  std::vector<Cell> cells = goalConnectedCells(cls, goal);
  r.connected = cells.size();
  cells.erase(std::remove(cells.begin(), cells.end(), goal), cells.end());
  if (options.samples > 0 && static_cast<std::size_t>(options.samples) < cells.size()) {
    std::mt19937 rng(options.seed);
    std::shuffle(cells.begin(), cells.end(), rng);
    cells.resize(static_cast<std::size_t>(options.samples));
  }
  r.cells_tested = cells.size();
  // discrete: valid iff the best-neighbour chain reaches the goal; memoised in descending order
  {
    std::vector<std::int8_t> ok(log_u.size(), -1);
    if (log_u.inBounds(goal)) ok[log_u.index(goal)] = 1;
    std::vector<std::size_t> chain;
    for (const Cell& s : cells) {
      chain.clear();
      Cell c = s;
      std::int8_t verdict = 0;
      for (;;) {
        const std::size_t i = log_u.index(c);
        if (ok[i] >= 0) {
          verdict = ok[i];
          break;
        }
        chain.push_back(i);
        int bx = 0, by = 0;
        if (!(log_u[i] > kNegInf) || !detail::bestNeighbour(log_u, c.x, c.y, bx, by)) {
          verdict = 0;
          break;
        }
        c = Cell{bx, by};
      }
      for (std::size_t i : chain) ok[i] = verdict;
      if (verdict == 1) ++r.discrete_reached;
    }
  }
  // the follower
  struct Part {
    std::size_t reached = 0, with_fallback = 0;
    long fallback = 0, steps = 0;
    std::vector<Cell> failures;
  };
  auto work = [&](std::size_t begin, std::size_t end, Part& part) {
    for (std::size_t k = begin; k < end; ++k) {
      const Cell s = cells[k];
      const DescentResult d =
          followGradient(log_u, goal, Point2{s.x + 0.5, s.y + 0.5}, options.descent);
      part.fallback += d.fallback_steps;
      part.steps += d.steps;
      if (d.reached()) {
        ++part.reached;
        if (d.fallback_steps > 0) ++part.with_fallback;
      } else if (part.failures.size() < 16) {
        part.failures.push_back(s);
      }
    }
  };
  const int nt = cells.size() > 256 ? options.threads : 1;
  std::vector<Part> parts(static_cast<std::size_t>(nt));
  std::vector<std::thread> pool;
  for (int t = 1; t < nt; ++t)
    pool.emplace_back([&, t] {
      work(cells.size() * t / nt, cells.size() * (t + 1) / nt, parts[static_cast<std::size_t>(t)]);
    });
  work(0, cells.size() / nt, parts[0]);
  for (auto& th : pool) th.join();
  Part a;
  for (const Part& p : parts) {
    a.reached += p.reached;
    a.with_fallback += p.with_fallback;
    a.fallback += p.fallback;
    a.steps += p.steps;
    a.failures.insert(a.failures.end(), p.failures.begin(), p.failures.end());
  }
  r.reached = a.reached;
  r.paths_with_fallback = a.with_fallback;
  r.fallback_steps = a.fallback;
  r.gradient_steps = a.steps;
  r.failures = a.failures;
  r.time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

/// Path metrics in metres: length, clearance (minimum and mean over the path's points, from a
/// clearance grid in metres such as CSpace::clearance, bilinear-free: the value of the point's
/// cell), total turning [rad].
struct PathMetrics {
  double length_m = 0.0;
  double min_clearance_m = std::numeric_limits<double>::infinity();
  double mean_clearance_m = 0.0;
  double total_turning_rad = 0.0;
};
inline PathMetrics pathMetrics(const std::vector<Point2>& pts, double resolution,
                               const Grid<float>* clearance_m = nullptr) {
  PathMetrics m;
  double sum_c = 0.0;
  std::size_t nc = 0;
  double prev_heading = 0.0;
  bool have_heading = false;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (clearance_m) {
      const int cx = static_cast<int>(std::floor(pts[i].x)),
                cy = static_cast<int>(std::floor(pts[i].y));
      if (clearance_m->inBounds(cx, cy)) {
        const double c = (*clearance_m)(cx, cy);
        m.min_clearance_m = std::min(m.min_clearance_m, c);
        sum_c += c;
        ++nc;
      }
    }
    if (i == 0) continue;
    const double dx = pts[i].x - pts[i - 1].x, dy = pts[i].y - pts[i - 1].y;
    const double len = std::hypot(dx, dy);
    m.length_m += len * resolution;
    if (len > 1e-12) {
      const double h = std::atan2(dy, dx);
      if (have_heading) {
        double d = h - prev_heading;
        while (d > 3.14159265358979323846) d -= 2 * 3.14159265358979323846;
        while (d < -3.14159265358979323846) d += 2 * 3.14159265358979323846;
        m.total_turning_rad += std::abs(d);
      }
      prev_heading = h;
      have_heading = true;
    }
  }
  if (nc) m.mean_clearance_m = sum_c / static_cast<double>(nc);
  if (!clearance_m) m.min_clearance_m = 0.0;
  return m;
}

}  // namespace harmonic
}  // namespace harmonic_nav
