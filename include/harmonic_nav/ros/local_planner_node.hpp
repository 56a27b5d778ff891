// The local_planner node's controller: the core's navigation::LocalWindow (harmonic field in a
// window around the robot, recentred near its edge, the global sub-goal on its border, laser
// hits entered as they arrive) as a GoalController of the MoveBaseServer. The solver runs in a
// thread of its own, continuously and anytime (budget solve_budget_ms per call); the move_base
// control loop (controller_frequency) asks for the steering command at the robot's pose.
// Publishes ~potential (nav_msgs/OccupancyGrid, rank scale 0..100 over the window's log u),
// ~local_plan and ~global_plan (nav_msgs/Path) and ~window (visualization_msgs/Marker, the
// outline) at visualization_rate, and the solver's state on /diagnostics (`<node>: harmonic
// window`: status, iterations, residual, descent certificate, laser-hit cells) at the same rate.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "harmonic_nav/core/cspace.hpp"
#include "harmonic_nav/core/navigation/local_window.hpp"
#include "harmonic_nav/ros/move_base_server.hpp"

namespace harmonic_nav_ros {

/// window_size, window_resolution, recentre_margin, xy_goal_tolerance, yaw_goal_tolerance,
/// lookahead, progress_distance, progress_timeout, heading_gain, turn_in_place_angle,
/// slowdown_distance, min_vel_theta, hit_lifetime, the kinematic limits (max_vel_x, max_vel_theta, acc_lim_*),
/// solver_method, residual_tolerance; then validate().
void readParams(const ros::NodeHandle& nh, harmonic_nav::navigation::LocalWindowOptions& o);

struct HarmonicControllerOptions {
  double solve_budget_ms = 5.0;      ///< [ms] per solver call in the solver thread, > 0
  double visualization_rate = 2.0;   ///< [Hz] ~potential, ~local_plan, ~window; 0 = off
  bool use_scan = true;              ///< enter the laser's hits into the window
  std::string global_frame = "map";
  void validate() const;
};
/// solve_budget_ms, visualization_rate, use_scan, global_frame.
void readParams(const ros::NodeHandle& nh, HarmonicControllerOptions& o);

class HarmonicController : public GoalController {
 public:
  HarmonicController(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~HarmonicController() override;
  std::string name() const override { return "harmonic local window"; }
  void setGoal(const harmonic_nav::Pose2D& goal) override;
  ControlStep update(const harmonic_nav::Pose2D& pose) override;

 private:
  void onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg);
  void onScan(const sensor_msgs::LaserScan::ConstPtr& msg);
  void solverLoop();
  void publishVisualization(const harmonic_nav::Pose2D& pose);

  ros::NodeHandle nh_, pnh_;
  harmonic_nav::navigation::LocalWindowOptions window_options_;
  harmonic_nav::CSpaceOptions cspace_options_;
  HarmonicControllerOptions options_;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener listener_;
  std::mutex mutex_;
  std::unique_ptr<harmonic_nav::navigation::LocalWindow> window_;
  bool goal_pending_ = false;
  harmonic_nav::Pose2D goal_;
  ros::WallTime start_, last_update_, last_viz_;
  std::atomic<bool> running_{true};
  std::thread solver_thread_;
  ros::Subscriber map_sub_, scan_sub_;
  ros::Publisher potential_pub_, local_plan_pub_, global_plan_pub_, window_pub_, diag_pub_;
};

}  // namespace harmonic_nav_ros
