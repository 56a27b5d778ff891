// The goal-approach direction ("cocktail party problem", seed 000, Zelek 1999).
//
// Descending cone. At q with gradient g != 0 every direction d with d . g < 0 lowers the
// potential; these form the open half-plane cone around the steepest direction s = -g/|g|,
// bounded by the two equipotential directions (+-90 deg from s). We keep a margin: the cone used
// here has half-angle 90 deg - margin, so the directional derivative of every returned direction
// is at most -|g| sin(margin) < 0.
//
// Trajectory prepositions. N, NE, E, SE, S, SW, W, NW name compass headings of the map frame
// (x = East, y = North; E = 0, N = 90 deg); LEFT and RIGHT name a direction a fixed angle left
// (counter-clockwise) or right of the steepest one; NONE is steepest descent. As whole-path bias
// modes (biasedDirection) they reproduce the seed's experiments: the direction in the cone
// closest to the preposition. The seed found that this neither guarantees the approach heading
// nor avoids oscillation when the bias opposes the gradient.
//
// Approach strategy (ApproachFilter, the seed's answer). The required approach heading theta_a is
// the heading of travel on arrival (a goal pose's yaw). A stateful filter over any gradient:
//   * while the goal is not in open space (a caller predicate: visible from q and within sensor
//     range), no bias: steepest descent;
//   * in open space, phase OPPOSITE: bias toward theta_a + pi. Projected into the cone this goes
//     "as far as it can while keeping a negative directional derivative" (seed 000); we hold the
//     cone edge on the side of that bias, so the robot swings round the goal toward the side it
//     must arrive from. Skipped (straight to ALIGNED) when the steepest direction is already
//     within `aligned_tolerance` of theta_a;
//   * when the trajectory is about to oscillate -- the robot is behind the goal (on the arrival
//     side) and either a turn of `turning_radius` from its heading lands it on the approach line
//     (cross-track <= R (1 - cos(turn))), or the steepest direction has come within
//     `switch_angle` of theta_a -- phase TURNING: the bias turns from the current heading toward
//     theta_a at most step / turning_radius per step;
//   * ALIGNED: the bias aims along the approach line through the goal (heading theta_a corrected
//     by atan(cross-track error / lookahead)), still rate-limited.
// The landing trigger and the line guidance are ours: the seed names the phases, not the
// switching rule. With a fixed step, motion along the cone edge round a point goal has a limit
// cycle of radius ~ step / (2 sin(cone_margin)); keep the goal tolerance above it.
// The direction returned is always the bias projected into the descending cone, so the filter
// never leaves the cone and works on any field (analytic, APF, harmonic grid).
//
// Task command (seed 000's verb, destination, direction, speed), grammar:
//   command     := verb WS destination [WS direction] [WS speed]   (direction, speed in either
//   order) verb        := "goto"                                   (case-insensitive) destination
//   := X "," Y [ "," YAW_DEG ]                   numbers [m], [m], [deg] direction   := preposition
//   | "heading=" DEG              N NE E SE S SW W NW LEFT RIGHT NONE
//                  (also north, north-east/northeast, ..., left, right, steepest)
//   speed       := NUMBER ["m/s"] | "slow" | "normal" | "fast"
// A compass direction or heading is the approach heading; a YAW in the destination sets it too
// (both given: they must agree within 1e-9 deg). Errors are InputError naming the token.
//
// Header-only; standard library and Eigen only.
#pragma once

#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "harmonic_nav/core/error.hpp"
#include "harmonic_nav/core/grid.hpp"
#include "harmonic_nav/core/steering/steepest_descent.hpp"

namespace harmonic_nav {
namespace steering {

/// The cone of descending directions at a point, narrowed by a margin.
struct DescendingCone {
  bool valid = false;          ///< false where the gradient is zero or not finite
  double steepest = 0.0;       ///< heading of -g [rad]
  double half_angle = 0.0;     ///< [rad], pi/2 - margin
  Vec2 gradient = Vec2::Zero();

  /// True when heading h lies in the cone (within half_angle of the steepest heading).
  bool contains(double h) const {
    return valid && std::abs(wrapAngle(h - steepest)) <= half_angle + 1e-12;
  }
  /// The heading in the cone closest to h.
  double project(double h) const {
    const double dh = wrapAngle(h - steepest);
    return steepest + std::clamp(dh, -half_angle, half_angle);
  }
  /// The cone's edge on side `sign` (+1 counter-clockwise of steepest, -1 clockwise).
  double edge(int sign) const { return steepest + (sign >= 0 ? half_angle : -half_angle); }
};

/// The cone at gradient g with margin [rad] in [0, pi/2).
inline DescendingCone descendingCone(const Vec2& g, double margin) {
  if (!(margin >= 0.0) || !(margin < kPi / 2))
    throw std::invalid_argument("descendingCone: margin must be in [0, pi/2) rad");
  DescendingCone c;
  const double n = g.norm();
  if (!(n > 0.0) || !std::isfinite(n)) return c;
  c.valid = true;
  c.gradient = g;
  c.steepest = headingOf(-g);
  c.half_angle = kPi / 2 - margin;
  return c;
}

enum class Preposition { kNone, kN, kNE, kE, kSE, kS, kSW, kW, kNW, kLeft, kRight };

inline const char* toString(Preposition p) {
  switch (p) {
    case Preposition::kNone: return "NONE";
    case Preposition::kN: return "N";
    case Preposition::kNE: return "NE";
    case Preposition::kE: return "E";
    case Preposition::kSE: return "SE";
    case Preposition::kS: return "S";
    case Preposition::kSW: return "SW";
    case Preposition::kW: return "W";
    case Preposition::kNW: return "NW";
    case Preposition::kLeft: return "LEFT";
    case Preposition::kRight: return "RIGHT";
  }
  return "?";
}
inline bool isCompass(Preposition p) {
  return p != Preposition::kNone && p != Preposition::kLeft && p != Preposition::kRight;
}
/// The 8 compass prepositions, E first, counter-clockwise.
inline std::vector<Preposition> compassPrepositions() {
  return {Preposition::kE, Preposition::kNE, Preposition::kN, Preposition::kNW,
          Preposition::kW, Preposition::kSW, Preposition::kS, Preposition::kSE};
}
/// Heading of a compass preposition [rad] (E = 0, N = pi/2); throws for NONE, LEFT, RIGHT.
inline double compassHeading(Preposition p) {
  switch (p) {
    case Preposition::kE: return 0.0;
    case Preposition::kNE: return kPi / 4;
    case Preposition::kN: return kPi / 2;
    case Preposition::kNW: return 3 * kPi / 4;
    case Preposition::kW: return kPi;
    case Preposition::kSW: return -3 * kPi / 4;
    case Preposition::kS: return -kPi / 2;
    case Preposition::kSE: return -kPi / 4;
    default: break;
  }
  throw std::invalid_argument(std::string("compassHeading: '") + toString(p) +
                              "' is not a compass direction");
}
/// The compass preposition nearest a heading [rad].
inline Preposition nearestCompass(double heading) {
  const int k = static_cast<int>(std::lround(wrapAngle(heading) / (kPi / 4)));  // -4..4
  static const Preposition table[9] = {Preposition::kW,  Preposition::kSW, Preposition::kS,
                                       Preposition::kSE, Preposition::kE,  Preposition::kNE,
                                       Preposition::kN,  Preposition::kNW, Preposition::kW};
  return table[k + 4];
}

namespace detail {
inline std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}
}  // namespace detail

/// Parses a preposition (case-insensitive): N NE E SE S SW W NW, north, north-east, northeast,
/// north_east, ..., left, right, none, steepest. std::nullopt when the text is none of these.
inline std::optional<Preposition> tryParsePreposition(const std::string& text) {
  std::string s = detail::lower(text);
  s.erase(std::remove_if(s.begin(), s.end(), [](char c) { return c == '-' || c == '_'; }), s.end());
  static const std::pair<const char*, Preposition> names[] = {
      {"n", Preposition::kN},       {"north", Preposition::kN},
      {"ne", Preposition::kNE},     {"northeast", Preposition::kNE},
      {"e", Preposition::kE},       {"east", Preposition::kE},
      {"se", Preposition::kSE},     {"southeast", Preposition::kSE},
      {"s", Preposition::kS},       {"south", Preposition::kS},
      {"sw", Preposition::kSW},     {"southwest", Preposition::kSW},
      {"w", Preposition::kW},       {"west", Preposition::kW},
      {"nw", Preposition::kNW},     {"northwest", Preposition::kNW},
      {"left", Preposition::kLeft}, {"right", Preposition::kRight},
      {"none", Preposition::kNone}, {"steepest", Preposition::kNone}};
  for (const auto& n : names)
    if (s == n.first) return n.second;
  return std::nullopt;
}
/// As tryParsePreposition; throws std::invalid_argument naming the text.
inline Preposition parsePreposition(const std::string& text) {
  if (auto p = tryParsePreposition(text)) return *p;
  throw std::invalid_argument(
      "'" + text + "' is not a trajectory preposition (N NE E SE S SW W NW LEFT RIGHT NONE)");
}

struct BiasOptions {
  double cone_margin = 10.0 * kPi / 180;    ///< [rad] kept from the equipotential directions
  double lateral_angle =
      45.0 * kPi / 180;  ///< [rad] LEFT / RIGHT offset from the steepest direction
  void validate() const {
    if (!(cone_margin >= 0.0) || !(cone_margin < kPi / 2))
      throw std::invalid_argument("BiasOptions.cone_margin must be in [0, pi/2) rad");
    if (!(lateral_angle >= 0.0) || !(lateral_angle <= kPi / 2))
      throw std::invalid_argument("BiasOptions.lateral_angle must be in [0, pi/2] rad");
  }
};

/// The seed's whole-path bias: the heading in the descending cone closest to the preposition
/// (compass), or the steepest heading turned by +-lateral_angle (LEFT / RIGHT, clamped to the
/// cone), or the steepest heading (NONE). Zero vector where the gradient is zero.
inline Vec2 biasedDirection(const Vec2& gradient, Preposition p, const BiasOptions& o = {}) {
  const DescendingCone c = descendingCone(gradient, o.cone_margin);
  if (!c.valid) return Vec2::Zero();
  double h = c.steepest;
  if (isCompass(p)) h = c.project(compassHeading(p));
  else if (p == Preposition::kLeft) h = c.project(c.steepest + o.lateral_angle);
  else if (p == Preposition::kRight) h = c.project(c.steepest - o.lateral_angle);
  return unitAt(h);
}

struct ApproachOptions {
  /// [m] the one default turning radius of the approach (the CLI, the local planner, the tools).
  static constexpr double kDefaultTurningRadius = 0.3;

  double cone_margin = 10.0 * kPi / 180;       ///< [rad] kept from the equipotential directions
  double turning_radius =
      kDefaultTurningRadius;  ///< [m]; the bias turns at most step / radius per step
  double aligned_tolerance =
      15.0 * kPi / 180;  ///< [rad] steepest this close to theta_a: no opposite phase
  double switch_angle =
      20.0 * kPi / 180;  ///< [rad] turn at the latest when steepest is this close to theta_a
  double lookahead = kDefaultTurningRadius;    ///< [m] approach-line guidance of the ALIGNED phase
  void validate() const {
    if (!(cone_margin >= 0.0) || !(cone_margin < kPi / 2))
      throw std::invalid_argument("ApproachOptions.cone_margin must be in [0, pi/2) rad");
    if (!(turning_radius > 0.0) || !std::isfinite(turning_radius))
      throw std::invalid_argument(
          "ApproachOptions.turning_radius must be a finite distance > 0 [m]");
    if (!(aligned_tolerance >= 0.0) || !(aligned_tolerance < kPi))
      throw std::invalid_argument("ApproachOptions.aligned_tolerance must be in [0, pi) rad");
    if (!(switch_angle > 0.0) || !(switch_angle < kPi))
      throw std::invalid_argument("ApproachOptions.switch_angle must be in (0, pi) rad");
    if (!(lookahead > 0.0) || !std::isfinite(lookahead))
      throw std::invalid_argument("ApproachOptions.lookahead must be a finite distance > 0 [m]");
  }
};

enum class ApproachPhase { kNoBias, kOpposite, kTurning, kAligned };
inline const char* toString(ApproachPhase p) {
  switch (p) {
    case ApproachPhase::kNoBias: return "no_bias";
    case ApproachPhase::kOpposite: return "opposite";
    case ApproachPhase::kTurning: return "turning";
    case ApproachPhase::kAligned: return "aligned";
  }
  return "?";
}

/// True when the goal counts as "in open space" seen from q.
using OpenSpaceFn = std::function<bool(const Vec2& q)>;

/// Open space as the seed defines it in general: the goal within `sensor_range` [m] of q and the
/// straight segment q -> goal free (sampled every `sample_step` [m] with `free`).
inline OpenSpaceFn lineOfSightOpenSpace(const Vec2& goal, double sensor_range,
                                        std::function<bool(const Vec2&)> free,
                                        double sample_step = 0.05) {
  if (!(sensor_range > 0.0))
    throw std::invalid_argument("lineOfSightOpenSpace: sensor_range must be > 0 [m]");
  if (!(sample_step > 0.0))
    throw std::invalid_argument("lineOfSightOpenSpace: sample_step must be > 0 [m]");
  return [goal, sensor_range, free, sample_step](const Vec2& q) {
    const double d = (goal - q).norm();
    if (d > sensor_range) return false;
    if (!free) return true;
    const int n = static_cast<int>(std::ceil(d / sample_step));
    for (int i = 0; i <= n; ++i)
      if (!free(q + (goal - q) * (n ? static_cast<double>(i) / n : 0.0))) return false;
    return true;
  };
}

/// Open space on a grid with a clearance map (the CLI's `--approach` and the steering tool):
/// lineOfSightOpenSpace over the cells `free` says, and room to turn at q, `clearance` [m] at q's
/// cell >= `room` (the C-space's grow radius + the approach's turning radius: the seed's quadtree
/// test asks for a large free cell beside the goal's). The local planner's own test (with laser
/// hits and hysteresis) is navigation::SteeringController::openSpace.
inline OpenSpaceFn roomToTurnOpenSpace(const Vec2& goal, double sensor_range, const GridInfo& info,
                                       const Grid<float>& clearance, double room,
                                       std::function<bool(const Vec2&)> free, double sample_step) {
  const OpenSpaceFn sight = lineOfSightOpenSpace(goal, sensor_range, std::move(free), sample_step);
  return [sight, &info, &clearance, room](const Vec2& q) {
    Cell c;
    return info.worldToCell(q.x(), q.y(), c) && clearance[c] >= room && sight(q);
  };
}

/// The seed's approach strategy as a stateful steering filter over any gradient.
class ApproachFilter {
 public:
  /// `approach_heading` [rad]: heading of travel wanted on arrival at `goal`. An empty
  /// `open_space` counts every point as open space.
  ApproachFilter(const Vec2& goal, double approach_heading, const ApproachOptions& options = {},
                 OpenSpaceFn open_space = {})
      : goal_(goal),
        theta_a_(wrapAngle(approach_heading)),
        o_(options),
        open_(std::move(open_space)) {
    o_.validate();
    if (!std::isfinite(approach_heading))
      throw std::invalid_argument("ApproachFilter: approach_heading must be finite");
  }

  ApproachPhase phase() const { return phase_; }
  double bias() const { return bias_; }
  double approachHeading() const { return theta_a_; }
  /// Steps spent in each phase (index = ApproachPhase).
  const int* phaseSteps() const { return steps_; }

  /// The unit direction to take at q, given the gradient there, for a step of `step` [m] (used
  /// by the turning-radius limit). Zero where the gradient is zero.
  Vec2 direction(const Vec2& q, const Vec2& gradient, double step) {
    const DescendingCone c = descendingCone(gradient, o_.cone_margin);
    if (!c.valid) return Vec2::Zero();
    if (phase_ == ApproachPhase::kNoBias) {
      if (open_ && !open_(q)) {
        ++steps_[0];
        return unitAt(c.steepest);
      }
      // Entering open space: start with the opposite bias unless already lined up.
      if (std::abs(wrapAngle(c.steepest - theta_a_)) <= o_.aligned_tolerance) {
        phase_ = ApproachPhase::kAligned;
        bias_ = c.steepest;
      } else {
        phase_ = ApproachPhase::kOpposite;
        bias_ = wrapAngle(theta_a_ + kPi);
      }
    } else if (open_ && !open_(q)) {
      // Open space lost (e.g. an obstacle came between): descend, keep the phase.
      ++steps_[0];
      return unitAt(c.steepest);
    }
    const double max_turn = step / o_.turning_radius;
    if (phase_ == ApproachPhase::kOpposite) {
      bias_ = wrapAngle(theta_a_ + kPi);
      if (side_ == 0) {
        const double dh = wrapAngle(bias_ - c.steepest);
        side_ = dh >= 0 ? 1 : -1;
      }
      // About to oscillate: the robot is behind the goal (on the side it must arrive from) and
      // either a turn of the turning radius from the current heading lands it on the approach
      // line, or the steepest direction has come within switch_angle of theta_a.
      const Vec2 u = unitAt(theta_a_), rel = q - goal_;
      const double along = u.dot(rel), cross = std::abs(u.x() * rel.y() - u.y() * rel.x());
      double turn =
          -side_ > 0 ? wrapAngle(theta_a_ - c.edge(side_)) : wrapAngle(c.edge(side_) - theta_a_);
      if (turn < 0) turn += 2 * kPi;
      const bool lands = turn <= kPi && cross <= o_.turning_radius * (1.0 - std::cos(turn));
      if (along < 0 && (lands || std::abs(wrapAngle(c.steepest - theta_a_)) <= o_.switch_angle)) {
        // About to oscillate: turn from the current heading (the cone edge) toward theta_a.
        phase_ = ApproachPhase::kTurning;
        bias_ = wrapAngle(c.edge(side_));
      } else {
        ++steps_[static_cast<int>(phase_)];
        return unitAt(c.edge(side_));
      }
    }
    if (phase_ == ApproachPhase::kTurning) {
      const int sense = -side_;
      double to_turn = sense > 0 ? wrapAngle(theta_a_ - bias_) : -wrapAngle(theta_a_ - bias_);
      if (to_turn < 0) to_turn += 2 * kPi;  // distance still to turn in the chosen sense, [0, 2 pi)
      if (to_turn <= max_turn || to_turn > 2 * kPi - 1e-9) {
        bias_ = theta_a_;
        phase_ = ApproachPhase::kAligned;
      } else {
        bias_ = wrapAngle(bias_ + sense * max_turn);
      }
    }
    if (phase_ == ApproachPhase::kAligned) {
      // Guidance onto the approach line through the goal along theta_a.
      const Vec2 u = unitAt(theta_a_), r = q - goal_;
      const double cross_track = u.x() * r.y() - u.y() * r.x();  // > 0: left of the line
      const double target = wrapAngle(theta_a_ - std::atan2(cross_track, o_.lookahead));
      const double dh = std::clamp(wrapAngle(target - bias_), -max_turn, max_turn);
      bias_ = wrapAngle(bias_ + dh);
    }
    ++steps_[static_cast<int>(phase_)];
    return unitAt(c.project(bias_));
  }

 private:
  Vec2 goal_;
  double theta_a_;
  ApproachOptions o_;
  OpenSpaceFn open_;
  ApproachPhase phase_ = ApproachPhase::kNoBias;
  double bias_ = 0.0;
  int side_ = 0;  // cone edge of the OPPOSITE phase: +1 counter-clockwise of steepest
  int steps_[4] = {0, 0, 0, 0};
};

/// A parsed task command.
struct TaskCommand {
  std::string verb = "goto";
  Pose2D destination;                 ///< x, y [m]; yaw [rad] = approach heading when has_approach
  bool has_approach = false;  ///< a compass direction, heading= or a destination yaw was given
  Preposition direction = Preposition::kNone;  ///< the preposition given (NONE when only a heading)
  double speed = 0.0;                 ///< [m/s]; 0 when not given (the caller's default applies)
};

/// Speeds of the speed words [m/s].
struct TaskSpeeds {
  double slow = 0.2, normal = 0.5, fast = 1.0;
};

/// Parses a task command (grammar at the top of this file). Throws InputError with
/// file = "task command" and where = "token N 'TEXT'" naming the bad token.
inline TaskCommand parseTaskCommand(const std::string& text, const TaskSpeeds& speeds = {}) {
  std::vector<std::string> tok;
  {
    std::istringstream in(text);
    std::string t;
    while (in >> t) tok.push_back(t);
  }
  const std::string file = "task command";
  auto where = [&](std::size_t i) {
    return "token " + std::to_string(i + 1) + " '" + tok[i] + "'";
  };
  if (tok.empty())
    throw InputError(file, "", "empty command; expected: goto X,Y[,YAW_DEG] [DIRECTION] [SPEED]");
  auto number = [&](const std::string& s, double& v) {
    if (s.empty()) return false;
    try {
      std::size_t used = 0;
      v = std::stod(s, &used);
      return used == s.size() && std::isfinite(v);
    } catch (const std::exception&) {
      return false;
    }
  };
  TaskCommand cmd;
  const std::string verb = detail::lower(tok[0]);
  if (verb != "goto") throw InputError(file, where(0), "unknown verb (known: goto)");
  cmd.verb = verb;
  if (tok.size() < 2) throw InputError(file, where(0), "missing destination X,Y[,YAW_DEG]");
  {
    std::vector<std::string> parts;
    std::string cur;
    for (char ch : tok[1]) {
      if (ch == ',') {
        parts.push_back(cur);
        cur.clear();
      } else {
        cur += ch;
      }
    }
    parts.push_back(cur);
    double x = 0, y = 0, yaw = 0;
    if (parts.size() < 2 || parts.size() > 3 || !number(parts[0], x) || !number(parts[1], y) ||
        (parts.size() == 3 && !number(parts[2], yaw)))
      throw InputError(file, where(1),
                       "destination must be X,Y or X,Y,YAW_DEG with finite numbers");
    cmd.destination.x = x;
    cmd.destination.y = y;
    if (parts.size() == 3) {
      cmd.destination.yaw = wrapAngle(rad(yaw));
      cmd.has_approach = true;
    }
  }
  bool have_direction = false, have_speed = false;
  for (std::size_t i = 2; i < tok.size(); ++i) {
    const std::string t = detail::lower(tok[i]);
    double v = 0;
    if (!have_direction && t.rfind("heading=", 0) == 0) {
      if (!number(t.substr(8), v))
        throw InputError(file, where(i), "heading= needs a finite number of degrees");
      const double h = wrapAngle(rad(v));
      if (cmd.has_approach && std::abs(wrapAngle(h - cmd.destination.yaw)) > rad(1e-9))
        throw InputError(file, where(i), "heading disagrees with the destination's yaw");
      cmd.destination.yaw = h;
      cmd.has_approach = true;
      have_direction = true;
      continue;
    }
    if (!have_direction) {
      if (auto p = tryParsePreposition(t)) {
        cmd.direction = *p;
        if (isCompass(*p)) {
          const double h = compassHeading(*p);
          if (cmd.has_approach && std::abs(wrapAngle(h - cmd.destination.yaw)) > rad(1e-9))
            throw InputError(file, where(i), "direction disagrees with the destination's yaw");
          cmd.destination.yaw = h;
          cmd.has_approach = true;
        }
        have_direction = true;
        continue;
      }
    }
    if (!have_speed) {
      std::string s = t;
      if (s.size() > 3 && s.compare(s.size() - 3, 3, "m/s") == 0) s = s.substr(0, s.size() - 3);
      if (t == "slow" || t == "normal" || t == "fast") {
        cmd.speed = t == "slow" ? speeds.slow : (t == "normal" ? speeds.normal : speeds.fast);
        have_speed = true;
        continue;
      }
      if (number(s, v)) {
        if (!(v > 0.0)) throw InputError(file, where(i), "speed must be > 0 m/s");
        cmd.speed = v;
        have_speed = true;
        continue;
      }
    }
    std::string expected =
        !have_direction ? "a direction (N NE E SE S SW W NW LEFT RIGHT NONE, heading=DEG) or " : "";
    expected += have_speed ? "nothing more" : "a speed (NUMBER[m/s], slow, normal, fast)";
    throw InputError(file, where(i), "unexpected token; expected " + expected);
  }
  return cmd;
}

/// What a task command asks of the goal it names: the one rule for the CLI (`--task`) and the
/// local planner (`~task_command`). With a heading (a compass word, heading=DEG or a yaw) the
/// heading is the required approach (seed 000's strategy) and no bias applies; without one the
/// goal is reached on position alone, and LEFT / RIGHT bias the descent (other words keep the
/// caller's bias). A speed caps the goal's top speed.
struct TaskGoal {
  bool approach = false;                  ///< the destination's yaw is the approach heading
  bool position_only = false;             ///< no heading: reached on position alone
  bool clear_bias = false;                ///< the approach replaces any bias
  Preposition bias = Preposition::kNone;  ///< LEFT / RIGHT to set; kNone keeps the caller's
  double speed_cap = 0.0;                 ///< [m/s] the goal's top speed; 0 = the caller's
};

inline TaskGoal taskGoal(const TaskCommand& t) {
  TaskGoal g;
  if (t.has_approach) {
    g.approach = true;
    g.clear_bias = true;
  } else {
    g.position_only = true;
    if (t.direction == Preposition::kLeft || t.direction == Preposition::kRight)
      g.bias = t.direction;
  }
  g.speed_cap = t.speed;
  return g;
}

}  // namespace steering
}  // namespace harmonic_nav
