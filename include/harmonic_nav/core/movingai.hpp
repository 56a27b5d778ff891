// MovingAI grid benchmarks (Sturtevant 2012): `.map` files and `.map.scen` scenario files.
//
// Coordinates: the files put (0, 0) at the upper-left corner, x the column, y the row counted
// downwards. harmonic_nav grids put row 0 at the bottom, so the loader flips rows: file
// (x, y) is grid cell (x, height - 1 - y). Path lengths are unchanged by the flip.
// Errors throw harmonic_nav::InputError naming the file, the line and the bad value.
#pragma once

#include <string>
#include <vector>

#include "harmonic_nav/core/error.hpp"
#include "harmonic_nav/core/grid.hpp"

namespace harmonic_nav {

/// A MovingAI `.map`: `type octile`, `height H`, `width W`, `map`, then H rows of W characters.
/// `.`, `G` and `S` are passable, every other character blocked. CRLF line ends are accepted.
struct MovingAiMap {
  std::string name;   ///< file name without folder, e.g. "den520d.map"
  std::string type;   ///< "octile"
  int width = 0;
  int height = 0;
  std::vector<std::string> rows;  ///< as in the file, top row first
  OccupancyGrid grid;  ///< 0 passable, 100 blocked; resolution 1 m, origin (0, 0); rows flipped

  static bool passable(char c) { return c == '.' || c == 'G' || c == 'S'; }
  /// File coordinates -> grid cell.
  Cell cellOf(int file_x, int file_y) const { return Cell{file_x, height - 1 - file_y}; }
};

MovingAiMap parseMovingAiMap(const std::string& text, const std::string& name);
MovingAiMap loadMovingAiMap(const std::string& path);

/// One benchmark problem (one line of a `.map.scen`).
struct Scenario {
  int line = 0;        ///< line number in the file (1-based)
  int bucket = 0;
  std::string map;     ///< the map column's base name (older files give a path)
  int map_width = 0;
  int map_height = 0;
  int start_x = 0, start_y = 0, goal_x = 0, goal_y = 0;  ///< file coordinates (row downwards)
  double optimal_length = 0.0;  ///< octile, no corner cutting
  int decimals = 0;             ///< digits after the point in the file's length

  Cell startCell() const { return Cell{start_x, map_height - 1 - start_y}; }
  Cell goalCell() const { return Cell{goal_x, map_height - 1 - goal_y}; }
  /// Whether `length` equals the optimal length within the file's own precision. Newer files
  /// (8 decimals): half a unit of the last digit or 1e-6 relative, whichever is larger.
  /// Older files (%g, about 6 significant digits): 0.005 absolute, or half a unit of the 6th
  /// significant digit (lengths >= 10,000), plus 1e-6 relative -- their lengths were summed in
  /// single precision, so a value on a rounding tie may print one unit low (den520d: 235.764
  /// for 235.764502) and long ones a little more than half a unit off (maze512-4-0: 3166.91
  /// for 3166.915006), which a half-unit tolerance would wrongly reject.
  bool lengthMatches(double length) const;
};

struct ScenarioFile {
  std::string name;       ///< file name without folder
  std::string version;    ///< "1" or "1.0" as written
  std::vector<Scenario> scenarios;
};

/// Parses a scenario file. When `map` is given, every scenario must name that map (by base
/// name), match its size, and have both end points in bounds and passable.
ScenarioFile parseScenarios(const std::string& text, const std::string& name,
                            const MovingAiMap* map = nullptr);
ScenarioFile loadScenarios(const std::string& path, const MovingAiMap* map = nullptr);

}  // namespace harmonic_nav
