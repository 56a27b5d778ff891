// Timing statistics of a periodic loop (a control loop, a solver thread): the achieved rate,
// the period's jitter and the work time per cycle. ROS-free; the move_base server reports them
// on /diagnostics.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>

namespace harmonic_nav {
namespace control {

class LoopStats {
 public:
  /// The start of a cycle at time `t` [s] (monotonic).
  void tick(double t) {
    if (has_last_) {
      const double p = t - last_;
      ++periods_;
      // Welford's running mean and variance.
      const double d = p - mean_;
      mean_ += d / static_cast<double>(periods_);
      m2_ += d * (p - mean_);
      min_ = std::min(min_, p);
      max_ = std::max(max_, p);
    }
    last_ = t;
    has_last_ = true;
  }
  /// The work of one cycle took `seconds`.
  void work(double seconds) {
    ++works_;
    work_sum_ += seconds;
    work_max_ = std::max(work_max_, seconds);
  }
  void reset() { *this = LoopStats(); }

  std::size_t periods() const { return periods_; }
  /// [s] mean period (0 before two ticks).
  double meanPeriod() const { return periods_ > 0 ? mean_ : 0.0; }
  /// [Hz] achieved rate, 1 / mean period (0 before two ticks).
  double rate() const { return mean_ > 0.0 && periods_ > 0 ? 1.0 / mean_ : 0.0; }
  /// [s] standard deviation of the period (the jitter; 0 below two periods).
  double periodStddev() const {
    return periods_ > 1 ? std::sqrt(m2_ / static_cast<double>(periods_ - 1)) : 0.0;
  }
  double minPeriod() const { return periods_ > 0 ? min_ : 0.0; }
  double maxPeriod() const { return periods_ > 0 ? max_ : 0.0; }
  double meanWork() const { return works_ > 0 ? work_sum_ / static_cast<double>(works_) : 0.0; }
  double maxWork() const { return work_max_; }
  std::string summary() const {
    return std::to_string(rate()) + " Hz over " + std::to_string(periods_) + " periods, jitter " +
           std::to_string(periodStddev() * 1e3) + " ms, max period " +
           std::to_string(maxPeriod() * 1e3) + " ms";
  }

 private:
  bool has_last_ = false;
  double last_ = 0.0, mean_ = 0.0, m2_ = 0.0;
  double min_ = std::numeric_limits<double>::infinity(), max_ = 0.0;
  std::size_t periods_ = 0, works_ = 0;
  double work_sum_ = 0.0, work_max_ = 0.0;
};

}  // namespace control
}  // namespace harmonic_nav
