// The parse entry points the fuzz targets drive, shared with the replay unit test
// (test/core/test_fuzz_regressions.cpp). Each returns true when the input parsed, false when
// it was refused with harmonic_nav::InputError; anything else (another exception, a broken
// invariant reported as std::logic_error, a sanitizer report) is a bug.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "harmonic_nav/core/collision/collision.hpp"
#include "harmonic_nav/core/map_io.hpp"
#include "harmonic_nav/core/movingai.hpp"
#include "harmonic_nav/core/steering/approach.hpp"

namespace hn_fuzz {

/// Images larger than this are refused, to keep the fuzzer's memory bounded [pixels].
constexpr std::size_t kMaxFuzzPixels = std::size_t(1) << 20;

inline void check(bool ok, const char* what) {
  if (!ok) throw std::logic_error(std::string("invariant broken: ") + what);
}

inline bool mapYaml(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const harmonic_nav::MapMetadata m = harmonic_nav::parseMapYaml(text, "fuzz.yaml");
    m.validate();  // whatever parses must be valid
    check(!m.image.empty(), "image is empty");
    return true;
  } catch (const harmonic_nav::InputError&) {
    return false;
  }
}

inline bool image(const std::uint8_t* data, std::size_t size) {
  try {
    const harmonic_nav::Image8 img =
        harmonic_nav::decodeImage(data, size, "fuzz.img", kMaxFuzzPixels);
    check(img.width > 0 && img.height > 0, "empty image decoded");
    check(img.channels >= 1 && img.channels <= 4, "channel count");
    check(img.pixels.size() == static_cast<std::size_t>(img.width) * img.height * img.channels,
          "pixel buffer size");
    for (harmonic_nav::MapMode mode :
         {harmonic_nav::MapMode::kTrinary, harmonic_nav::MapMode::kScale,
          harmonic_nav::MapMode::kRaw}) {
      harmonic_nav::MapMetadata meta;
      meta.mode = mode;
      meta.negate = (size & 1) != 0;
      const harmonic_nav::OccupancyGrid g = harmonic_nav::imageToOccupancy(img, meta, "fuzz.img");
      check(g.width() == img.width && g.height() == img.height, "grid size");
    }
    return true;
  } catch (const harmonic_nav::InputError&) {
    return false;
  }
}

inline bool movingAiMap(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const harmonic_nav::MovingAiMap m = harmonic_nav::parseMovingAiMap(text, "fuzz.map");
    check(m.width > 0 && m.height > 0, "size");
    check(m.rows.size() == static_cast<std::size_t>(m.height), "row count");
    check(m.grid.width() == m.width && m.grid.height() == m.height, "grid size");
    for (const std::string& r : m.rows)
      check(r.size() == static_cast<std::size_t>(m.width), "row length");
    return true;
  } catch (const harmonic_nav::InputError&) {
    return false;
  }
}

/// Parses the input on its own and against a small fixed map named "fuzz.map".
inline bool scenarios(const std::uint8_t* data, std::size_t size) {
  static const harmonic_nav::MovingAiMap kMap = harmonic_nav::parseMovingAiMap(
      "type octile\nheight 4\nwidth 5\nmap\n..@..\n.T...\n....S\nG..@.\n", "fuzz.map");
  const std::string text(reinterpret_cast<const char*>(data), size);
  bool any = false;
  for (const harmonic_nav::MovingAiMap* map :
       {static_cast<const harmonic_nav::MovingAiMap*>(nullptr), &kMap}) {
    try {
      const harmonic_nav::ScenarioFile f = harmonic_nav::parseScenarios(text, "fuzz.map.scen", map);
      for (const harmonic_nav::Scenario& s : f.scenarios) {
        check(
            s.start_x >= 0 && s.start_x < s.map_width && s.start_y >= 0 && s.start_y < s.map_height,
            "start inside the map");
        check(s.goal_x >= 0 && s.goal_x < s.map_width && s.goal_y >= 0 && s.goal_y < s.map_height,
              "goal inside the map");
        check(s.optimal_length >= 0, "length >= 0");
        s.lengthMatches(s.optimal_length);
        if (map)
          check(map->grid[s.startCell()] == 0 && map->grid[s.goalCell()] == 0, "end points free");
      }
      any = true;
    } catch (const harmonic_nav::InputError&) {
    }
  }
  return any;
}

/// ROS footprint strings (collision/shapes.hpp footprintFromString; refusals are
/// std::invalid_argument) and the collision queries on what parses: a parsed footprint must be a
/// valid convex polygon whose distance, penetration and intersection answers agree.
inline bool footprint(const std::uint8_t* data, std::size_t size) {
  using namespace harmonic_nav;
  using namespace harmonic_nav::collision;
  const std::string text(reinterpret_cast<const char*>(data), size);
  Shape s;
  try {
    s = footprintFromString(text);
  } catch (const std::invalid_argument&) {
    return false;
  }
  const ConvexPolygon poly(s.core());  // stored CCW and convex: must re-validate
  check(poly.area() > 0.0, "parsed footprint has no area");
  // Queries against a unit box placed from the input's length, far and near.
  const Shape box = Shape::box(1.0, 1.0);
  double scale = 0.0;
  for (const Vec2& v : s.core()) scale = std::max(scale, v.cwiseAbs().maxCoeff());
  if (!std::isfinite(scale) || scale > 1e6) return true;  // huge coordinates: precision is moot
  for (double dx : {0.0, 0.3 * scale, 3.0 * scale + 2.0}) {
    const PlacedShape a(s, Pose2D{0.0, 0.0, 0.1 * static_cast<double>(size % 7)});
    const PlacedShape b(box, Pose2D{dx, 0.0, 0.0});
    const Separation d = distance(a, b);
    check(d.distance >= 0.0, "negative or NaN separation distance");
    const Penetration p = penetration(a, b);
    check((p.status == CollisionStatus::kIntersecting) ==
              (d.status == CollisionStatus::kIntersecting),
          "penetration and distance disagree on intersection");
    check(p.status != CollisionStatus::kIntersecting || p.depth >= 0.0,
          "negative or NaN penetration depth");
    (void)intersect(a, b, Algorithm::kGJK);
    (void)intersect(a, b, Algorithm::kMPR);
  }
  return true;
}

/// The task-command parser (steering/approach.hpp): accepts, with a finite destination and a
/// speed >= 0, or refuses with InputError.
inline bool taskCommand(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const harmonic_nav::steering::TaskCommand c = harmonic_nav::steering::parseTaskCommand(text);
    check(std::isfinite(c.destination.x) && std::isfinite(c.destination.y),
          "non-finite destination");
    check(c.speed >= 0.0, "negative or NaN speed");
    return true;
  } catch (const harmonic_nav::InputError&) {
    return false;
  }
}

}  // namespace hn_fuzz
