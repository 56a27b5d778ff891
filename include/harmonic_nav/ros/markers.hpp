// rviz messages the nodes publish, built by pure functions (no node, no master): the local
// planner's window outline, gradient arrows and potential grid, the simulator's footprint and
// obstacle markers. Tested in test/ros/test_markers.cpp.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <geometry_msgs/Point.h>
#include <geometry_msgs/PolygonStamped.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/time.h>
#include <std_msgs/ColorRGBA.h>
#include <std_msgs/Header.h>
#include <visualization_msgs/Marker.h>
#include <visualization_msgs/MarkerArray.h>

#include "harmonic_nav/core/grid.hpp"
#include "harmonic_nav/core/sim/obstacles.hpp"

namespace harmonic_nav_ros {

std_msgs::ColorRGBA rgba(float r, float g, float b, float a = 1.0f);

/// A LINE_STRIP through `points` (closed: back to the first), `width` [m] wide.
visualization_msgs::Marker lineStrip(const std_msgs::Header& header, const std::string& ns, int id,
                                     const std::vector<geometry_msgs::Point>& points, double width,
                                     const std_msgs::ColorRGBA& colour, bool closed);

/// The outline of a grid's extent (the local window): 5 points, closed.
visualization_msgs::Marker windowOutline(const harmonic_nav::GridInfo& window,
                                         const std_msgs::Header& header);

/// The footprint as a frame-locked closed line in its own frame (rviz's Polygon display places a
/// message once, where its frame was when it came; a frame-locked marker follows base_link), with
/// a line from the front point (`front` [m] ahead) back to the centre showing the heading.
visualization_msgs::Marker footprintMarker(const geometry_msgs::PolygonStamped& footprint,
                                           double front);

/// The simulator's moving obstacles: a closed line per polygon, a cylinder per disc; a DELETEALL
/// first when `clear_first` (fewer obstacles than were shown).
visualization_msgs::MarkerArray obstacleMarkers(
    const std::vector<harmonic_nav::sim::MovingObstacle>& obstacles, const std_msgs::Header& header,
    bool clear_first);

/// -log u of the window as an OccupancyGrid on the rank scale (harmonic_nav::rankScale): 0 at
/// the goal (log u = 0) .. 100 the farthest reached cell; -1 where the field does not reach.
nav_msgs::OccupancyGrid potentialGrid(const harmonic_nav::Grid<double>& log_u,
                                      const std::string& frame_id, const ros::Time& stamp);

/// Arrows of the descent direction `direction(x, y)` [unit vector, map frame] from the centre of
/// every `spacing`-th cell where the field reaches (log u > -inf), 0.7 * spacing cells long,
/// after a DELETEALL of the namespace "gradient". A zero direction draws no arrow.
visualization_msgs::MarkerArray gradientArrows(
    const harmonic_nav::Grid<double>& log_u, int spacing, const std_msgs::Header& header,
    const std::function<geometry_msgs::Point(double x, double y)>& direction);

}  // namespace harmonic_nav_ros
