// The Fire Bird V robot of seed 003's second chapter (Tamilselvi et al., section 7): eight IR
// range sensors read as 0..255 against distance, fitted to the chapter's Table 1, with seeded
// noise, cast with sim::castRay against a grid (the map with the moving obstacles painted in,
// sim::ObstacleLayer::grid()), and the chapter's threshold rules as a pure function of the
// readings (decideFireBird).
//
// What the chapter prints, and what is chosen here where it is silent:
//  - Robot: differential drive, zero turning radius, top speed 24 cm/s (printed). Round, radius
//    0.08 m (chosen: the Fire Bird V is about 16 cm across; the OCR gives no size).
//  - Sensors: eight IR sensors "in all sides" (Fig. 5, a photograph, lost in the OCR). Chosen:
//    on the rim, 45 degrees apart, IR1 left (+90), IR2 front-left (+45), IR3 front (0), IR4
//    front-right (-45), IR5 right (-90), IR6 back-right (-135), IR7 back (180), IR8 back-left
//    (+135). This is what Table 1's rows imply: a front obstacle lowers IR3, left IR1, right
//    IR5, back IR7 (and IR6, IR8); the text names IR6..IR8 the back sensors.
//  - Reading against distance: Table 1 gives readings per obstacle situation, not per distance,
//    and they FALL near an obstacle (IR3 242 free, 229 with an obstacle in front), although the
//    prose says the values "increase" near an obstacle; the thresholds (IR3 229, IR1 228, IR5 242,
//    IR7 246, fired when a reading drops to them) follow the table, so the table is followed.
//    Model: reading_i(d) = base_i - drop_i * (d_ref / max(d, d_min))^p for a return within
//    max_range, base_i otherwise (monotone: never lower for a farther obstacle). Chosen: the
//    obstacle rows were taken with boards at d_ref = 0.10 m from the sensors (the distance at
//    which the robot must turn, as the text says the rows are at the thresholds), in the
//    80 cm x 75 cm arena of Table 1's caption. fitTable1() rebuilds those 8 scenes, casts the
//    rays and fits base_i, drop_i >= 0 (least squares per sensor) and the shared exponent p
//    (grid search): the arena walls in range and the 45-degree sensors, which see a board at
//    about 1.4 d_ref, pin p (fitted: p = 1.15, Table 1 within 3 counts, rms 1.2).
//  - Noise: Gaussian, in counts (default 1), from a caller's seeded generator, then rounded.
//  - White line sensor: the floor's reflectance under the robot's centre, 0..255 (a Grid),
//    white >= 128 (chosen; the chapter gives no value), marks the target: the robot stops.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "harmonic_nav/core/error.hpp"
#include "harmonic_nav/core/geometry.hpp"
#include "harmonic_nav/core/grid.hpp"
#include "harmonic_nav/core/occupancy.hpp"
#include "harmonic_nav/core/sim/raycast.hpp"

namespace harmonic_nav {
namespace sim {

constexpr int kFireBirdIrCount = 8;
using IrReadings = std::array<int, kFireBirdIrCount>;  ///< IR1..IR8 at [0]..[7], 0..255

/// Table 1 of the chapter: "Sensor Mapping Values for the Indoor Real Time Environment
/// (80 cm x 75 cm)", as printed. Rows: the situations of kTable1Situations.
constexpr int kTable1Rows = 8;
constexpr int kTable1[kTable1Rows][kFireBirdIrCount] = {
    {233, 235, 242, 242, 245, 252, 252, 253},  // no obstacle along any side
    {233, 233, 229, 241, 244, 251, 252, 253},  // obstacle at front
    {228, 232, 229, 240, 244, 249, 250, 252},  // front and left
    {231, 232, 229, 241, 242, 249, 250, 251},  // front and right
    {229, 235, 240, 241, 245, 251, 252, 253},  // left only
    {232, 232, 236, 240, 239, 249, 251, 250},  // right only
    {225, 233, 231, 240, 239, 249, 251, 250},  // front, left and right
    {232, 232, 236, 242, 245, 250, 246, 252},  // back
};
/// Which sides hold an obstacle in each Table 1 row: bits 1 front, 2 left, 4 right, 8 back.
constexpr int kTable1Sides[kTable1Rows] = {0, 1, 3, 5, 2, 4, 7, 8};
constexpr const char* kTable1Situations[kTable1Rows] = {
    "no obstacle", "front",      "front and left",        "front and right",
    "left only",   "right only", "front, left and right", "back"};

/// The robot and its sensors.
struct FireBirdOptions {
  double radius = 0.08;        ///< [m] the round body; sensors sit on its rim
  double max_speed = 0.24;     ///< [m/s] the chapter's top speed (the speed-up goes to it)
  double cruise_speed = 0.15;  ///< [m/s] normal forward speed, <= max_speed
  double max_turn_rate = 2.0;  ///< [rad/s] turning on the spot
  double ir_max_range = 0.8;   ///< [m] beyond: no return (Sharp GP2D12-like, 10..80 cm)
  double ir_min_range = 0.01;  ///< [m] closer returns read as at this range
  double ir_reference = 0.10;  ///< [m] sensor-to-board distance of Table 1's obstacle rows
  double ir_noise = 1.0;       ///< [counts] standard deviation of the reading noise, >= 0
  BlockingOptions blocking;    ///< which grid cells return the IR light

  /// The sensor directions [rad, robot frame], IR1..IR8.
  static double sensorAngle(int i) {
    static const double deg[kFireBirdIrCount] = {90, 45, 0, -45, -90, -135, 180, 135};
    return deg[i] * kPi / 180.0;
  }
  void validate() const {
    auto pos = [](double v, const char* key) {
      if (!(v > 0.0) || !std::isfinite(v))
        throw InputError("FireBirdOptions", std::string("key '") + key + "'",
                         "must be a finite number > 0 (got " + std::to_string(v) + ")");
    };
    pos(radius, "radius");
    pos(max_speed, "max_speed");
    pos(cruise_speed, "cruise_speed");
    pos(max_turn_rate, "max_turn_rate");
    pos(ir_max_range, "ir_max_range");
    pos(ir_min_range, "ir_min_range");
    pos(ir_reference, "ir_reference");
    if (cruise_speed > max_speed)
      throw InputError("FireBirdOptions", "key 'cruise_speed'",
                       "must be <= max_speed (got " + std::to_string(cruise_speed) + ")");
    if (!(ir_reference > ir_min_range && ir_reference < ir_max_range))
      throw InputError("FireBirdOptions", "key 'ir_reference'",
                       "must lie between ir_min_range and ir_max_range (got " +
                           std::to_string(ir_reference) + ")");
    if (!(ir_noise >= 0.0) || !std::isfinite(ir_noise))
      throw InputError("FireBirdOptions", "key 'ir_noise'",
                       "must be a finite number >= 0 (got " + std::to_string(ir_noise) + ")");
    blocking.validate();
  }
};

/// The reading-against-distance model of the eight sensors (see the file comment).
struct IrModel {
  std::array<double, kFireBirdIrCount> base{};  ///< reading with no return
  std::array<double, kFireBirdIrCount> drop{};  ///< fall of the reading at d_ref, >= 0
  double exponent = 1.0;                        ///< p
  double d_ref = 0.10;                          ///< [m]
  double d_min = 0.01;                          ///< [m]
  double max_range = 0.8;                       ///< [m]

  /// Noise-free reading of sensor i (0-based) for a return at `d` metres (inf: none), not rounded.
  double expected(int i, double d) const {
    if (!(d <= max_range)) return std::clamp(base[i], 0.0, 255.0);
    const double g = std::pow(d_ref / std::max(d, d_min), exponent);
    return std::clamp(base[i] - drop[i] * g, 0.0, 255.0);
  }
  /// The integer reading, with N(0, sigma) noise when sigma > 0.
  template <class Rng>
  int reading(int i, double d, double sigma, Rng& rng) const {
    double v = expected(i, d);
    if (sigma > 0.0) v += std::normal_distribution<double>(0.0, sigma)(rng);
    return static_cast<int>(std::lround(std::clamp(v, 0.0, 255.0)));
  }
};

/// Ranges [m] of the eight sensors (infinity: no return within ir_max_range), cast from the rim.
inline std::array<double, kFireBirdIrCount> irRanges(const OccupancyGrid& grid, const Pose2D& pose,
                                                     const FireBirdOptions& o) {
  std::array<double, kFireBirdIrCount> r{};
  for (int i = 0; i < kFireBirdIrCount; ++i) {
    const double a = pose.yaw + FireBirdOptions::sensorAngle(i);
    const RayResult ray = castRay(grid, pose.x + o.radius * std::cos(a),
                                  pose.y + o.radius * std::sin(a), a, o.ir_max_range, o.blocking);
    r[i] = ray.status == RayStatus::kHit ? ray.range : std::numeric_limits<double>::infinity();
  }
  return r;
}

/// The eight readings at `pose`; noise o.ir_noise from `rng`.
template <class Rng>
IrReadings readIr(const IrModel& m, const OccupancyGrid& grid, const Pose2D& pose,
                  const FireBirdOptions& o, Rng& rng) {
  const auto d = irRanges(grid, pose, o);
  IrReadings out{};
  for (int i = 0; i < kFireBirdIrCount; ++i) out[i] = m.reading(i, d[i], o.ir_noise, rng);
  return out;
}

/// The white line sensor: the floor's reflectance (0 black .. 255 white) under the robot's
/// centre, 0 off the floor grid; noise in counts.
template <class Rng>
int readWhiteLine(const Grid<std::uint8_t>& floor, const Pose2D& pose, double sigma, Rng& rng) {
  Cell c;
  if (!floor.info().worldToCell(pose.x, pose.y, c)) return 0;
  double v = floor[c];
  if (sigma > 0.0) v += std::normal_distribution<double>(0.0, sigma)(rng);
  return static_cast<int>(std::lround(std::clamp(v, 0.0, 255.0)));
}

// ---- Table 1's scenes and the fit ------------------------------------------------------------

/// Table 1's arena (80 cm x 75 cm, 5 mm cells, a wall cell round the border) with the robot at
/// its centre facing +x, and for each side of `sides` (kTable1Sides bits) a board 40 cm long and
/// 2 cm thick whose face lies `o.ir_reference` from the robot's rim. Sets `robot` to its pose.
inline OccupancyGrid table1Scene(int sides, const FireBirdOptions& o, Pose2D& robot) {
  GridInfo info;
  info.resolution = 0.005;
  info.width = 160;
  info.height = 150;
  OccupancyGrid g(info, occupancy::kFree);
  for (int x = 0; x < info.width; ++x) g(x, 0) = g(x, info.height - 1) = occupancy::kOccupied;
  for (int y = 0; y < info.height; ++y) g(0, y) = g(info.width - 1, y) = occupancy::kOccupied;
  robot = Pose2D{0.40, 0.375, 0.0};
  const double face = o.radius + o.ir_reference, half = 0.20, thick = 0.02;
  auto box = [&](double x0, double y0, double x1, double y1) {
    for (int y = 0; y < info.height; ++y)
      for (int x = 0; x < info.width; ++x) {
        const Pose2D c = info.cellCentre(Cell{x, y});
        if (c.x > x0 && c.x < x1 && c.y > y0 && c.y < y1) g(x, y) = occupancy::kOccupied;
      }
  };
  const double cx = robot.x, cy = robot.y;
  if (sides & 1) box(cx + face, cy - half, cx + face + thick, cy + half);
  if (sides & 2) box(cx - half, cy + face, cx + half, cy + face + thick);
  if (sides & 4) box(cx - half, cy - face - thick, cx + half, cy - face);
  if (sides & 8) box(cx - face - thick, cy - half, cx - face, cy + half);
  return g;
}

/// The fitted model and how well it reproduces Table 1 (noise-free readings, rounded).
struct IrFit {
  IrModel model;
  double rms_error = 0.0;  ///< [counts] over the 64 entries, of the rounded readings
  double max_error = 0.0;  ///< [counts]
  std::array<std::array<double, kFireBirdIrCount>, kTable1Rows> ranges{};  ///< [m] per row, sensor
  std::string summary() const {
    return "IR model p = " + std::to_string(model.exponent) + ", Table 1 reproduced with rms " +
           std::to_string(rms_error) + " and max " + std::to_string(max_error) + " counts";
  }
};

/// Fits IrModel to Table 1 (see the file comment): p on a grid 0.5..12 step 0.05, and for each p
/// base_i, drop_i by least squares per sensor (drop_i clamped at 0, base_i then the mean).
inline IrFit fitTable1(const FireBirdOptions& o = FireBirdOptions()) {
  o.validate();
  IrFit fit;
  for (int k = 0; k < kTable1Rows; ++k) {
    Pose2D robot;
    const OccupancyGrid g = table1Scene(kTable1Sides[k], o, robot);
    FireBirdOptions clean = o;
    clean.blocking = BlockingOptions();
    fit.ranges[k] = irRanges(g, robot, clean);
  }
  IrModel m;
  m.d_ref = o.ir_reference;
  m.d_min = o.ir_min_range;
  m.max_range = o.ir_max_range;
  double best_sse = std::numeric_limits<double>::infinity();
  for (int step = 0; step <= 230; ++step) {
    const double p = 0.5 + 0.05 * step;
    IrModel t = m;
    t.exponent = p;
    double sse = 0.0;
    for (int i = 0; i < kFireBirdIrCount; ++i) {
      // r = b - D g: least squares in (b, D) over the rows.
      double sg = 0, sgg = 0, sr = 0, srg = 0;
      std::array<double, kTable1Rows> gs{};
      for (int k = 0; k < kTable1Rows; ++k) {
        const double d = fit.ranges[k][i];
        gs[k] =
            d <= o.ir_max_range ? std::pow(o.ir_reference / std::max(d, o.ir_min_range), p) : 0.0;
        sg += gs[k], sgg += gs[k] * gs[k], sr += kTable1[k][i], srg += kTable1[k][i] * gs[k];
      }
      const double n = kTable1Rows, det = n * sgg - sg * sg;
      double b = sr / n, D = 0.0;
      if (det > 1e-12) {
        D = -(n * srg - sg * sr) / det;
        b = (sr + D * sg) / n;
      }
      if (D < 0.0) D = 0.0, b = sr / n;
      t.base[i] = b;
      t.drop[i] = D;
      for (int k = 0; k < kTable1Rows; ++k) sse += std::pow(b - D * gs[k] - kTable1[k][i], 2);
    }
    if (sse < best_sse) best_sse = sse, m = t;
  }
  fit.model = m;
  double sum = 0.0;
  for (int k = 0; k < kTable1Rows; ++k)
    for (int i = 0; i < kFireBirdIrCount; ++i) {
      const double e = std::abs(std::lround(m.expected(i, fit.ranges[k][i])) - kTable1[k][i]);
      sum += e * e;
      fit.max_error = std::max(fit.max_error, e);
    }
  fit.rms_error = std::sqrt(sum / (kTable1Rows * kFireBirdIrCount));
  return fit;
}

// ---- The chapter's threshold rules --------------------------------------------------------------

/// The printed thresholds: a rule fires when its readings have fallen to (<=) them.
struct FireBirdThresholds {
  int ir1 = 228;         ///< left, with IR3: obstacle at front and left -> turn right
  int ir3 = 229;         ///< front: "the robot has to take a turn to left or right"
  int ir5 = 242;         ///< right, with IR3: obstacle at front and right -> turn left
  int ir7 = 246;         ///< back: "move forward with a greater velocity"
  int white_line = 128;  ///< white line reading >= this: the target (chosen, not printed)
  void validate() const {
    const int v[] = {ir1, ir3, ir5, ir7, white_line};
    const char* k[] = {"ir1", "ir3", "ir5", "ir7", "white_line"};
    for (int i = 0; i < 5; ++i)
      if (v[i] < 0 || v[i] > 255)
        throw InputError("FireBirdThresholds", std::string("key '") + k[i] + "'",
                         "must be in 0..255 (got " + std::to_string(v[i]) + ")");
  }
};

enum class FireBirdAction { kFollow, kTurnLeft, kTurnRight, kTurnBack, kSpeedUp, kStop };
inline const char* toString(FireBirdAction a) {
  switch (a) {
    case FireBirdAction::kFollow:
      return "follow";
    case FireBirdAction::kTurnLeft:
      return "turn_left";
    case FireBirdAction::kTurnRight:
      return "turn_right";
    case FireBirdAction::kTurnBack:
      return "turn_back";
    case FireBirdAction::kSpeedUp:
      return "speed_up";
    case FireBirdAction::kStop:
      return "stop";
  }
  return "?";
}

/// Which rule decided (for counting and tests).
enum class FireBirdRule {
  kNone,
  kWhiteLine,
  kFrontLeftRight,
  kFrontLeft,
  kFrontRight,
  kFront,
  kBack
};
inline const char* toString(FireBirdRule r) {
  switch (r) {
    case FireBirdRule::kNone:
      return "none";
    case FireBirdRule::kWhiteLine:
      return "white_line";
    case FireBirdRule::kFrontLeftRight:
      return "front_left_right";
    case FireBirdRule::kFrontLeft:
      return "front_left";
    case FireBirdRule::kFrontRight:
      return "front_right";
    case FireBirdRule::kFront:
      return "front";
    case FireBirdRule::kBack:
      return "back";
  }
  return "?";
}
constexpr int kFireBirdRuleCount = 7;

struct FireBirdDecision {
  FireBirdAction action = FireBirdAction::kFollow;
  FireBirdRule rule = FireBirdRule::kNone;
};

/// The chapter's rules, in this order (the first that fires decides):
///  1. white line >= white_line: stop, the target is found.
///  2. IR3 <= ir3 and IR1 <= ir1 and IR5 <= ir5: turn back (chosen: the chapter has no rule
///     for a dead end; both of its turns would face an obstacle).
///  3. IR3 <= ir3 and IR1 <= ir1: turn right ("towards the free side").
///  4. IR3 <= ir3 and IR5 <= ir5: turn left.
///  5. IR3 <= ir3 alone: turn "to left or right": left when `preferred_left` (the caller's
///     choice, e.g. the side the global path bends to), else right.
///  6. IR7 <= ir7: speed up (an obstacle approaches from behind).
///  7. otherwise follow the global (DT) path.
inline FireBirdDecision decideFireBird(const IrReadings& ir, int white_line,
                                       const FireBirdThresholds& t, bool preferred_left = true) {
  const bool front = ir[2] <= t.ir3, left = ir[0] <= t.ir1, right = ir[4] <= t.ir5;
  if (white_line >= t.white_line) return {FireBirdAction::kStop, FireBirdRule::kWhiteLine};
  if (front && left && right) return {FireBirdAction::kTurnBack, FireBirdRule::kFrontLeftRight};
  if (front && left) return {FireBirdAction::kTurnRight, FireBirdRule::kFrontLeft};
  if (front && right) return {FireBirdAction::kTurnLeft, FireBirdRule::kFrontRight};
  if (front)
    return {preferred_left ? FireBirdAction::kTurnLeft : FireBirdAction::kTurnRight,
            FireBirdRule::kFront};
  if (ir[6] <= t.ir7) return {FireBirdAction::kSpeedUp, FireBirdRule::kBack};
  return {FireBirdAction::kFollow, FireBirdRule::kNone};
}

}  // namespace sim
}  // namespace harmonic_nav
