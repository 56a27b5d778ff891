// Shim (harmonic_nav bench, not ROS code): the ROS logging macros used by the peer's planner
// sources, as no-ops, so navfn.cpp and global_planner's expanders compile without ROS.
#pragma once
// Real ROS headers bring <algorithm> and <cstring> in transitively; the peer relies on that.
#include <algorithm>
#include <cstring>
#define ROS_DEBUG(...) ((void)0)
#define ROS_INFO(...) ((void)0)
#define ROS_WARN(...) ((void)0)
#define ROS_ERROR(...) ((void)0)
