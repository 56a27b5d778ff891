// The local_planner node's controller: the core's navigation::LocalWindow (harmonic field in a
// window around the robot, recentred near its edge, the global sub-goal on its border, laser
// hits entered as they arrive) as a GoalController of the MoveBaseServer. The solver runs in a
// thread of its own, continuously and anytime (budget solve_budget_ms per call); the move_base
// control loop (controller_frequency) asks for the steering command at the robot's pose.
//
// Steering (issue 7): `steering_law` (steepest | newton), `approach` (the goal's yaw is the
// required approach heading, seed 000's strategy), `bias` (none | N ... NW | left | right), and
// `~task_command` (std_msgs/String, "goto X,Y[,YAW_DEG] [DIRECTION] [SPEED]", parsed by
// steering::parseTaskCommand) which starts a move_base goal of its own in-process (goal id
// "task_command_N", through the server's GoalSubmitter) with that goal's approach / bias / speed;
// `~task_status` (std_msgs/String) says "accepted: ..." or "rejected: <reason>".
//
// Publishes ~potential (nav_msgs/OccupancyGrid, rank scale 0..100 over the window's log u),
// ~local_plan and ~global_plan (nav_msgs/Path), ~window (visualization_msgs/Marker, the
// outline) and ~gradient (visualization_msgs/MarkerArray, sub-sampled arrows of the descent
// direction) at visualization_rate, and the window's state on /diagnostics (`<node>: harmonic
// window`: solver status, iterations, residual, descent certificate, laser-hit cells, steering,
// and the latency from a laser hit to the first cmd_vel computed on a field that contains it).
// Run-time tunables: dynamic_reconfigure cfg/LocalPlanner.cfg on the private namespace.
//
// move_base's own interface on the private namespace (src/ros/local_planner_move_base.cpp):
// `~make_plan` (nav_msgs/GetPlan: Dijkstra on the C-space with the laser hits, the request's
// tolerance, an empty start frame = the robot's pose), `~clear_costmaps` (std_srvs/Empty: the
// laser hits), `~global_costmap/costmap` and `~local_costmap/costmap` (nav_msgs/OccupancyGrid on
// costmap_2d's value scale, harmonic_nav/ros/costmap.hpp) with their `costmap_updates`
// (map_msgs/OccupancyGridUpdate), `~global_replan` (std_msgs/Empty: with use_global_plan, the
// window found global_planner/plan blocked by laser hits), `~costmaps_cleared` (what
// clear_costmaps or a clearing recovery freed, for global_planner's layer), and `~recovery_status`
// (move_base_msgs/RecoveryStatus) for the recovery behaviours (core/navigation/recovery.hpp) run
// before a goal is aborted.
#pragma once

#include <atomic>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include <dynamic_reconfigure/server.h>
#include <harmonic_nav/LocalPlannerConfig.h>
#include <nav_msgs/GetPlan.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/String.h>
#include <std_srvs/Empty.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <boost/thread/recursive_mutex.hpp>

#include "harmonic_nav/core/cspace.hpp"
#include "harmonic_nav/core/navigation/global_plan.hpp"
#include "harmonic_nav/core/navigation/local_window.hpp"
#include "harmonic_nav/core/navigation/recovery.hpp"
#include "harmonic_nav/core/steering/approach.hpp"
#include "harmonic_nav/ros/move_base_server.hpp"

namespace harmonic_nav_ros {

/// window_size, window_resolution, recentre_margin, xy_goal_tolerance, yaw_goal_tolerance,
/// lookahead, progress_distance, progress_timeout, heading_gain, turn_in_place_angle,
/// slowdown_distance, min_vel_theta, hit_lifetime, hit_radius, scan_clearing, the kinematic limits
/// (max_vel_x, max_vel_theta, acc_lim_*), solver_method, residual_tolerance, steering_law,
/// newton_delta, approach, turning_radius, sensor_range, approach_clearance, cone_margin [rad],
/// approach_retries, bias; then validate().
void readParams(const ros::NodeHandle& nh, harmonic_nav::navigation::LocalWindowOptions& o);

struct HarmonicControllerOptions {
  double solve_budget_ms = 5.0;      ///< [ms] per solver call in the solver thread, > 0
  double visualization_rate = 2.0;   ///< [Hz] ~potential, ~local_plan, ~window, ~gradient; 0 = off
  int gradient_spacing = 4;          ///< [cells] between the ~gradient arrows, >= 1
  bool use_scan = true;              ///< enter the laser's hits into the window
  /// Follow global_planner/plan (when one for the current goal arrives and is valid) instead of
  /// the window's own Dijkstra path. When laser hits block it, the window replans itself (its
  /// Dijkstra with the hits, to keep going) and asks the global planner for a new plan
  /// (`~global_replan`), which it follows once it comes; false: the window's own path only.
  bool use_global_plan = true;
  std::string global_frame = "map";
  /// [Hz] ~global_costmap/costmap and ~local_costmap/costmap (and their updates) while someone
  /// listens, > 0 (costmap_2d's publish_frequency).
  double costmap_publish_frequency = 2.0;
  /// costmap_2d's always_send_full_costmap, per costmap (~global_costmap/..., ~local_costmap/...):
  /// a change goes out as the whole grid instead of a costmap_updates rectangle.
  bool global_always_send_full_costmap = false;
  bool local_always_send_full_costmap = false;
  /// [rad/s] the turn of a rotate_recovery (rotate_recovery's max_rotational_vel), > 0; the
  /// kinematic max_vel_theta caps it.
  double recovery_rotation_speed = 1.0;
  void validate() const;
};
/// solve_budget_ms, visualization_rate, gradient_spacing, use_scan, use_global_plan, global_frame,
/// costmap_publish_frequency, global_costmap/always_send_full_costmap,
/// local_costmap/always_send_full_costmap, recovery_rotation_speed.
void readParams(const ros::NodeHandle& nh, HarmonicControllerOptions& o);
/// move_base's recovery parameters: recovery_behavior_enabled, clearing_rotation_allowed,
/// conservative_reset_dist (3.0 m), planner_patience, controller_patience, max_planning_retries,
/// oscillation_timeout, oscillation_distance and the list `recovery_behaviors` ([{name, type}],
/// type clear_costmap_recovery/ClearCostmapRecovery or rotate_recovery/RotateRecovery, each
/// ClearCostmapRecovery's `~<name>/reset_distance`); `aggressive_reset_dist` is 4 x robot_radius
/// as move_base's (4 x circumscribed radius). Then validate().
void readParams(const ros::NodeHandle& nh, harmonic_nav::navigation::RecoveryOptions& o,
                double robot_radius);
/// move_base's parameters that harmonic_nav has no concept for (shutdown_costmaps,
/// allow_unknown, ...): each one set is accepted and named in one warning; returns their names.
std::vector<std::string> warnIgnoredMoveBaseParams(const ros::NodeHandle& nh);

/// Median and maximum of a sample window (for the latency figures).
struct LatencyStats {
  std::deque<double> samples;  ///< [ms], the last `capacity`
  std::size_t capacity = 1000;
  std::size_t total = 0;
  void add(double ms) {
    samples.push_back(ms);
    ++total;
    while (samples.size() > capacity) samples.pop_front();
  }
  double median() const;
  double max() const;
};

class HarmonicController : public GoalController {
 public:
  HarmonicController(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~HarmonicController() override;
  std::string name() const override { return "harmonic local window"; }
  void setGoal(const harmonic_nav::Pose2D& goal) override;
  void beginGoal(const harmonic_nav::Pose2D& goal, const geometry_msgs::PoseStamped& request,
                 const std::string& goal_id) override;
  ControlStep update(const harmonic_nav::Pose2D& pose) override;
  void setRobotFrame(const std::string& frame) override { robot_base_frame_ = frame; }
  std::string resultNote() const override;

 private:
  // move_base's interface (src/ros/local_planner_move_base.cpp).
  bool onMakePlan(nav_msgs::GetPlan::Request& req, nav_msgs::GetPlan::Response& res);
  bool onClearCostmaps(std_srvs::Empty::Request& req, std_srvs::Empty::Response& res);
  /// Both costmaps (mutex_ held); `force`: the whole grids, whoever listens.
  void publishCostmapsLocked(bool force);
  void onCostmapTimer(const ros::WallTimerEvent&);
  /// `~costmaps_cleared` (geometry_msgs/PolygonStamped): the laser hits were cleared, all of
  /// them (an empty polygon) or those outside the square kept (its corners), so that
  /// global_planner's obstacle layer clears the same.
  void publishCleared(const harmonic_nav::Pose2D* centre, double side);
  bool poseInGlobal(const geometry_msgs::PoseStamped& in, harmonic_nav::Pose2D& out,
                    std::string& error);
  /// The recovery behaviours around window_->step (mutex_ held): feeds the machine with the
  /// step, runs the behaviour it asks for, turns a failure into a retry until it says abort.
  /// Returns false when `out` is the whole answer of this cycle (no window step to steer by).
  bool recoveryStepLocked(const harmonic_nav::Pose2D& pose, double t, double dt,
                          harmonic_nav::navigation::NavStep& s, ControlStep& out);
  /// A new goal (mutex_ held): pending for the next control step, waits reset, window cancelled.
  void startGoalLocked(const harmonic_nav::Pose2D& goal);
  // What a task command changes for its own goal.
  struct TaskOverrides {
    bool active = false;
    harmonic_nav::steering::TaskCommand command;
  };
  void onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg);
  void onScan(const sensor_msgs::LaserScan::ConstPtr& msg);
  void onTaskCommand(const std_msgs::String::ConstPtr& msg);
  void onGlobalPlan(const nav_msgs::Path::ConstPtr& msg);
  void onReconfigure(harmonic_nav::LocalPlannerConfig& config, std::uint32_t level);
  void solverLoop();
  void publishVisualization(const harmonic_nav::Pose2D& pose);
  // base_options_ with the running goal's task overrides (mutex_ held).
  harmonic_nav::navigation::LocalWindowOptions goalOptions() const;

  ros::NodeHandle nh_, pnh_;
  harmonic_nav::navigation::LocalWindowOptions base_options_;  // parameters + reconfigure
  harmonic_nav::CSpaceOptions cspace_options_;
  HarmonicControllerOptions options_;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener listener_;
  std::mutex mutex_;
  std::unique_ptr<harmonic_nav::navigation::LocalWindow> window_;
  bool goal_pending_ = false;
  harmonic_nav::Pose2D goal_;
  TaskOverrides task_, pending_task_;
  std::string pending_task_id_;
  std::uint32_t task_count_ = 0;
  harmonic_nav::steering::ApproachPhase phase_ = harmonic_nav::steering::ApproachPhase::kNoBias;
  // Latency from a laser hit that changed the window to the first command on a field with it.
  bool hit_pending_ = false;
  ros::Time hit_stamp_, hit_seen_, hit_solved_;  // scan stamp, entered, first solve on it
  std::uint64_t hit_version_ = 0;
  std::uint64_t scan_cleared_ = 0;  // hit cells freed by beams (raytrace clearing), in all
  bool blocked_ = false;
  ros::WallTime blocked_since_;  // when the current wait for expiring hits began  // the last step
                                 // waited for expiring hits
  LatencyStats latency_;
  ros::WallTime start_, last_update_, last_viz_;
  std::atomic<bool> running_{true};
  std::thread solver_thread_;
  // global_planner/plan (use_global_plan): the latest, and whether it still has to be offered.
  std::vector<harmonic_nav::Pose2D> plan_;
  bool plan_new_ = false;
  bool replan_wanted_ = false;  // ask global_planner for a new plan (mutex_ held to set it)
  double last_replan_request_ = -1e9;  // [s] since start_
  ros::Time goal_started_;
  // move_base's interface: make_plan's planner on the C-space (with the hits at each request),
  // the costmaps as last published, the recovery machine and a rotation in progress.
  std::unique_ptr<harmonic_nav::navigation::GlobalPlanner> planner_;
  harmonic_nav::Grid<std::uint8_t> static_cost_;
  std::string robot_base_frame_ = "base_link";
  nav_msgs::OccupancyGrid last_global_costmap_, last_local_costmap_;
  bool global_costmap_sent_ = false, local_costmap_sent_ = false;
  std::uint64_t global_costmap_version_ = 0;  // the hit layer's version last published
  harmonic_nav::navigation::RecoveryOptions recovery_options_;
  harmonic_nav::navigation::RecoveryMachine recovery_;
  bool replanning_ = false;  // the window dropped the goal: set it again (a planning retry)
  bool plan_failed_ = false;  // a planning retry of this goal failed (a success asks for a replan)
  double next_retry_ = 0.0;  // [s] when to retry planning
  bool rotating_ = false;    // a rotate_recovery runs
  double rotated_ = 0.0, last_yaw_ = 0.0;
  ros::ServiceServer make_plan_srv_, clear_costmaps_srv_;
  ros::Publisher global_costmap_pub_, global_costmap_updates_pub_, local_costmap_pub_,
      local_costmap_updates_pub_, recovery_status_pub_;
  ros::WallTimer costmap_timer_;
  ros::Subscriber map_sub_, scan_sub_, task_sub_, plan_sub_;
  ros::Publisher potential_pub_, local_plan_pub_, global_plan_pub_, window_pub_, gradient_pub_,
      diag_pub_, task_status_pub_, replan_pub_, cleared_pub_;
  boost::recursive_mutex reconfigure_mutex_;  // the server's; declared before it
  // Made after the parameters are read: its constructor writes the .cfg's defaults to the
  // parameter server, so made first it would overwrite every unset parameter with them.
  std::unique_ptr<dynamic_reconfigure::Server<harmonic_nav::LocalPlannerConfig>> reconfigure_;
};

}  // namespace harmonic_nav_ros
