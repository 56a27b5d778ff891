// Local minima of potential fields: detection and the escapes of seed 001.
//
// Detection. With a fixed-step unit-direction law the robot does not stop at a local minimum, it
// dithers around it. LocalMinimumDetector flags a minimum when, over the last `window` steps, the
// net displacement is below progress_ratio * window * step and the goal is not reached.
//
// Escapes (navigate()):
//   * VORTEX: from the minimum on, the repulsive gradient is rotated by +-90 deg (a vortex field
//     circulating round the obstacles instead of pushing off them), summed with the attractive
//     gradient; the plain field is resumed once the robot is `vortex_leave_margin` closer to the
//     goal than where it got stuck. A second minimum flips the sense of circulation.
//   * RANDOM_WALK (Barraquand-Latombe): k * `walk_steps` steps in uniformly random free
//     directions at the k-th minimum (longer walks as the minima repeat, since a walk of n steps
//     only strays ~sqrt(n) steps), then descent again; deterministic for a given `seed`.
//   * BACKTRACK: retrace the last `backtrack_steps` points of the path, and leave a repulsive
//     Gaussian "memory" at the minimum (so that the local minimum repels the robot, the repulsive-
//     field remedy of seed 001), then descend again. Its sigma is `memory_radius` and its weight
//     makes its steepest slope `memory_gain` times the attraction there.
//   * NONE: stop at the first minimum (status kStuck).
//
// Header-only; standard library and Eigen only.
#pragma once

#include <cmath>
#include <deque>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "harmonic_nav/core/fields/field.hpp"
#include "harmonic_nav/core/fields/gaussian.hpp"
#include "harmonic_nav/core/steering/rollout.hpp"

namespace harmonic_nav {
namespace steering {

struct LocalMinimumOptions {
  int window = 40;              ///< steps looked back
  double progress_ratio = 0.1;  ///< stuck when net displacement < ratio * window * step
  void validate() const {
    if (window < 2) throw std::invalid_argument("LocalMinimumOptions.window must be >= 2 steps");
    if (!(progress_ratio > 0.0) || !(progress_ratio < 1.0))
      throw std::invalid_argument("LocalMinimumOptions.progress_ratio must be in (0, 1)");
  }
};

/// Flags a local minimum from the recent positions.
class LocalMinimumDetector {
 public:
  LocalMinimumDetector(const LocalMinimumOptions& o, double step) : o_(o), step_(step) {
    o_.validate();
    if (!(step_ > 0.0)) throw std::invalid_argument("LocalMinimumDetector: step must be > 0 [m]");
  }
  /// Adds the robot's position; true when it is stuck.
  bool update(const Vec2& q) {
    recent_.push_back(q);
    if (static_cast<int>(recent_.size()) > o_.window + 1) recent_.pop_front();
    if (static_cast<int>(recent_.size()) < o_.window + 1) return false;
    return (recent_.back() - recent_.front()).norm() < o_.progress_ratio * o_.window * step_;
  }
  void reset() { recent_.clear(); }

 private:
  LocalMinimumOptions o_;
  double step_;
  std::deque<Vec2> recent_;
};

enum class Escape { kNone, kVortex, kRandomWalk, kBacktrack };
inline const char* toString(Escape e) {
  switch (e) {
    case Escape::kNone: return "none";
    case Escape::kVortex: return "vortex";
    case Escape::kRandomWalk: return "random_walk";
    case Escape::kBacktrack: return "backtrack";
  }
  return "?";
}
inline Escape parseEscape(const std::string& s) {
  if (s == "none") return Escape::kNone;
  if (s == "vortex") return Escape::kVortex;
  if (s == "random_walk" || s == "random") return Escape::kRandomWalk;
  if (s == "backtrack") return Escape::kBacktrack;
  throw std::invalid_argument("escape '" + s +
                              "' is not one of none, vortex, random_walk, backtrack");
}

struct EscapeOptions {
  Escape escape = Escape::kNone;
  RolloutOptions rollout;  ///< law, step [m], goal_tolerance [m], max_steps (all modes together)
  LocalMinimumOptions detector;
  int max_escapes = 20;            ///< escapes tried before giving up (status kStuck)
  double vortex_leave_margin =
      0.3;  ///< [m] closer to the goal than at the minimum to leave the vortex
  int vortex_max_steps = 2000;     ///< steps in one vortex episode
  int walk_steps = 60;             ///< steps of the first random walk; the k-th has k times as many
  unsigned seed = 1;               ///< random walk seed
  int backtrack_steps = 60;        ///< path points retraced
  double memory_radius = 0.5;      ///< [m] sigma of the repulsive memory left at a minimum
  double memory_gain = 2.0;        ///< its steepest slope / the attraction's slope there
  void validate() const {
    rollout.validate();
    detector.validate();
    if (max_escapes < 0) throw std::invalid_argument("EscapeOptions.max_escapes must be >= 0");
    if (!(vortex_leave_margin >= 0.0))
      throw std::invalid_argument("EscapeOptions.vortex_leave_margin must be >= 0 [m]");
    if (vortex_max_steps < 1)
      throw std::invalid_argument("EscapeOptions.vortex_max_steps must be >= 1");
    if (walk_steps < 1) throw std::invalid_argument("EscapeOptions.walk_steps must be >= 1");
    if (backtrack_steps < 1)
      throw std::invalid_argument("EscapeOptions.backtrack_steps must be >= 1");
    if (!(memory_radius > 0.0))
      throw std::invalid_argument("EscapeOptions.memory_radius must be > 0 [m]");
    if (!(memory_gain > 0.0)) throw std::invalid_argument("EscapeOptions.memory_gain must be > 0");
  }
};

enum class NavigationStatus { kReached, kStuck, kMaxSteps, kBlocked, kFlat };
inline const char* toString(NavigationStatus s) {
  switch (s) {
    case NavigationStatus::kReached: return "reached";
    case NavigationStatus::kStuck: return "stuck";
    case NavigationStatus::kMaxSteps: return "max_steps";
    case NavigationStatus::kBlocked: return "blocked";
    case NavigationStatus::kFlat: return "flat";
  }
  return "?";
}

struct NavigationResult {
  NavigationStatus status = NavigationStatus::kMaxSteps;
  std::vector<Vec2> path;
  PathMetrics metrics;
  int local_minima = 0;  ///< minima detected
  int escapes = 0;       ///< escape episodes started
  std::vector<Vec2> minima;  ///< where they were detected
  std::string summary() const {
    std::ostringstream s;
    s << toString(status) << ": " << metrics.steps << " steps, length " << metrics.length << " m, "
      << local_minima << " local minima, " << escapes << " escapes";
    return s.str();
  }
};

/// Descends attractive + repulsive (+ any memory repulsors) with options.rollout.law, detecting
/// local minima and escaping them with options.escape. `free` (optional) rejects steps into
/// obstacles: a rejected descent or vortex step ends with kBlocked, a rejected random step is
/// redrawn (up to 16 times, then the walk ends).
inline NavigationResult navigate(const fields::Field& attractive, const fields::Field& repulsive,
                                 const Vec2& start, const Vec2& goal, const EscapeOptions& options,
                                 const FreeFn& free = {}) {
  options.validate();
  const RolloutOptions& ro = options.rollout;
  NavigationResult r;
  r.path.push_back(start);
  std::vector<std::shared_ptr<fields::GaussianRepulsor>> memory;
  LocalMinimumDetector detector(options.detector, ro.step);
  std::mt19937 rng(options.seed);
  std::uniform_real_distribution<double> angle(-kPi, kPi);

  enum class Mode { kDescend, kVortex, kWalk, kBack } mode = Mode::kDescend;
  int mode_steps = 0, vortex_sense = 1, back_index = 0;
  double stuck_distance = 0.0;
  Vec2 q = start;

  auto sampleAll = [&](const Vec2& p, fields::FieldSample& att, fields::FieldSample& rep) {
    att = attractive.sample(p);
    rep = repulsive.sample(p);
    for (const auto& m : memory) {
      const fields::FieldSample s = m->sample(p);
      rep.value += s.value;
      rep.gradient += s.gradient;
      rep.hessian += s.hessian;
    }
  };

  for (int k = 0;; ++k) {
    if ((q - goal).norm() <= ro.goal_tolerance) {
      r.status = NavigationStatus::kReached;
      break;
    }
    if (k >= ro.max_steps) {
      r.status = NavigationStatus::kMaxSteps;
      break;
    }
    fields::FieldSample att, rep;
    sampleAll(q, att, rep);
    Vec2 next = q;
    if (mode == Mode::kDescend || mode == Mode::kVortex) {
      Vec2 d;
      if (mode == Mode::kDescend) {
        fields::FieldSample tot;
        tot.value = att.value + rep.value;
        tot.gradient = att.gradient + rep.gradient;
        tot.hessian = att.hessian + rep.hessian;
        d = lawDirection(ro.law, tot, ro.newton);
      } else {
        const Vec2 g = rep.gradient;
        const Vec2 rot = vortex_sense > 0 ? Vec2(-g.y(), g.x()) : Vec2(g.y(), -g.x());
        d = steepestDescentDirection(att.gradient + rot);
      }
      if (!(d.norm() > 0.0)) {
        r.status = NavigationStatus::kFlat;
        break;
      }
      next = q + ro.step * d;
      if (free && !free(next)) {
        r.status = NavigationStatus::kBlocked;
        break;
      }
    } else if (mode == Mode::kWalk) {
      bool ok = false;
      for (int tries = 0; tries < 16 && !ok; ++tries) {
        next = q + ro.step * unitAt(angle(rng));
        ok = !free || free(next);
      }
      if (!ok) {
        next = q;
        mode_steps = options.walk_steps * r.escapes;  // boxed in: end the walk
      }
    } else {  // kBack
      back_index = std::max(0, back_index - 1);
      next = r.path[static_cast<std::size_t>(back_index)];
    }
    if (next != q) {
      q = next;
      r.path.push_back(q);
    }
    ++mode_steps;

    // Mode transitions.
    if (mode == Mode::kWalk && mode_steps >= options.walk_steps * r.escapes) {
      mode = Mode::kDescend;
      detector.reset();
    } else if (mode == Mode::kBack && (mode_steps >= options.backtrack_steps || back_index == 0)) {
      mode = Mode::kDescend;
      detector.reset();
    } else if (mode == Mode::kVortex) {
      if ((q - goal).norm() < stuck_distance - options.vortex_leave_margin ||
          mode_steps >= options.vortex_max_steps) {
        mode = Mode::kDescend;
        detector.reset();
      } else if (detector.update(q)) {
        // Stuck while circulating: the other sense, counted as a further escape.
        ++r.local_minima;
        r.minima.push_back(q);
        if (r.escapes >= options.max_escapes) {
          r.status = NavigationStatus::kStuck;
          break;
        }
        ++r.escapes;
        vortex_sense = -vortex_sense;
        mode_steps = 0;
        detector.reset();
      }
    } else if (mode == Mode::kDescend && detector.update(q)) {
      ++r.local_minima;
      r.minima.push_back(q);
      if (options.escape == Escape::kNone || r.escapes >= options.max_escapes) {
        r.status = NavigationStatus::kStuck;
        break;
      }
      ++r.escapes;
      mode_steps = 0;
      detector.reset();
      stuck_distance = (q - goal).norm();
      if (options.escape == Escape::kVortex) {
        mode = Mode::kVortex;
        const double c = rep.gradient.x() * att.gradient.y() - rep.gradient.y() * att.gradient.x();
        vortex_sense = (r.escapes % 2 == 1) == (c >= 0) ? 1 : -1;
      } else if (options.escape == Escape::kRandomWalk) {
        mode = Mode::kWalk;
      } else {
        mode = Mode::kBack;
        back_index = static_cast<int>(r.path.size()) - 1;
        const double slope = std::max(att.gradient.norm(), 1e-12);
        // Steepest slope of w exp(-d^2/s^2) is w sqrt(2/e) / s.
        const double w =
            options.memory_gain * slope * options.memory_radius / std::sqrt(2.0 / std::exp(1.0));
        memory.push_back(
            std::make_shared<fields::GaussianRepulsor>(q, options.memory_radius, 1, w));
      }
    }
  }
  r.metrics = measurePath(r.path);
  return r;
}

}  // namespace steering
}  // namespace harmonic_nav
