// The move_base action's goals: actionlib::ActionServer with SimpleActionServer's policy (one
// current goal; a new goal preempts it; a goal older than the current one is canceled) run in
// an executor thread of its own, plus goals submitted in-process (a task command, rviz's
// /move_base_simple/goal) that show in the action's status and can be canceled by their id like
// any client's. The execute callback gets each goal with its id.
#pragma once

#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include <actionlib/server/action_server.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <ros/ros.h>

namespace harmonic_nav_ros {

class MoveBaseGoalQueue {
 public:
  using Goal = move_base_msgs::MoveBaseGoal;
  using Result = move_base_msgs::MoveBaseResult;
  /// Runs one goal to its end (it must set a terminal state: succeeded, aborted or preempted).
  using ExecuteFn = std::function<void(const Goal& goal, const std::string& id)>;

  MoveBaseGoalQueue(ros::NodeHandle nh, const std::string& name, ExecuteFn execute);
  ~MoveBaseGoalQueue();
  MoveBaseGoalQueue(const MoveBaseGoalQueue&) = delete;
  MoveBaseGoalQueue& operator=(const MoveBaseGoalQueue&) = delete;

  void start();
  void shutdown();

  /// Starts `goal` as if a client had sent it, with goal id `id` (stamped now).
  void submit(const Goal& goal, const std::string& id);

  // For the execute callback, as SimpleActionServer has them.
  bool isPreemptRequested();
  bool isNewGoalAvailable();
  /// The next goal becomes the current one (the current one, if active, is canceled).
  Goal acceptNewGoal(std::string& id);
  bool isActive();
  void publishFeedback(const move_base_msgs::MoveBaseFeedback& feedback);
  void setSucceeded(const Result& result, const std::string& text);
  void setAborted(const Result& result, const std::string& text);
  void setPreempted(const Result& result, const std::string& text);

 private:
  using Server = actionlib::ActionServer<move_base_msgs::MoveBaseAction>;
  using GoalHandle = Server::GoalHandle;

  void onGoal(GoalHandle goal);
  void onCancel(GoalHandle goal);
  void executeLoop();
  bool activeLocked();

  ros::NodeHandle nh_;
  ExecuteFn execute_;
  std::recursive_mutex mutex_;  // recursive: ActionServer may call back while we hold it
  std::condition_variable_any wake_;
  GoalHandle current_, next_;
  bool new_goal_ = false, preempt_request_ = false, new_goal_preempt_request_ = false;
  bool terminate_ = false;
  Server server_;
  std::thread thread_;
};

}  // namespace harmonic_nav_ros
