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
#pragma once

#include <memory>
#include <mutex>
#include <string>

#include <boost/thread/recursive_mutex.hpp>
#include <dynamic_reconfigure/server.h>
#include <geometry_msgs/PoseStamped.h>
#include <harmonic_nav/GlobalPlannerConfig.h>
#include <nav_msgs/GetPlan.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "harmonic_nav/core/cspace.hpp"
#include "harmonic_nav/core/navigation/global_plan.hpp"

namespace harmonic_nav_ros {

/// ~planner (dijkstra | astar | distance_transform | path_transform | wavefront | voronoi),
/// ~default_tolerance, ~alpha, ~influence_distance (path transform); then validate().
void readParams(const ros::NodeHandle& nh, harmonic_nav::navigation::GlobalPlannerOptions& o);
/// ~robot_radius, ~cspace_tolerance, ~occupied_threshold, ~unknown (free | obstacle | unknown),
/// ~inflation_radius; then validate().
void readParams(const ros::NodeHandle& nh, harmonic_nav::CSpaceOptions& o);

class GlobalPlannerNode {
 public:
  GlobalPlannerNode(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  void onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg);
  void onGoal(const geometry_msgs::PoseStamped::ConstPtr& msg);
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
  ros::Subscriber map_sub_, goal_sub_;
  ros::Publisher plan_pub_, potential_pub_;
  ros::ServiceServer make_plan_srv_;
};

}  // namespace harmonic_nav_ros
