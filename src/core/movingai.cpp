// MovingAI grid benchmark files (.map and .map.scen), Sturtevant 2012.
#include "harmonic_nav/core/movingai.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <system_error>
#include <vector>

#include "read_file.hpp"

namespace harmonic_nav {

namespace {

std::string baseName(const std::string& path) {
  const std::size_t slash = path.find_last_of("/\\");
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

/// Splits text into lines; "\r\n" and "\n" end a line (a lone trailing '\r' is dropped).
std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::size_t stop = end;
    if (stop > start && text[stop - 1] == '\r') --stop;
    lines.push_back(text.substr(start, stop - start));
    start = end + 1;
  }
  return lines;
}

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

std::vector<std::string> splitWhitespace(const std::string& s) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && isSpace(s[i])) ++i;
    const std::size_t start = i;
    while (i < s.size() && !isSpace(s[i])) ++i;
    if (i > start) out.push_back(s.substr(start, i - start));
  }
  return out;
}

bool isBlank(const std::string& s) {
  return std::all_of(s.begin(), s.end(), [](char c) { return isSpace(c); });
}

/// A value quoted for error messages.
std::string shown(const std::string& s) { return "'" + detail::printable(s) + "'"; }

bool parseInt(const std::string& s, int& v) {
  if (s.empty()) return false;
  const char* b = s.data();
  const char* e = s.data() + s.size();
  if (*b == '+') ++b;
  const auto r = std::from_chars(b, e, v);
  return r.ec == std::errc() && r.ptr == e;
}

bool parseDouble(const std::string& s, double& v) {
  if (s.empty()) return false;
  const char* b = s.data();
  const char* e = s.data() + s.size();
  if (*b == '+') ++b;
  const auto r = std::from_chars(b, e, v, std::chars_format::general);
  return r.ec == std::errc() && r.ptr == e;
}

std::string lineWhere(std::size_t index) { return "line " + std::to_string(index + 1); }

}  // namespace

// ------------------------------------------------------------------------------------------

MovingAiMap parseMovingAiMap(const std::string& text, const std::string& name) {
  MovingAiMap m;
  m.name = baseName(name);
  const std::vector<std::string> lines = splitLines(text);
  std::size_t li = 0;
  bool have_type = false, have_w = false, have_h = false;
  // Header: "type octile", "height H", "width W" (in any order), then "map".
  for (;; ++li) {
    if (li >= lines.size())
      throw InputError(name, lineWhere(lines.empty() ? 0 : lines.size() - 1),
                       "file ends before the 'map' line that starts the grid");
    if (isBlank(lines[li])) continue;
    const std::vector<std::string> tok = splitWhitespace(lines[li]);
    if (tok[0] == "map") {
      if (tok.size() != 1)
        throw InputError(name, lineWhere(li),
                         "the 'map' line must stand alone, got " + shown(lines[li]));
      break;
    }
    if (tok.size() != 2)
      throw InputError(
          name, lineWhere(li),
          "expected a header line 'type octile', 'height H', 'width W' or 'map', got " +
              shown(lines[li]));
    if (tok[0] == "type") {
      if (tok[1] != "octile")
        throw InputError(name, lineWhere(li), "map type must be 'octile', got " + shown(tok[1]));
      m.type = tok[1];
      have_type = true;
    } else if (tok[0] == "height" || tok[0] == "width") {
      int v = 0;
      if (!parseInt(tok[1], v) || v <= 0)
        throw InputError(name, lineWhere(li),
                         tok[0] + " must be a positive integer, got " + shown(tok[1]));
      if (tok[0] == "height") {
        m.height = v;
        have_h = true;
      } else {
        m.width = v;
        have_w = true;
      }
    } else {
      throw InputError(name, lineWhere(li), "unknown header key " + shown(tok[0]) +
                                                " (expected type, height, width or map)");
    }
  }
  if (!have_type) throw InputError(name, lineWhere(li), "header lacks 'type octile' before 'map'");
  if (!have_h) throw InputError(name, lineWhere(li), "header lacks 'height H' before 'map'");
  if (!have_w) throw InputError(name, lineWhere(li), "header lacks 'width W' before 'map'");
  ++li;  // past "map"

  const std::size_t first_row_line = li;
  // Rows: exactly `height` lines of exactly `width` characters; trailing blank lines allowed.
  const std::size_t available = lines.size() > first_row_line ? lines.size() - first_row_line : 0;
  if (available < static_cast<std::size_t>(m.height)) {
    // Count real rows (ignoring a trailing blank line) for the message.
    throw InputError(name, lineWhere(lines.size() > 0 ? lines.size() - 1 : 0),
                     "file has " + std::to_string(available) + " map rows, header says height " +
                         std::to_string(m.height));
  }
  m.rows.reserve(static_cast<std::size_t>(m.height));
  for (int r = 0; r < m.height; ++r) {
    const std::size_t idx = first_row_line + static_cast<std::size_t>(r);
    const std::string& row = lines[idx];
    if (row.size() != static_cast<std::size_t>(m.width))
      throw InputError(name, lineWhere(idx),
                       "map row " + std::to_string(r) + " has length " +
                           std::to_string(row.size()) + ", expected " + std::to_string(m.width) +
                           " (header width)");
    m.rows.push_back(row);
  }
  for (std::size_t idx = first_row_line + static_cast<std::size_t>(m.height); idx < lines.size();
       ++idx) {
    if (!isBlank(lines[idx]))
      throw InputError(name, lineWhere(idx),
                       "more map rows than the header's height " + std::to_string(m.height) +
                           " (extra row of length " + std::to_string(lines[idx].size()) + ")");
  }

  GridInfo info;
  info.width = m.width;
  info.height = m.height;
  info.resolution = 1.0;
  OccupancyGrid grid(info, occupancy::kOccupied);
  for (int fy = 0; fy < m.height; ++fy) {
    const std::string& row = m.rows[static_cast<std::size_t>(fy)];
    const int gy = m.height - 1 - fy;
    for (int x = 0; x < m.width; ++x)
      grid(x, gy) = MovingAiMap::passable(row[static_cast<std::size_t>(x)]) ? occupancy::kFree
                                                                             : occupancy::kOccupied;
  }
  m.grid = std::move(grid);
  return m;
}

MovingAiMap loadMovingAiMap(const std::string& path) {
  return parseMovingAiMap(detail::readWholeFile(path, "MovingAI map file"), path);
}

// ------------------------------------------------------------------------------------------

bool Scenario::lengthMatches(double length) const {
  if (!std::isfinite(length) || !std::isfinite(optimal_length)) return false;
  const double v = std::fabs(optimal_length);
  const int d = std::max(0, std::min(decimals, 300));
  double tol = 0.0;
  if (d >= 8) {
    // Newer files: fixed 8 decimals. Half a unit of the last digit, or 1e-6 relative.
    tol = std::max(0.5 * std::pow(10.0, -d), 1e-6 * v);
  } else {
    // Older files: %g with 6 significant digits (trailing zeros dropped: "2", "3892.6"), from
    // lengths summed in single precision. Values on a rounding tie come out one unit low
    // (den520d line 588 prints 235.764 for 235.764502 = 100 + 96 sqrt 2), and long ones are
    // off by a little more than half a unit (maze512-4-0 line 7905: 3166.91 for 3166.915006).
    // Hence 0.005 absolute, as ../shared/maps/SOURCES.md says, or half a unit of the 6th
    // significant digit (lengths of 10,000 and more), plus 1e-6 relative for the summing.
    double unit = std::pow(10.0, -d);
    if (v > 0.0) {
      const int exponent = static_cast<int>(std::floor(std::log10(v)));
      if (d + exponent + 1 < 6) unit = std::pow(10.0, exponent - 5);
    }
    tol = std::max(0.005, 0.5 * unit) + 1e-6 * v;
  }
  // a hair more for the double rounding of both numbers
  return std::fabs(length - optimal_length) <= tol * (1.0 + 1e-9) + 1e-12;
}

ScenarioFile parseScenarios(const std::string& text, const std::string& name,
                            const MovingAiMap* map) {
  ScenarioFile f;
  f.name = baseName(name);
  const std::vector<std::string> lines = splitLines(text);
  std::size_t li = 0;
  while (li < lines.size() && isBlank(lines[li])) ++li;
  if (li >= lines.size())
    throw InputError(name, "line 1", "empty scenario file (expected 'version 1')");
  {
    const std::vector<std::string> tok = splitWhitespace(lines[li]);
    double v = 0.0;
    if (tok.size() != 2 || tok[0] != "version" || !parseDouble(tok[1], v))
      throw InputError(name, lineWhere(li),
                       "expected a 'version 1' or 'version 1.0' header, got " + shown(lines[li]));
    f.version = tok[1];
  }
  for (++li; li < lines.size(); ++li) {
    const std::string& line = lines[li];
    if (isBlank(line)) continue;
    // Tab separated; the map column may hold spaces, so split on tabs first.
    std::vector<std::string> col;
    {
      std::size_t start = 0;
      while (true) {
        const std::size_t tab = line.find('\t', start);
        col.push_back(
            line.substr(start, tab == std::string::npos ? std::string::npos : tab - start));
        if (tab == std::string::npos) break;
        start = tab + 1;
      }
      while (!col.empty() && col.back().empty()) col.pop_back();  // trailing tabs
      if (col.size() != 9) col = splitWhitespace(line);             // space separated variant
    }
    if (col.size() != 9)
      throw InputError(name, lineWhere(li),
                       "expected 9 tab-separated columns (bucket, map, width, height, start x, "
                       "start y, goal x, goal y, optimal length), got " +
                           std::to_string(col.size()) + ": " + shown(line));
    Scenario s;
    s.line = static_cast<int>(li + 1);
    static const char* kIntNames[9] = {"bucket", "", "map width", "map height", "start x",
                                       "start y", "goal x", "goal y", ""};
    int* ints[9] = {&s.bucket, nullptr, &s.map_width, &s.map_height, &s.start_x,
                    &s.start_y, &s.goal_x, &s.goal_y, nullptr};
    for (int c = 0; c < 9; ++c) {
      if (!ints[c]) continue;
      if (!parseInt(col[c], *ints[c]))
        throw InputError(name, lineWhere(li),
                         std::string(kIntNames[c]) + " (column " + std::to_string(c + 1) +
                             ") must be an integer, got " + shown(col[c]));
    }
    s.map = baseName(col[1]);
    if (s.map.empty()) throw InputError(name, lineWhere(li), "map column is empty");
    if (!parseDouble(col[8], s.optimal_length) || !std::isfinite(s.optimal_length) ||
        s.optimal_length < 0.0)
      throw InputError(
          name, lineWhere(li),
          "optimal length (column 9) must be a finite number >= 0, got " + shown(col[8]));
    {
      const std::string& l = col[8];
      const std::size_t dot = l.find('.');
      const std::size_t exp = l.find_first_of("eE");
      if (dot == std::string::npos)
        s.decimals = 0;
      else
        s.decimals = static_cast<int>((exp == std::string::npos ? l.size() : exp) - dot - 1);
      if (exp != std::string::npos) {
        int e = 0;
        if (parseInt(l.substr(exp + 1), e)) s.decimals = std::max(0, std::min(400, s.decimals - e));
      }
    }
    if (s.map_width <= 0 || s.map_height <= 0)
      throw InputError(name, lineWhere(li),
                       "map size must be positive, got " + std::to_string(s.map_width) + " x " +
                           std::to_string(s.map_height));
    auto inside = [&](int x, int y) {
      return x >= 0 && y >= 0 && x < s.map_width && y < s.map_height;
    };
    if (!inside(s.start_x, s.start_y))
      throw InputError(name, lineWhere(li),
                       "start (" + std::to_string(s.start_x) + ", " + std::to_string(s.start_y) +
                           ") lies outside the map's " + std::to_string(s.map_width) + " x " +
                           std::to_string(s.map_height));
    if (!inside(s.goal_x, s.goal_y))
      throw InputError(name, lineWhere(li),
                       "goal (" + std::to_string(s.goal_x) + ", " + std::to_string(s.goal_y) +
                           ") lies outside the map's " + std::to_string(s.map_width) + " x " +
                           std::to_string(s.map_height));
    if (map) {
      if (s.map != map->name)
        throw InputError(name, lineWhere(li),
                         "scenario names map " + shown(col[1]) + ", expected '" + map->name + "'");
      if (s.map_width != map->width || s.map_height != map->height)
        throw InputError(name, lineWhere(li),
                         "scenario gives map size " + std::to_string(s.map_width) + " x " +
                             std::to_string(s.map_height) + ", but " + map->name + " is " +
                             std::to_string(map->width) + " x " + std::to_string(map->height));
      auto cellChar = [&](int x, int y) -> char {
        const std::size_t yy = static_cast<std::size_t>(y), xx = static_cast<std::size_t>(x);
        return yy < map->rows.size() && xx < map->rows[yy].size() ? map->rows[yy][xx] : '@';
      };
      auto blocked = [&](int x, int y) { return !MovingAiMap::passable(cellChar(x, y)); };
      if (blocked(s.start_x, s.start_y))
        throw InputError(name, lineWhere(li),
                         "start (" + std::to_string(s.start_x) + ", " + std::to_string(s.start_y) +
                             ") is a blocked cell '" +
                             std::string(1, cellChar(s.start_x, s.start_y)) +
                             "' of " + map->name);
      if (blocked(s.goal_x, s.goal_y))
        throw InputError(name, lineWhere(li),
                         "goal (" + std::to_string(s.goal_x) + ", " + std::to_string(s.goal_y) +
                             ") is a blocked cell '" +
                             std::string(1, cellChar(s.goal_x, s.goal_y)) +
                             "' of " + map->name);
    }
    f.scenarios.push_back(std::move(s));
  }
  return f;
}

ScenarioFile loadScenarios(const std::string& path, const MovingAiMap* map) {
  return parseScenarios(detail::readWholeFile(path, "MovingAI scenario file"), path, map);
}

}  // namespace harmonic_nav
