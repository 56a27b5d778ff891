// The move_base action interface (move_base_msgs/MoveBaseAction on `move_base`, plus
// `/move_base_simple/goal` as rviz's 2D Nav Goal sends it), independent of how the robot is
// steered: a GoalController turns the robot's pose into velocity commands. Goals in other
// frames are transformed into the global frame; feedback carries the current pose; cancel and
// preemption by a new goal stop the base; a collision reported by the base aborts the goal.
// The control loop's achieved rate, period jitter and work time go to /diagnostics.
//
// Controllers: StraightLineController, a TRIVIAL straight-line follower without obstacle
// handling (harmonic_nav/core/control/straight_line.hpp), and the harmonic local planner's
// HarmonicController (harmonic_nav/ros/local_planner_node.hpp).
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include <dynamic_reconfigure/server.h>
#include <harmonic_nav/StraightLineConfig.h>
#include <geometry_msgs/PoseStamped.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <ros/ros.h>
#include <std_msgs/Bool.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "harmonic_nav/core/control/loop_stats.hpp"
#include "harmonic_nav/core/control/straight_line.hpp"
#include "harmonic_nav/core/grid.hpp"
#include "harmonic_nav/core/sim/kinematics.hpp"
#include "harmonic_nav/ros/goal_queue.hpp"

namespace harmonic_nav_ros {

/// One control step's outcome.
struct ControlStep {
  enum class Status { kRunning, kReached, kFailed };
  Status status = Status::kRunning;
  harmonic_nav::sim::Twist2D cmd;
  std::string message;  ///< why it failed, or what it is doing
};

/// Starts a move_base goal in-process (target pose, goal id); given to the controller by the
/// server.
using GoalSubmitter =
    std::function<void(const geometry_msgs::PoseStamped& target, const std::string& id)>;

/// Steers toward a goal in the global frame. Called from the action's thread only.
class GoalController {
 public:
  virtual ~GoalController() = default;
  virtual std::string name() const = 0;
  virtual void setGoal(const harmonic_nav::Pose2D& goal) = 0;
  /// Called by the server for each new goal with the request as it came (frame, stamp), its
  /// goal id and the goal transformed into the global frame; the default calls setGoal(goal).
  virtual void beginGoal(const harmonic_nav::Pose2D& goal,
                         const geometry_msgs::PoseStamped& /*request*/,
                         const std::string& /*goal_id*/) {
    setGoal(goal);
  }
  /// The server hands the controller a way to start goals of its own (e.g. a task command's),
  /// which then run like any client's goal (status, feedback, cancel by id).
  void setGoalSubmitter(GoalSubmitter submit) { submit_goal_ = std::move(submit); }
  virtual ControlStep update(const harmonic_nav::Pose2D& pose) = 0;
  /// The server's robot_base_frame (for a controller that needs the robot's pose outside a goal).
  virtual void setRobotFrame(const std::string& /*frame*/) {}
  /// Appended to "goal reached" in the result's text (e.g. the recoveries run on the way).
  virtual std::string resultNote() const { return ""; }

 protected:
  GoalSubmitter submit_goal_;
};

/// The trivial straight-line follower as a GoalController (parameters: see readParams below;
/// xy_goal_tolerance, yaw_goal_tolerance, max_vel_x and max_vel_theta are also
/// dynamic_reconfigure tunables, cfg/StraightLine.cfg, served on `pnh`).
class StraightLineController : public GoalController {
 public:
  StraightLineController(ros::NodeHandle pnh, const harmonic_nav::control::StraightLineOptions& o);
  std::string name() const override { return "straight_line (trivial, ignores obstacles)"; }
  void setGoal(const harmonic_nav::Pose2D& goal) override;
  ControlStep update(const harmonic_nav::Pose2D& pose) override;

 private:
  void onReconfigure(harmonic_nav::StraightLineConfig& config, std::uint32_t level);

  std::mutex mutex_;
  harmonic_nav::control::StraightLineFollower follower_;
  dynamic_reconfigure::Server<harmonic_nav::StraightLineConfig> reconfigure_;
};

/// xy_goal_tolerance, yaw_goal_tolerance, max_vel_x, max_vel_theta, min_vel_theta, heading_gain,
/// distance_gain, turn_in_place_angle; then validate().
void readParams(const ros::NodeHandle& nh, harmonic_nav::control::StraightLineOptions& o);

struct MoveBaseServerOptions {
  std::string global_frame = "map";
  std::string robot_base_frame = "base_link";
  double controller_frequency = 20.0;  ///< [Hz] > 0
  /// [s] the robot's pose (tf global_frame -> robot_base_frame) is unavailable when its latest
  /// transform is older than this (a base that died): the base is stopped, > 0.
  double transform_tolerance = 0.5;
  /// [s] a goal whose robot pose stays unavailable (stale or missing) for longer than this is
  /// aborted with a reason naming the frames and the age, >= transform_tolerance.
  double pose_timeout = 2.0;
  double goal_timeout = 0.0;           ///< [s] abort a goal not reached in this time (0: never)
  double diagnostics_period = 1.0;     ///< [s] /diagnostics while a goal runs, > 0
  void validate() const;
};
/// global_frame, robot_base_frame, controller_frequency, transform_tolerance, pose_timeout,
/// goal_timeout, diagnostics_period.
void readParams(const ros::NodeHandle& nh, MoveBaseServerOptions& o);

class MoveBaseServer {
 public:
  MoveBaseServer(ros::NodeHandle nh, ros::NodeHandle pnh,
                 std::unique_ptr<GoalController> controller);
  ~MoveBaseServer();

 private:
  void execute(const move_base_msgs::MoveBaseGoal& goal, const std::string& id);
  bool toGlobal(const geometry_msgs::PoseStamped& in, harmonic_nav::Pose2D& out,
                std::string& error);
  bool robotPose(harmonic_nav::Pose2D& pose, std::string& error);
  void stopBase();
  void publishDiagnostics(const std::string& state);
  void onSimpleGoal(const geometry_msgs::PoseStamped::ConstPtr& msg);
  void onCollision(const std_msgs::Bool::ConstPtr& msg) { collision_ = msg->data; }

  ros::NodeHandle nh_, pnh_;
  MoveBaseServerOptions options_;
  std::unique_ptr<GoalController> controller_;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener listener_;
  ros::Publisher cmd_pub_, current_goal_pub_, diag_pub_;
  harmonic_nav::control::LoopStats stats_;
  ros::WallTime last_diag_;
  ros::Subscriber simple_goal_sub_, collision_sub_;
  std::atomic<bool> collision_{false};
  std::uint32_t simple_goals_ = 0;  // /move_base_simple/goal goals started ("simple_goal_N")
  MoveBaseGoalQueue server_;
};

}  // namespace harmonic_nav_ros
