#include "harmonic_nav/core/fields/sphere_world_io.hpp"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <sstream>

namespace harmonic_nav {
namespace fields {

namespace {

std::string where(const std::string& key, const YAML::Node& node) {
  std::string w = "key '" + key + "'";
  const YAML::Mark m = node.Mark();
  if (m.line >= 0) w += " (line " + std::to_string(m.line + 1) + ")";
  return w;
}

std::string text(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a sequence";
  if (node.IsMap()) return "a mapping";
  return "nothing";
}

double number(const YAML::Node& node, const std::string& key, const std::string& name) {
  double v = 0.0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, v) || !std::isfinite(v))
    throw InputError(name, where(key, node), "expected a finite number, got " + text(node));
  return v;
}

Vec2 point(const YAML::Node& node, const std::string& key, const std::string& name) {
  if (!node.IsSequence() || node.size() != 2)
    throw InputError(name, where(key, node), "expected [x, y] in metres, got " + text(node));
  return Vec2(number(node[0], key, name), number(node[1], key, name));
}

Sphere sphere(const YAML::Node& node, const std::string& key, const std::string& name) {
  if (!node.IsMap())
    throw InputError(name, where(key, node),
                     "expected {centre: [x, y], radius: r}, got " + text(node));
  for (const auto& kv : node) {
    const std::string k = kv.first.as<std::string>();
    if (k != "centre" && k != "center" && k != "radius")
      throw InputError(name, where(key + "." + k, kv.first),
                       "unknown key (expected centre and radius)");
  }
  const YAML::Node c = node["centre"] ? node["centre"] : node["center"];
  if (!c) throw InputError(name, where(key, node), "missing centre: [x, y]");
  if (!node["radius"]) throw InputError(name, where(key, node), "missing radius");
  Sphere s{point(c, key + ".centre", name), number(node["radius"], key + ".radius", name)};
  if (!(s.radius > 0.0))
    throw InputError(name, where(key + ".radius", node["radius"]),
                     "must be > 0 [m], got " + text(node["radius"]));
  return s;
}

}  // namespace

SphereWorldFile parseSphereWorld(const std::string& content, const std::string& name) {
  YAML::Node doc;
  try {
    doc = YAML::Load(content);
  } catch (const YAML::Exception& e) {
    throw InputError(name, e.mark.line >= 0 ? "line " + std::to_string(e.mark.line + 1) : "",
                     "not valid YAML: " + e.msg);
  }
  if (!doc.IsMap())
    throw InputError(name, "",
                     "not a sphere world: expected a mapping with boundary and obstacles");
  SphereWorldFile f;
  try {
    for (const auto& kv : doc) {
      const std::string k = kv.first.as<std::string>();
      if (k != "boundary" && k != "obstacles" && k != "start" && k != "goal")
        throw InputError(name, where(k, kv.first),
                         "unknown key (expected boundary, obstacles, start, goal)");
    }
    if (!doc["boundary"])
      throw InputError(name, "key 'boundary'", "missing: {centre: [x, y], radius: r}");
    f.world.boundary = sphere(doc["boundary"], "boundary", name);
    if (const YAML::Node obs = doc["obstacles"]) {
      if (!obs.IsSequence() && !obs.IsNull())
        throw InputError(name, where("obstacles", obs),
                         "expected a sequence of {centre, radius}, got " + text(obs));
      for (std::size_t i = 0; obs.IsSequence() && i < obs.size(); ++i)
        f.world.obstacles.push_back(sphere(obs[i], "obstacles[" + std::to_string(i) + "]", name));
    }
    if (doc["start"]) f.start = point(doc["start"], "start", name);
    if (doc["goal"]) f.goal = point(doc["goal"], "goal", name);
  } catch (const YAML::Exception& e) {
    throw InputError(name, e.mark.line >= 0 ? "line " + std::to_string(e.mark.line + 1) : "",
                     e.msg);
  }
  try {
    f.world.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError(name, "", e.what());
  }
  return f;
}

SphereWorldFile loadSphereWorld(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open the sphere world file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseSphereWorld(ss.str(), path);
}

}  // namespace fields
}  // namespace harmonic_nav
