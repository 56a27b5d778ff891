// Sphere worlds (fields/navigation_function.hpp) read from a small YAML file:
//
//   boundary: {centre: [0, 0], radius: 10}      # the workspace disc [m]
//   obstacles:                                  # disjoint discs strictly inside it
//     - {centre: [3, 1], radius: 1.5}
//     - {centre: [-4, 2], radius: 1}
//   start: [-8, 0]                              # optional [m]
//   goal: [7, 0]                                # optional [m]
//
// yaml-cpp stays behind src/core/sphere_world_io.cpp. Errors are InputError naming the file,
// the key (and line) and the bad value.
#pragma once

#include <optional>
#include <string>

#include "harmonic_nav/core/error.hpp"
#include "harmonic_nav/core/fields/navigation_function.hpp"

namespace harmonic_nav {
namespace fields {

struct SphereWorldFile {
  SphereWorld world;
  std::optional<Vec2> start, goal;
};

/// Parses the YAML text (`name` is used in errors); validates the world.
SphereWorldFile parseSphereWorld(const std::string& text,
                                 const std::string& name = "<sphere world>");
/// Reads and parses a file.
SphereWorldFile loadSphereWorld(const std::string& path);

}  // namespace fields
}  // namespace harmonic_nav
