// Statistics of an any-angle path (points in grid cells, not cell centres) for the CLI's JSON:
// the path in the map frame, and the clearance of the C-space along it, sampled every quarter
// cell (the cells the path crosses, not only its turning points; samples on grid lines skipped).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "cli.hpp"

namespace harmonic_nav {
namespace cli {

/// Fills r.path from grid points (xs[i], ys[i]) [cells] and adds clearance_min_m /
/// clearance_mean_m (over the samples) to the JSON.
inline void addPolylinePath(PlanContext& ctx, const std::vector<double>& xs,
                            const std::vector<double>& ys, PlanResult& r) {
  const GridInfo& gi = ctx.map.info();
  for (std::size_t i = 0; i < xs.size(); ++i) {
    Pose2D p;
    gi.gridToWorld(xs[i], ys[i], p.x, p.y);
    r.path.push_back(p);
  }
  double cmin = std::numeric_limits<double>::infinity(), csum = 0.0;
  std::size_t n = 0;
  auto sample = [&](double x, double y) {
    // A sample exactly on a grid line (a path through cell centres crosses corners) would be
    // charged to whichever cell floor() picks, possibly a blocked one the path only touches.
    if (x == std::floor(x) || y == std::floor(y)) return;
    const Cell c{static_cast<int>(std::floor(x)), static_cast<int>(std::floor(y))};
    if (!gi.inBounds(c)) return;
    const double d = ctx.cspace.clearance[c];
    cmin = std::min(cmin, d);
    csum += d;
    ++n;
  };
  for (std::size_t i = 0; i + 1 < xs.size(); ++i) {
    const double len = std::hypot(xs[i + 1] - xs[i], ys[i + 1] - ys[i]);
    const int k = std::max(1, static_cast<int>(std::ceil(len * 4.0)));
    for (int j = 0; j < k; ++j) {
      const double t = static_cast<double>(j) / k;
      sample(xs[i] + t * (xs[i + 1] - xs[i]), ys[i] + t * (ys[i + 1] - ys[i]));
    }
  }
  if (!xs.empty()) sample(xs.back(), ys.back());
  if (n) {
    ctx.json["clearance_min_m"] = cmin;
    ctx.json["clearance_mean_m"] = csum / static_cast<double>(n);
  }
}

}  // namespace cli
}  // namespace harmonic_nav
