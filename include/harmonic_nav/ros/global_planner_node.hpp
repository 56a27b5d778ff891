// The global_planner node: the core's navigation::GlobalPlanner (Dijkstra, A*, distance or path
// transform) on the whole C-space of the `map` topic. Plans to each goal the move_base server
// announces (`move_base/current_goal`) from the robot's pose (tf), publishes `~plan`
// (nav_msgs/Path), answers `~make_plan` (nav_msgs/GetPlan, tolerance 0 = default_tolerance) and
// publishes ~potential (nav_msgs/OccupancyGrid, navfn's: the cost to the goal from every cell,
// on the rank scale 0 .. 100, while someone listens), replans the last goal when the map changes,
// every 1/~planner_frequency s (0: never), and on a dynamic_reconfigure change
// (cfg/GlobalPlanner.cfg: planner, default_tolerance, alpha, influence_distance, planner_frequency,
// and the C-space's robot_radius, cspace_tolerance, inflation_radius, which rebuild the C-space
// from the last map).
//
// Its obstacle layer (move_base's global costmap's): the laser's `scan` (use_scan, default true)
// enters the core's navigation::HitLayer, the one the local window keeps (hits grown by
// hit_radius, freed along the beams that pass through them, scan_clearing, and after
// hit_lifetime), and every plan is made on the C-space with those hits. When new hits fall on
// the last plan, the goal is replanned at once (at most every 0.25 s); so is it when the local
// planner asks (`move_base/global_replan`, std_msgs/Empty: its window found the plan blocked).
// `move_base/costmaps_cleared` (geometry_msgs/PolygonStamped: all, or outside the square of its
// corners) clears the hits as the local planner's clear_costmaps and clearing recoveries did.
// `~costmap` (nav_msgs/OccupancyGrid on costmap_2d's scale, harmonic_nav/ros/costmap.hpp) shows
// what it plans on: the C-space's costs with the hits, at 2 Hz while it changes.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <boost/thread/recursive_mutex.hpp>
#include <dynamic_reconfigure/server.h>
#include <geometry_msgs/PolygonStamped.h>
#include <geometry_msgs/PoseStamped.h>
#include <harmonic_nav/GlobalPlannerConfig.h>
#include <nav_msgs/GetPlan.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/Empty.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "harmonic_nav/core/cspace.hpp"
#include "harmonic_nav/core/navigation/global_plan.hpp"
#include "harmonic_nav/core/navigation/hit_layer.hpp"

namespace harmonic_nav_ros {

/// ~planner (dijkstra | astar | distance_transform | path_transform | wavefront | voronoi),
/// ~default_tolerance, ~alpha, ~influence_distance (path transform); then validate().
void readParams(const ros::NodeHandle& nh, harmonic_nav::navigation::GlobalPlannerOptions& o);
/// ~robot_radius, ~cspace_tolerance, ~occupied_threshold, ~unknown (free | obstacle | unknown),
/// ~inflation_radius; then validate().
void readParams(const ros::NodeHandle& nh, harmonic_nav::CSpaceOptions& o);
/// ~hit_lifetime, ~hit_radius, ~scan_clearing (the local planner's names); then validate().
void readParams(const ros::NodeHandle& nh, harmonic_nav::navigation::HitLayerOptions& o);

class GlobalPlannerNode {
 public:
  GlobalPlannerNode(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  void onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg);
  void onGoal(const geometry_msgs::PoseStamped::ConstPtr& msg);
  /// The obstacle layer: the scan's hits entered, its beams clearing; a replan when new hits
  /// block the last plan.
  void onScan(const sensor_msgs::LaserScan::ConstPtr& msg);
  void onReplanRequest(const std_msgs::Empty::ConstPtr&);
  /// The local planner cleared its hits (clear_costmaps, a clearing recovery): the same here.
  void onCleared(const geometry_msgs::PolygonStamped::ConstPtr& msg);
  /// The planner's mask from the C-space with the hits, when they changed (mutex_ held).
  void applyHitsLocked();
  /// A new planner or map (mutex_ held): the hits on `cs`, the planner to plan with them.
  void resetHitsLocked(const harmonic_nav::CSpace& cs, bool keep_hits);
  void onCostmapTimer(const ros::WallTimerEvent&);
  bool onMakePlan(nav_msgs::GetPlan::Request& req, nav_msgs::GetPlan::Response& res);
  bool robotPose(harmonic_nav::Pose2D& pose, std::string& error);
  bool toGlobal(const geometry_msgs::PoseStamped& in, harmonic_nav::Pose2D& out,
                std::string& error);
  void planAndPublish();
  /// ~potential (navfn's): the Dijkstra cost to the plan's goal from every cell (mutex_ held).
  void publishPotentialLocked(const harmonic_nav::navigation::GlobalPlanResult& r,
                              const harmonic_nav::Pose2D& goal);
  void onReconfigure(harmonic_nav::GlobalPlannerConfig& config, std::uint32_t level);
  void onReplanTimer(const ros::TimerEvent&);
  void setPlannerFrequency(double hz);
  /// The run-time tunables of cfg/GlobalPlanner.cfg as they are in force now.
  void currentConfig(harmonic_nav::GlobalPlannerConfig& c) const;

  ros::NodeHandle nh_, pnh_;
  harmonic_nav::navigation::GlobalPlannerOptions options_;
  harmonic_nav::CSpaceOptions cspace_options_;
  std::string global_frame_ = "map", robot_base_frame_ = "base_link";
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener listener_;
  std::mutex mutex_;
  std::unique_ptr<harmonic_nav::navigation::GlobalPlanner> planner_;
  bool has_goal_ = false;
  harmonic_nav::Pose2D goal_;
  nav_msgs::OccupancyGrid::ConstPtr last_map_;  ///< to rebuild the C-space on a reconfigure
  double planner_frequency_ = 0.0;              ///< [Hz] periodic replanning, 0 = off
  ros::Timer replan_timer_;
  boost::recursive_mutex reconfigure_mutex_;  ///< the server's, so that updateConfig() is safe
  std::unique_ptr<dynamic_reconfigure::Server<harmonic_nav::GlobalPlannerConfig>> reconfigure_;
  // The obstacle layer (use_scan): the hits, whether the planner's mask lags them, the cells of
  // the last plan (to see when new hits block it), the costmap's version last published.
  bool use_scan_ = true;
  harmonic_nav::navigation::HitLayer hits_;
  bool hits_dirty_ = false;
  harmonic_nav::Grid<std::uint8_t> plan_cells_;  // 1 on the cells of the last plan
  bool plan_blocked_ = false;                    // new hits on it, not replanned yet
  double last_blocked_replan_ = -1e9;            // [s] since start_
  std::uint64_t costmap_version_ = ~std::uint64_t{0};
  ros::WallTime start_;
  ros::WallTimer costmap_timer_;
  ros::Subscriber map_sub_, goal_sub_, scan_sub_, replan_sub_, cleared_sub_;
  ros::Publisher plan_pub_, potential_pub_, costmap_pub_;
  ros::ServiceServer make_plan_srv_;
};

}  // namespace harmonic_nav_ros
