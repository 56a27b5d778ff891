// The body of every node's main(): run it, and on an exception end with exit status 1 and the
// message as a FATAL log line (console and /rosout).
#pragma once

#include <exception>
#include <string>

#include <ros/node_handle.h>
#include <ros/console.h>

#include "harmonic_nav/ros/params.hpp"

namespace harmonic_nav_ros {

/// Calls `body` (which builds the node and spins). The NodeHandle held here keeps roscpp up while
/// the exception is reported: when the node's own handles are destroyed, ros::shutdown() also
/// shuts rosconsole down, and the FATAL line would be lost (a node with a bad parameter used to
/// exit 1 without a word). `node` names the node in the message.
template <class Body>
int runNode(const std::string& node, Body&& body) {
  ros::NodeHandle keep_alive;
  try {
    body();
  } catch (const std::exception& e) {
    ROS_FATAL_STREAM(node << ": " << e.what());
    return 1;
  }
  return 0;
}

}  // namespace harmonic_nav_ros
