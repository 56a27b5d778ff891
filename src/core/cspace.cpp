// Configuration space and costmap_2d-compatible inflation costs (rules in cspace.hpp).
#include "harmonic_nav/core/cspace.hpp"

#include "harmonic_nav/core/error.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace harmonic_nav {

namespace {

std::string num(double v) { return showNumber(v); }  // core/error.hpp

void requireFiniteNonNegative(double v, const char* field) {
  if (!std::isfinite(v) || v < 0.0)
    throw std::invalid_argument(std::string("CSpaceOptions.") + field +
                                " must be a finite number >= 0 (got " + num(v) + ")");
}

// Largest table of per-squared-distance results; beyond it every cell is computed directly.
constexpr double kMaxTable = double(1 << 22);

}  // namespace

const char* toString(UnknownPolicy p) {
  switch (p) {
    case UnknownPolicy::kFree:
      return "free";
    case UnknownPolicy::kObstacle:
      return "obstacle";
    case UnknownPolicy::kUnknown:
      return "unknown";
  }
  return "?";
}

UnknownPolicy unknownPolicyFromString(const std::string& s) {
  if (s == "free") return UnknownPolicy::kFree;
  if (s == "obstacle") return UnknownPolicy::kObstacle;
  if (s == "unknown") return UnknownPolicy::kUnknown;
  throw std::invalid_argument("unknown-cell policy must be 'free', 'obstacle' or 'unknown' (got '" +
                              s + "')");
}

const char* toString(CSpaceStatus s) {
  switch (s) {
    case CSpaceStatus::kOk:
      return "ok";
    case CSpaceStatus::kEmptyMap:
      return "empty_map";
    case CSpaceStatus::kNoFreeSpace:
      return "no_free_space";
  }
  return "?";
}

void CSpaceOptions::validate() const {
  requireFiniteNonNegative(robot_radius, "robot_radius");
  requireFiniteNonNegative(tolerance, "tolerance");
  requireFiniteNonNegative(inflation_radius, "inflation_radius");
  requireFiniteNonNegative(cost_scaling_factor, "cost_scaling_factor");
  if (inflation_radius < robot_radius)
    throw std::invalid_argument("CSpaceOptions.inflation_radius (" + num(inflation_radius) +
                                ") must be >= robot_radius (" + num(robot_radius) + ")");
  if (occupied_threshold < 1 || occupied_threshold > 100)
    throw std::invalid_argument("CSpaceOptions.occupied_threshold must be in 1..100 (got " +
                                std::to_string(occupied_threshold) + ")");
  if (unknown != UnknownPolicy::kFree && unknown != UnknownPolicy::kObstacle &&
      unknown != UnknownPolicy::kUnknown)
    throw std::invalid_argument("CSpaceOptions.unknown is not a valid UnknownPolicy (" +
                                std::to_string(static_cast<int>(unknown)) + ")");
}

std::uint8_t inflationCost(double d, double inscribed_radius, double inflation_radius,
                           double cost_scaling_factor) {
  if (d == 0.0) return cost::kLethal;
  if (d <= inscribed_radius) return cost::kInscribed;
  if (!(d <= inflation_radius)) return cost::kFree;  // beyond, or NaN
  const double factor = std::exp(-1.0 * cost_scaling_factor * (d - inscribed_radius));
  return static_cast<std::uint8_t>((cost::kInscribed - 1) * factor);
}

std::string CSpace::summary() const {
  std::ostringstream os;
  os << "cspace " << toString(status) << ": " << cls.width() << "x" << cls.height() << " cells, "
     << counts.obstacle_cells << " obstacle, " << counts.blocked << " blocked (grow radius "
     << grow_radius << " m), " << counts.unknown << " unknown, " << counts.free << " free, "
     << counts.build_ms << " ms";
  return os.str();
}

CSpace buildCSpace(const OccupancyGrid& map, const CSpaceOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  options.validate();
  const GridInfo& info = map.info();
  info.validate();

  CSpace cs;
  cs.grow_radius = options.robot_radius + options.tolerance;
  cs.cls = Grid<std::uint8_t>(info, cspace::kFree);
  cs.clearance = Grid<float>(info, 0.0f);
  cs.cost = Grid<std::uint8_t>(info, cost::kFree);
  cs.counts.cells = info.size();
  if (info.size() == 0) {
    cs.status = CSpaceStatus::kEmptyMap;
    cs.counts.build_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return cs;
  }

  const double res = info.resolution;
  const double grow = cs.grow_radius;
  const double infl = options.inflation_radius;
  const double scale = options.cost_scaling_factor;
  const int thr = options.occupied_threshold;
  const UnknownPolicy policy = options.unknown;
  const std::int8_t* m = map.data().data();

  // Per squared distance (integer cells^2): clearance, cost and whether the cell is blocked.
  // The table covers every squared distance up to the reach of the larger radius (beyond it a
  // cell is free with cost 0), and at least the small distances most cells have, where a lookup
  // is cheaper than a square root. Above the reach only the clearance is computed.
  struct Entry {
    float clearance;
    std::uint8_t cost;
    std::uint8_t blocked;
  };
  // Graded cost out to inflation_radius, or (costmap_cell_cutoff) out to costmap_2d's
  // cell_inflation_radius_ = ceil(inflation_radius / resolution) cells.
  const double cutoff_cells = std::max(0.0, std::ceil(infl / res));
  const bool cell_cutoff = options.costmap_cell_cutoff;
  auto costOf = [=](double d_cells) -> std::uint8_t {
    const double d = d_cells * res;
    if (cell_cutoff) {
      if (d_cells > cutoff_cells) return cost::kFree;
      // inflationCost without its own cutoff: everything up to the cell cutoff is graded.
      return inflationCost(d, grow, std::numeric_limits<double>::max(), scale);
    }
    return inflationCost(d, grow, infl, scale);
  };
  const double reach_cells = std::max(grow / res, cell_cutoff ? cutoff_cells : infl / res);
  const double reach_sq = std::floor(reach_cells * reach_cells) + 2.0;
  const bool reach_in_table = reach_sq <= kMaxTable;
  const double max_sq = static_cast<double>(info.width - 1) * (info.width - 1) +
                        static_cast<double>(info.height - 1) * (info.height - 1);
  const double lookup_sq = std::min({max_sq, 65535.0, static_cast<double>(info.size() / 8)});
  const std::size_t table_n =
      static_cast<std::size_t>(std::max(reach_in_table ? reach_sq : 0.0, lookup_sq)) + 1;
  std::vector<Entry> table(table_n);
  for (std::size_t sq = 0; sq < table_n; ++sq) {
    const double d = std::sqrt(static_cast<double>(sq)) * res;
    table[sq] = Entry{static_cast<float>(d), costOf(std::sqrt(static_cast<double>(sq))),
                      static_cast<std::uint8_t>(d <= grow ? 1 : 0)};
  }
  const Entry* tab = table.data();

  std::uint8_t* cls = cs.cls.data().data();
  float* clear = cs.clearance.data().data();
  std::uint8_t* cost_out = cs.cost.data().data();

  auto is_seed = [m, thr, policy](std::size_t i) {
    const std::int8_t v = m[i];
    return v >= thr || (v < 0 && policy == UnknownPolicy::kObstacle);
  };
  const bool keep_unknown = policy == UnknownPolicy::kUnknown;
  const std::size_t W = static_cast<std::size_t>(info.width);
  std::size_t n_blocked = 0, n_unknown = 0, n_lethal = 0;
  const std::int64_t tab_len = static_cast<std::int64_t>(table_n);
  squaredDistanceTransform(info, is_seed, [&](int y, const std::int64_t* sq_row) {
    const std::size_t base = static_cast<std::size_t>(y) * W;
    for (std::size_t x = 0; x < W; ++x) {
      const std::size_t i = base + x;
      const std::int64_t sq = sq_row[x];
      std::uint8_t c;
      bool blocked;
      if (sq < tab_len) {
        const Entry& e = tab[static_cast<std::size_t>(sq)];
        clear[i] = e.clearance;
        c = e.cost;
        blocked = e.blocked != 0;
      } else {
        const double d_cells = sq == edt::kNoObstacleSquared
                                   ? std::numeric_limits<double>::infinity()
                                   : std::sqrt(static_cast<double>(sq));
        const double d = d_cells * res;
        clear[i] = static_cast<float>(d);
        if (reach_in_table) {  // beyond the reach of both radii
          c = cost::kFree;
          blocked = false;
        } else {
          c = costOf(d_cells);
          blocked = d <= grow;
        }
      }
      n_lethal += sq == 0;
      if (keep_unknown && m[i] < 0) {
        // costmap_2d keeps NO_INFORMATION unless the inflated cost reaches INSCRIBED.
        cls[i] = blocked ? cspace::kObstacle : cspace::kUnknown;
        cost_out[i] = blocked ? cost::kInscribed : cost::kUnknown;
        n_blocked += blocked;
        n_unknown += !blocked;
        continue;
      }
      cls[i] = blocked ? cspace::kObstacle : cspace::kFree;
      cost_out[i] = c;
      n_blocked += blocked;
    }
  });
  cs.counts.blocked = n_blocked;
  cs.counts.unknown = n_unknown;
  cs.counts.free = info.size() - n_blocked - n_unknown;
  cs.counts.obstacle_cells = n_lethal;
  cs.status = cs.counts.free > 0 ? CSpaceStatus::kOk : CSpaceStatus::kNoFreeSpace;
  cs.counts.build_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return cs;
}

}  // namespace harmonic_nav
