#include "cli.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>

namespace harmonic_nav {
namespace cli {

namespace {
std::vector<PlannerEntry>& plannerRegistry() {
  static std::vector<PlannerEntry> r;
  return r;
}
std::vector<ModeEntry>& modeRegistry() {
  static std::vector<ModeEntry> r;
  return r;
}
}  // namespace

void registerPlanner(PlannerEntry entry) { plannerRegistry().push_back(std::move(entry)); }
void registerMode(ModeEntry entry) { modeRegistry().push_back(std::move(entry)); }
const std::vector<PlannerEntry>& planners() { return plannerRegistry(); }
const std::vector<ModeEntry>& modes() { return modeRegistry(); }

std::string showDefault(double v) {
  std::ostringstream os;
  os << v;  // %g: 0.55, 1e-06, 20000
  return os.str();
}

double Args::getDouble(const std::string& key, double fallback) const {
  auto it = values_.find(key);
  if (it == values_.end()) return fallback;
  const char* s = it->second.c_str();
  char* end = nullptr;
  const double v = std::strtod(s, &end);
  if (end == s || *end != '\0' || !std::isfinite(v))
    throw UsageError("--" + key + " expects a number, got '" + it->second + "'");
  return v;
}

int Args::getInt(const std::string& key, int fallback) const {
  auto it = values_.find(key);
  if (it == values_.end()) return fallback;
  const char* s = it->second.c_str();
  char* end = nullptr;
  const long v = std::strtol(s, &end, 10);
  if (end == s || *end != '\0' || v < -2147483647L || v > 2147483647L)
    throw UsageError("--" + key + " expects an integer, got '" + it->second + "'");
  return static_cast<int>(v);
}

std::vector<double> parseNumberList(const std::string& text, const std::string& what) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const char* s = item.c_str();
    char* end = nullptr;
    const double v = std::strtod(s, &end);
    if (item.empty() || end == s || *end != '\0' || !std::isfinite(v))
      throw UsageError(what + " expects numbers separated by commas (X,Y or X,Y,YAW), got '" +
                       text + "'");
    out.push_back(v);
  }
  if (!text.empty() && text.back() == ',')
    throw UsageError(what + " has a trailing comma: '" + text + "'");
  return out;
}

double pathLength(const std::vector<Pose2D>& path) {
  double len = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i)
    len += std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y);
  return len;
}

}  // namespace cli
}  // namespace harmonic_nav
