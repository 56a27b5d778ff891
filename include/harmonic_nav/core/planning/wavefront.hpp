// Wavefront numbering on a fixed cell decomposition (seed 001, "Fixed Cell Decomposition"):
// the goal cell gets 0, its traversable neighbours 1, theirs 2, ... (a breadth-first search),
// and the robot moves from the start to any neighbour whose number is one less until it reaches
// 0. With 4-connectivity the number is the 4-connected path length; with 8-connectivity the
// number of moves (diagonals count 1, no corner cutting), so the path has the fewest moves,
// not the shortest octile length.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "harmonic_nav/core/planning/common.hpp"

namespace harmonic_nav {
namespace planning {

struct WavefrontOptions {
  Connectivity connectivity = Connectivity::kEight;
  void validate() const {
    if (connectivity != Connectivity::kFour && connectivity != Connectivity::kEight)
      throw std::invalid_argument("WavefrontOptions.connectivity must be 4 or 8");
  }
};

namespace wavefront {
constexpr std::int32_t kUnreached = -1;  ///< blocked, or not connected to the goal
}

struct Wavefront {
  Grid<std::int32_t> number;  ///< moves to the goal; wavefront::kUnreached elsewhere
  Connectivity connectivity = Connectivity::kEight;
  std::size_t numbered = 0;   ///< cells that got a number
  double time_ms = 0.0;
};

inline Wavefront computeWavefront(const Grid<std::uint8_t>& mask, const Cell& goal,
                                  const WavefrontOptions& opt = {}) {
  opt.validate();
  const auto t0 = std::chrono::steady_clock::now();
  Wavefront wf;
  wf.connectivity = opt.connectivity;
  wf.number = Grid<std::int32_t>(mask.info(), wavefront::kUnreached);
  if (!mask.inBounds(goal) || !mask[goal]) {
    wf.time_ms = msSince(t0);
    return wf;
  }
  std::vector<Cell> frontier{goal}, next;
  wf.number[goal] = 0;
  wf.numbered = 1;
  const int nk = opt.connectivity == Connectivity::kFour ? 4 : 8;
  for (std::int32_t k = 1; !frontier.empty(); ++k) {
    next.clear();
    for (const Cell& c : frontier)
      for (int j = 0; j < nk; ++j) {
        const Cell n{c.x + kNeighbourDx[j], c.y + kNeighbourDy[j]};
        if (!mask.inBounds(n) || wf.number[n] != wavefront::kUnreached) continue;
        if (!moveAllowed(mask, c, n, opt.connectivity)) continue;
        wf.number[n] = k;
        ++wf.numbered;
        next.push_back(n);
      }
    frontier.swap(next);
  }
  wf.time_ms = msSince(t0);
  return wf;
}

/// The path down the numbers from `start` (orthogonal moves preferred on ties).
inline GridPlan descendWavefront(const Wavefront& wf, const Grid<std::uint8_t>& mask,
                                 const Cell& start) {
  const auto t0 = std::chrono::steady_clock::now();
  GridPlan r;
  r.expansions = wf.numbered;
  if (!mask.inBounds(start) || !mask[start]) {
    r.status = PlanStatus::kInvalidStart;
    r.summary = "wavefront: start cell is outside the grid or blocked";
    return r;
  }
  if (wf.numbered == 0) {
    r.status = PlanStatus::kInvalidGoal;
    r.summary = "wavefront: goal cell is outside the grid or blocked";
    return r;
  }
  if (wf.number[start] == wavefront::kUnreached) {
    r.status = PlanStatus::kUnreachable;
    r.summary = "wavefront: the start has no number (not connected to the goal)";
    r.time_ms = wf.time_ms + msSince(t0);
    return r;
  }
  const int nk = wf.connectivity == Connectivity::kFour ? 4 : 8;
  Cell c = start;
  r.cells.push_back(c);
  while (wf.number[c] > 0) {
    bool moved = false;
    for (int j = 0; j < nk && !moved; ++j) {
      const Cell n{c.x + kNeighbourDx[j], c.y + kNeighbourDy[j]};
      if (mask.inBounds(n) && wf.number[n] == wf.number[c] - 1 &&
          moveAllowed(mask, c, n, wf.connectivity)) {
        c = n;
        moved = true;
      }
    }
    if (!moved) {  // cannot happen on a complete numbering
      r.cells.clear();
      r.status = PlanStatus::kUnreachable;
      r.summary = "wavefront: no neighbour one step lower";
      return r;
    }
    r.cells.push_back(c);
  }
  r.goal_used = c;
  r.status = PlanStatus::kFound;
  r.cost = wf.number[start];
  r.length = pathLength(r.cells);
  r.length_m = r.length * mask.resolution();
  r.time_ms = wf.time_ms + msSince(t0);
  r.summary = std::string("wavefront (") + toString(wf.connectivity) + "-connected): found, " +
              std::to_string(r.cells.size() - 1) + " moves, length " + std::to_string(r.length_m) +
              " m";
  return r;
}

inline GridPlan planWavefront(const Grid<std::uint8_t>& mask, const Cell& start, const Cell& goal,
                              const WavefrontOptions& opt = {}) {
  if (!mask.inBounds(goal) || !mask[goal]) {
    GridPlan r;
    r.status = PlanStatus::kInvalidGoal;
    r.summary = "wavefront: goal cell is outside the grid or blocked";
    return r;
  }
  return descendWavefront(computeWavefront(mask, goal, opt), mask, start);
}

}  // namespace planning
}  // namespace harmonic_nav
