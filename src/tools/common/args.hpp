// Option values of the offline tools (harmonic_nav_dynamic, harmonic_nav_swarm,
// harmonic_nav_team): each parse names the option and the value it refuses, as a UsageError (the
// tools exit 2 on it).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace harmonic_nav {
namespace tools {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A finite number, the whole of `v`.
inline double parseDouble(const std::string& key, const std::string& v) {
  std::size_t used = 0;
  double d = 0.0;
  try {
    d = std::stod(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v.size() || !std::isfinite(d))
    throw UsageError("--" + key + ": not a number: '" + v + "'");
  return d;
}

/// An integer in [lo, hi], the whole of `v`.
inline long parseInt(const std::string& key, const std::string& v, long lo, long hi) {
  std::size_t used = 0;
  long d = 0;
  try {
    d = std::stol(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v.size() || d < lo || d > hi)
    throw UsageError("--" + key + ": expected an integer in " + std::to_string(lo) + ".." +
                     std::to_string(hi) + " (got '" + v + "')");
  return d;
}

/// "on" or "off".
inline bool parseOnOff(const std::string& key, const std::string& v) {
  if (v == "on") return true;
  if (v == "off") return false;
  throw UsageError("--" + key + ": expected on or off (got '" + v + "')");
}

/// "X,Y" as two finite numbers.
inline std::pair<double, double> parseXY(const std::string& key, const std::string& v) {
  const auto c = v.find(',');
  if (c == std::string::npos) throw UsageError("--" + key + ": expected X,Y (got '" + v + "')");
  return {parseDouble(key, v.substr(0, c)), parseDouble(key, v.substr(c + 1))};
}

/// The "--key value" pairs of argv, each key one of `known`; false when --help or -h asks for the
/// usage instead. Refuses a bare argument, an unknown option and an option without its value.
inline bool parseKeyValues(int argc, char** argv, const std::vector<std::string>& known,
                           std::map<std::string, std::string>& opt) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") return false;
    if (a.rfind("--", 0) != 0) throw UsageError("unexpected argument '" + a + "'");
    const std::string key = a.substr(2);
    if (std::find(known.begin(), known.end(), key) == known.end())
      throw UsageError("unknown option " + a);
    if (i + 1 >= argc) throw UsageError(a + " needs a value");
    opt[key] = argv[++i];
  }
  return true;
}

}  // namespace tools
}  // namespace harmonic_nav
