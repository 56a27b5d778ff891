// Value scales for showing fields: the rank scale the CLI's pictures and the local planner's
// ~potential grid share.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "harmonic_nav/core/grid.hpp"

namespace harmonic_nav {

/// The rank of each finite value of `key` among the distinct finite values, in [0, 1] (the
/// smallest 0, the largest 1, equal values the same rank); NaN where `key` is not finite. A field
/// that spans hundreds of orders of magnitude (-log u of a harmonic potential) shows evenly on it.
inline Grid<double> rankScale(const Grid<double>& key) {
  Grid<double> t(key.info(), std::numeric_limits<double>::quiet_NaN());
  std::vector<double> vals;
  vals.reserve(key.size());
  for (std::size_t i = 0; i < key.size(); ++i)
    if (std::isfinite(key[i])) vals.push_back(key[i]);
  if (vals.empty()) return t;
  std::sort(vals.begin(), vals.end());
  vals.erase(std::unique(vals.begin(), vals.end()), vals.end());
  const double denom = std::max<double>(1.0, static_cast<double>(vals.size() - 1));
  for (std::size_t i = 0; i < key.size(); ++i)
    if (std::isfinite(key[i]))
      t[i] =
          static_cast<double>(std::lower_bound(vals.begin(), vals.end(), key[i]) - vals.begin()) /
          denom;
  return t;
}

}  // namespace harmonic_nav
