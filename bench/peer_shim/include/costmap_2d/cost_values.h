// Shim (harmonic_nav bench, not ROS code): the costmap_2d cost constants the peer's A* uses
// (values as documented for costmap_2d).
#pragma once
namespace costmap_2d {
static const unsigned char NO_INFORMATION = 255;
static const unsigned char LETHAL_OBSTACLE = 254;
static const unsigned char INSCRIBED_INFLATED_OBSTACLE = 253;
static const unsigned char FREE_SPACE = 0;
}  // namespace costmap_2d
