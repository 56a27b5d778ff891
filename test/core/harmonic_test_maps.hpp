// What the harmonic tests share: the shared ROS maps as C-space class grids (0.2 m robot), the
// MovingAI maps as blocked masks, the analytic corridor, seeded random maps; the residual-stopped
// options of each oracle, the distance between two log fields, and the warm-start map change.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "harmonic_nav/core/cspace.hpp"
#include "harmonic_nav/core/grid.hpp"
#include "harmonic_nav/core/harmonic/solver.hpp"
#include "harmonic_nav/core/map_io.hpp"
#include "harmonic_nav/core/movingai.hpp"

namespace harmonic_nav_test {

/// maps/<yaml> (relative to the source tree) grown by a 0.2 m robot: CSpace::cls (0 free).
inline harmonic_nav::Grid<std::uint8_t> rosCSpace(const std::string& yaml) {
  const harmonic_nav::LoadedMap lm =
      harmonic_nav::loadMap(std::string(HARMONIC_NAV_SOURCE_DIR) + "/maps/" + yaml);
  harmonic_nav::CSpaceOptions o;
  o.robot_radius = 0.2;
  return harmonic_nav::buildCSpace(lm.grid, o).cls;
}

/// test/data/movingai/<name> as a mask: 1 blocked, 0 passable.
inline harmonic_nav::Grid<std::uint8_t> movingAi(const std::string& name) {
  const harmonic_nav::MovingAiMap m =
      harmonic_nav::loadMovingAiMap(std::string(HARMONIC_NAV_TEST_DATA) + "/movingai/" + name);
  harmonic_nav::Grid<std::uint8_t> cls(m.grid.info(), 0);
  for (std::size_t i = 0; i < cls.size(); ++i) cls[i] = m.grid[i] != 0 ? 1 : 0;
  return cls;
}

/// A 1-cell-wide corridor of n free cells in row 1 of an (n + 2) x 3 grid (1 blocked).
inline harmonic_nav::Grid<std::uint8_t> corridor(int n) {
  harmonic_nav::Grid<std::uint8_t> g(n + 2, 3, 1.0, 1);
  for (int x = 1; x <= n; ++x) g(x, 1) = 0;
  return g;
}

/// log sinh(z) for z > 0, stable for large z (the corridor's exact solution).
inline double logSinh(double z) { return z + std::log1p(-std::exp(-2.0 * z)) - std::log(2.0); }

/// w x h cells, each blocked with probability `density`, seeded.
inline harmonic_nav::Grid<std::uint8_t> randomMap(int w, int h, double density,
                                                  std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::bernoulli_distribution blocked(density);
  harmonic_nav::Grid<std::uint8_t> g(w, h, 1.0, 0);
  for (auto& c : g) c = blocked(rng) ? 1 : 0;
  return g;
}

/// Options that stop `method` in `representation` by the residual rule at `tol`.
inline harmonic_nav::harmonic::SolverOptions residualOptions(
    harmonic_nav::harmonic::Method method, harmonic_nav::harmonic::Representation representation,
    double tol) {
  harmonic_nav::harmonic::SolverOptions o;
  o.method = method;
  o.representation = representation;
  o.stop_rule = harmonic_nav::harmonic::StopRule::kResidual;
  o.residual_tolerance = tol;
  o.max_iterations = 200000;
  return o;
}

/// Largest |log u_a - log u_b| over cells finite in both; a cell finite in one only gives inf.
inline double maxLogDiff(const harmonic_nav::Grid<double>& a, const harmonic_nav::Grid<double>& b) {
  double m = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] == harmonic_nav::harmonic::kNegInf && b[i] == harmonic_nav::harmonic::kNegInf)
      continue;
    if (a[i] == harmonic_nav::harmonic::kNegInf || b[i] == harmonic_nav::harmonic::kNegInf)
      return std::numeric_limits<double>::infinity();
    m = std::max(m, std::abs(a[i] - b[i]));
  }
  return m;
}

/// The warm-start tests' map change on `g` (the map `s` solved): the first free cell of row 10
/// connected to the goal (x in [10, 80)) blocked and, with `clear`, the first blocked cell of
/// row 70 after it cleared. Returns the changes and writes the changed map to `changed`.
inline std::vector<harmonic_nav::harmonic::CellChange> blockAndClear(
    const harmonic_nav::Grid<std::uint8_t>& g, const harmonic_nav::harmonic::HarmonicSolver& s,
    bool clear, harmonic_nav::Grid<std::uint8_t>& changed) {
  using harmonic_nav::Cell;
  std::vector<harmonic_nav::harmonic::CellChange> ch;
  const std::size_t want = clear ? 2 : 1;
  for (int x = 10; x < 80 && ch.size() < want; ++x) {
    if (ch.empty() && !g(x, 10) && s.connected(Cell{x, 10})) ch.push_back({Cell{x, 10}, true});
    else if (ch.size() == 1 && g(x, 70)) ch.push_back({Cell{x, 70}, false});
  }
  changed = g;
  for (const auto& c : ch) changed[c.cell] = c.blocked ? 1 : 0;
  return ch;
}

/// The annulus r1 = R / 4 < r < r2 = R on an (2R + 5)^2 grid: the inner disc blocked, the cells
/// at r >= r2 the goal region (`ring`, u = 1), u = 0 on the inner disc; exact solution
/// u = log(r / r1) / log(r2 / r1).
struct Annulus {
  int n = 0;
  double c = 0.0, r1 = 0.0, r2 = 0.0;
  harmonic_nav::Grid<std::uint8_t> grid;
  std::vector<harmonic_nav::Cell> ring;
  explicit Annulus(int R) : n(2 * R + 5), c((n - 1) / 2.0), r1(0.25 * R), r2(R), grid(n, n, 1.0, 0) {
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const double r = std::hypot(x - c, y - c);
        if (r <= r1) grid(x, y) = 1;
        else if (r >= r2) ring.push_back(harmonic_nav::Cell{x, y});
      }
  }
  /// Largest |u - exact| of the log field `lu` more than 1.5 cells from both staircase
  /// boundaries (their O(h) error).
  double maxError(const harmonic_nav::Grid<double>& lu) const {
    double err = 0.0;
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const double r = std::hypot(x - c, y - c);
        if (r <= r1 + 1.5 || r >= r2 - 1.5) continue;
        err = std::max(err, std::abs(std::exp(lu(x, y)) - std::log(r / r1) / std::log(r2 / r1)));
      }
    return err;
  }
};

/// An office-like map: 128 x 96, three rooms per row with doors, some furniture (1 blocked).
inline harmonic_nav::Grid<std::uint8_t> office() {
  harmonic_nav::Grid<std::uint8_t> g(128, 96, 1.0, 0);
  for (int y = 0; y < 96; ++y) g(42, y) = g(43, y) = g(86, y) = g(87, y) = 1;
  for (int x = 0; x < 128; ++x) g(x, 48) = g(x, 49) = 1;
  for (int y = 20; y < 26; ++y) g(42, y) = g(43, y) = g(86, y) = g(87, y) = 0;  // doors
  for (int y = 70; y < 76; ++y) g(42, y) = g(43, y) = g(86, y) = g(87, y) = 0;
  for (int x = 10; x < 16; ++x) g(x, 48) = g(x, 49) = 0;
  for (int x = 100; x < 106; ++x) g(x, 48) = g(x, 49) = 0;
  for (int y = 60; y < 66; ++y)  // furniture
    for (int x = 55; x < 70; ++x) g(x, y) = 1;
  for (int y = 10; y < 18; ++y)
    for (int x = 100; x < 108; ++x) g(x, y) = 1;
  return g;
}

}  // namespace harmonic_nav_test
