// The figures the seeded benchmarks print over their runs: median, range and sum.
#pragma once

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

namespace harmonic_nav_bench {

struct Stat {
  std::vector<double> v;
  double median() const {
    if (v.empty()) return 0.0;
    std::vector<double> s = v;
    std::sort(s.begin(), s.end());
    const std::size_t n = s.size();
    return n % 2 ? s[n / 2] : 0.5 * (s[n / 2 - 1] + s[n / 2]);
  }
  double lo() const { return v.empty() ? 0.0 : *std::min_element(v.begin(), v.end()); }
  double hi() const { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); }
  double sum() const {
    double s = 0.0;
    for (double x : v) s += x;
    return s;
  }
  /// "median (lo-hi)" with `prec` decimals.
  std::string show(int prec = 1) const {
    char b[96];
    std::snprintf(b, sizeof b, "%.*f (%.*f-%.*f)", prec, median(), prec, lo(), prec, hi());
    return b;
  }
};

}  // namespace harmonic_nav_bench
