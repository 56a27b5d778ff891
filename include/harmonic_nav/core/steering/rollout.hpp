// Following a field with a steering law at a fixed control interval, and the path figures the
// comparisons report (steps, length, total turning, zig-zag).
//
// Each step the law (or any DirectionFn, e.g. the approach filter of steering/approach.hpp)
// returns a unit direction d at q and the robot moves to q + step * d, step = speed x control
// interval [m]. The rollout ends when the goal is within `goal_tolerance`, the direction is zero
// (flat field), the next point is not free, or after `max_steps`.
//
// Header-only; standard library and Eigen only.
#pragma once

#include <cmath>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "harmonic_nav/core/fields/field.hpp"
#include "harmonic_nav/core/steering/modified_newton.hpp"
#include "harmonic_nav/core/steering/steepest_descent.hpp"

namespace harmonic_nav {
namespace steering {

enum class Law { kSteepestDescent, kModifiedNewton };
inline const char* toString(Law l) { return l == Law::kSteepestDescent ? "steepest" : "newton"; }
/// "steepest" / "steepest_descent" / "gradient" or "newton" / "modified_newton"; throws
/// std::invalid_argument naming the text otherwise.
inline Law parseLaw(const std::string& s) {
  if (s == "steepest" || s == "steepest_descent" || s == "gradient") return Law::kSteepestDescent;
  if (s == "newton" || s == "modified_newton") return Law::kModifiedNewton;
  throw std::invalid_argument("steering law '" + s + "' is not one of steepest, newton");
}

/// The direction a law picks from a field sample at q (unit, or zero when it cannot pick one).
inline Vec2 lawDirection(Law law, const fields::FieldSample& s,
                         const ModifiedNewtonOptions& newton) {
  return law == Law::kSteepestDescent ? steepestDescentDirection(s.gradient)
                                      : modifiedNewtonDirection(s.gradient, s.hessian, newton);
}

/// Figures of a polyline path.
struct PathMetrics {
  int steps = 0;              ///< segments
  double length = 0.0;        ///< [m]
  double total_turning = 0.0; ///< sum of |heading change| between consecutive segments [rad]
  int zigzag = 0;  ///< sign changes of the heading rate (changes below the deadband skipped)
};

/// Measures a path. Heading changes with |dtheta| <= deadband [rad] count as straight and do not
/// split or start a run of the same sign (so numerically straight paths score 0 zig-zag).
inline PathMetrics measurePath(const std::vector<Vec2>& path, double deadband = 1e-4) {
  PathMetrics m;
  if (path.size() < 2) return m;
  m.steps = static_cast<int>(path.size()) - 1;
  int last_sign = 0;
  bool have_heading = false;
  double prev = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Vec2 d = path[i] - path[i - 1];
    const double len = d.norm();
    m.length += len;
    if (!(len > 0.0)) continue;
    const double h = headingOf(d);
    if (have_heading) {
      const double dh = wrapAngle(h - prev);
      m.total_turning += std::abs(dh);
      if (std::abs(dh) > deadband) {
        const int sg = dh > 0 ? 1 : -1;
        if (last_sign != 0 && sg != last_sign) ++m.zigzag;
        last_sign = sg;
      }
    }
    prev = h;
    have_heading = true;
  }
  return m;
}

enum class RolloutStatus { kReached, kMaxSteps, kFlat, kBlocked };
inline const char* toString(RolloutStatus s) {
  switch (s) {
    case RolloutStatus::kReached: return "reached";
    case RolloutStatus::kMaxSteps: return "max_steps";
    case RolloutStatus::kFlat: return "flat";
    case RolloutStatus::kBlocked: return "blocked";
  }
  return "?";
}

struct RolloutOptions {
  Law law = Law::kModifiedNewton;
  ModifiedNewtonOptions newton;
  double step = 0.05;            ///< distance per control interval [m] (speed x interval)
  double goal_tolerance = 0.1;   ///< reached when |q - goal| <= this [m]
  int max_steps = 20000;         ///< control intervals before giving up
  void validate() const {
    newton.validate();
    if (!(step > 0.0) || !std::isfinite(step))
      throw std::invalid_argument("RolloutOptions.step must be a finite distance > 0 [m]");
    if (!(goal_tolerance > 0.0) || !std::isfinite(goal_tolerance))
      throw std::invalid_argument(
          "RolloutOptions.goal_tolerance must be a finite distance > 0 [m]");
    if (max_steps < 1) throw std::invalid_argument("RolloutOptions.max_steps must be >= 1");
  }
};

struct RolloutResult {
  RolloutStatus status = RolloutStatus::kMaxSteps;
  std::vector<Vec2> path;  ///< start first
  PathMetrics metrics;
  double final_distance = 0.0;  ///< |last point - goal| [m]
  std::string summary() const {
    std::ostringstream s;
    s << toString(status) << ": " << metrics.steps << " steps, length " << metrics.length
      << " m, turning " << deg(metrics.total_turning) << " deg, zig-zag " << metrics.zigzag
      << ", final distance " << final_distance << " m";
    return s.str();
  }
};

/// Picks a unit direction at q from the field sample there; zero stops the rollout.
using DirectionFn = std::function<Vec2(const Vec2& q, const fields::FieldSample& s)>;
/// True when a point is free (collision-free for the robot centre).
using FreeFn = std::function<bool(const Vec2& q)>;

/// Follows `direction` from `start` until the goal, a flat field, a blocked step or max_steps.
inline RolloutResult rollout(const fields::Field& field, const Vec2& start, const Vec2& goal,
                             const RolloutOptions& options, const DirectionFn& direction,
                             const FreeFn& free = {}) {
  options.validate();
  RolloutResult r;
  r.path.push_back(start);
  Vec2 q = start;
  for (int k = 0;; ++k) {
    if ((q - goal).norm() <= options.goal_tolerance) {
      r.status = RolloutStatus::kReached;
      break;
    }
    if (k >= options.max_steps) {
      r.status = RolloutStatus::kMaxSteps;
      break;
    }
    const Vec2 d = direction(q, field.sample(q));
    if (!(d.norm() > 0.0) || !d.allFinite()) {
      r.status = RolloutStatus::kFlat;
      break;
    }
    const Vec2 next = q + options.step * d.normalized();
    if (free && !free(next)) {
      r.status = RolloutStatus::kBlocked;
      break;
    }
    q = next;
    r.path.push_back(q);
  }
  r.metrics = measurePath(r.path);
  r.final_distance = (q - goal).norm();
  return r;
}

/// Follows the field with options.law.
inline RolloutResult rollout(const fields::Field& field, const Vec2& start, const Vec2& goal,
                             const RolloutOptions& options, const FreeFn& free = {}) {
  const Law law = options.law;
  const ModifiedNewtonOptions newton = options.newton;
  return rollout(
      field, start, goal, options,
      [law, newton](const Vec2&, const fields::FieldSample& s) {
        return lawDirection(law, s, newton);
      },
      free);
}

}  // namespace steering
}  // namespace harmonic_nav
