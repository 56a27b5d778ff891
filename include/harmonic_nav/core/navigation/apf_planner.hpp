// Classical APF planning on a grid map (seed 001): the attractive well of fields/apf.hpp,
// Khatib's repulsion on the distance to the C-space's grown obstacles, steered by
// steering/escapes.hpp's navigate() (local-minimum detector; vortex, random-walk, backtrack
// escapes). Used by harmonic_nav_plan --planner apf and harmonic_nav_apf_rates.
//
// A map's obstacles are not convex parts, so the repulsion is not one KhatibRepulsion per part
// (apf.hpp) but the same formula on the distance rho to the nearest grown obstacle, taken from
// the C-space EDT (rho = clearance - grow radius), sampled at the cell centres and read through
// fields::GridField (bilinear value, interpolated differences):
//
//   U_rep = 1/2 zeta (1/rho - 1/rho0)^2 for rho <= rho0, 0 beyond
//   (GNRON: times (|q - goal| / gnron_length)^n)
//
// continued linearly in rho below min_distance (and inside grown obstacles), as apf.hpp does.
// The well is analytic. Header-only.
#pragma once

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "harmonic_nav/core/cspace.hpp"
#include "harmonic_nav/core/fields/apf.hpp"
#include "harmonic_nav/core/fields/grid_field.hpp"
#include "harmonic_nav/core/grid.hpp"
#include "harmonic_nav/core/steering/escapes.hpp"

namespace harmonic_nav {
namespace navigation {

struct ApfPlanOptions {
  fields::WellKind well = fields::WellKind::kCombined;
  double gain = 1.0;             ///< K of the well
  double switch_distance = 1.0;  ///< d* of the combined well [m]
  double zeta = 0.02;            ///< Khatib gain
  double rho0 = 0.5;             ///< influence distance [m]
  double min_distance = 0.02;    ///< [m] linear continuation below it
  bool gnron = false;            ///< repulsion times |q - goal|^n (seed 001, Eq. 3.11)
  double n = 2.0;
  double gnron_length = 1.0;       ///< [m] the GNRON factor is (|q - goal| / gnron_length)^n
  steering::EscapeOptions escape;  ///< escape kind, rollout (law, step, tolerance, steps), detector
  /// rollout.step / goal_tolerance <= 0 mean half a cell / two cells of the map.
  ApfPlanOptions() {
    escape.rollout.law = steering::Law::kSteepestDescent;
    escape.rollout.step = 0.0;
    escape.rollout.goal_tolerance = 0.0;
  }
  /// Throws std::invalid_argument naming the field (rollout step and tolerance resolved first).
  void validate(double resolution) const {
    auto bad = [](const std::string& f, double v, const std::string& why) {
      std::ostringstream s;
      s << "ApfPlanOptions." << f << " " << why << " (got " << v << ")";
      throw std::invalid_argument(s.str());
    };
    if (!(gain > 0.0) || !std::isfinite(gain)) bad("gain", gain, "must be a finite number > 0");
    if (!(switch_distance > 0.0) || !std::isfinite(switch_distance))
      bad("switch_distance", switch_distance, "must be a finite distance > 0 [m]");
    if (!(zeta > 0.0) || !std::isfinite(zeta)) bad("zeta", zeta, "must be a finite number > 0");
    if (!(rho0 > 0.0) || !std::isfinite(rho0))
      bad("rho0", rho0, "must be a finite distance > 0 [m]");
    if (!(min_distance > 0.0) || !(min_distance < rho0))
      bad("min_distance", min_distance, "must be in (0, rho0) [m]");
    if (gnron && (!(n > 0.0) || !std::isfinite(n))) bad("n", n, "must be a finite number > 0");
    if (!(gnron_length > 0.0) || !std::isfinite(gnron_length))
      bad("gnron_length", gnron_length, "must be a finite distance > 0 [m]");
    resolved(resolution).escape.validate();
  }
  /// A copy with the step (half a cell) and goal tolerance (two cells) filled in.
  ApfPlanOptions resolved(double resolution) const {
    ApfPlanOptions o = *this;
    if (!(o.escape.rollout.step > 0.0)) o.escape.rollout.step = 0.5 * resolution;
    if (!(o.escape.rollout.goal_tolerance > 0.0))
      o.escape.rollout.goal_tolerance = 2.0 * resolution;
    return o;
  }
};

/// The defaults with every length scaled by s = resolution / 0.05 m (and zeta by s^4, which
/// keeps the ratio of repulsive to attractive gradients): the same field in cells on a 5 cm
/// map_server map and on a 1 m MovingAI map. Lengths: switch_distance 1 m, rho0 0.5 m,
/// min_distance 0.02 m, gnron_length 1 m, vortex_leave_margin 0.3 m, memory_radius 0.5 m (at 5 cm
/// cells).
inline ApfPlanOptions apfDefaultsForResolution(double resolution) {
  ApfPlanOptions o;
  const double s = resolution / 0.05;
  o.switch_distance *= s;
  o.rho0 *= s;
  o.min_distance *= s;
  o.gnron_length *= s;
  o.zeta *= s * s * s * s;
  o.escape.vortex_leave_margin *= s;
  o.escape.memory_radius *= s;
  return o;
}

/// The repulsive potential at every cell centre (GNRON factor included when set).
inline Grid<double> apfRepulsionGrid(const CSpace& cs, const fields::Vec2& goal,
                                     const ApfPlanOptions& o) {
  const GridInfo& info = cs.clearance.info();
  Grid<double> rep(info, 0.0);
  auto R = [&](double rho) {
    const double a = 1.0 / rho - 1.0 / o.rho0;
    return 0.5 * o.zeta * a * a;
  };
  const double rm = o.min_distance, am = 1.0 / rm - 1.0 / o.rho0;
  const double dR = -o.zeta * am / (rm * rm);  // dR/drho at min_distance
  for (int y = 0; y < info.height; ++y)
    for (int x = 0; x < info.width; ++x) {
      const double c = static_cast<double>(cs.clearance(x, y));
      if (!std::isfinite(c)) continue;  // no obstacle anywhere
      const double rho = c - cs.grow_radius;
      if (rho >= o.rho0) continue;
      double v = rho >= rm ? R(rho) : R(rm) + dR * (rho - rm);
      if (o.gnron) {
        const Pose2D p = info.cellCentre(Cell{x, y});
        v *= std::pow(std::hypot(p.x - goal.x(), p.y - goal.y()) / o.gnron_length, o.n);
      }
      rep(x, y) = v;
    }
  return rep;
}

struct ApfPlanResult {
  steering::NavigationResult nav;
  bool reached() const { return nav.status == steering::NavigationStatus::kReached; }
  std::string summary() const { return nav.summary(); }
};

/// Steers from start to goal [m, map frame] over the C-space's free cells: a step into a
/// non-free cell ends the descent (kBlocked), random-walk steps are redrawn.
inline ApfPlanResult planApf(const CSpace& cs, const fields::Vec2& start, const fields::Vec2& goal,
                             const ApfPlanOptions& options) {
  const GridInfo& info = cs.cls.info();
  options.validate(info.resolution);
  const ApfPlanOptions o = options.resolved(info.resolution);
  const fields::GridField rep(apfRepulsionGrid(cs, goal, o));
  const fields::AttractiveWell att(o.well, goal, o.gain, o.switch_distance);
  auto free = [&](const fields::Vec2& q) {
    Cell c;
    return info.worldToCell(q.x(), q.y(), c) && cs.isFree(c);
  };
  ApfPlanResult r;
  r.nav = steering::navigate(att, rep, start, goal, o.escape, free);
  return r;
}

}  // namespace navigation
}  // namespace harmonic_nav
