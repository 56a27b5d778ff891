#include "harmonic_nav/ros/goal_queue.hpp"

#include <boost/make_shared.hpp>

namespace harmonic_nav_ros {

MoveBaseGoalQueue::MoveBaseGoalQueue(ros::NodeHandle nh, const std::string& name, ExecuteFn execute)
    : nh_(nh),
      execute_(std::move(execute)),
      server_(
          nh_, name, [this](GoalHandle g) { onGoal(g); }, [this](GoalHandle g) { onCancel(g); },
          false),
      thread_([this] { executeLoop(); }) {}

MoveBaseGoalQueue::~MoveBaseGoalQueue() { shutdown(); }

void MoveBaseGoalQueue::start() { server_.start(); }

void MoveBaseGoalQueue::shutdown() {
  {
    std::lock_guard<std::recursive_mutex> lock(mutex_);
    terminate_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable() && thread_.get_id() != std::this_thread::get_id()) thread_.join();
}

void MoveBaseGoalQueue::submit(const Goal& goal, const std::string& id) {
  auto g = boost::make_shared<move_base_msgs::MoveBaseActionGoal>();
  g->header.stamp = ros::Time::now();
  g->goal_id.stamp = g->header.stamp;
  g->goal_id.id = id;
  g->goal = goal;
  server_.goalCallback(g);  // the path a client's goal takes, without the transport
}

bool MoveBaseGoalQueue::activeLocked() {
  if (!current_.getGoal()) return false;
  const std::uint8_t s = current_.getGoalStatus().status;
  return s == actionlib_msgs::GoalStatus::ACTIVE || s == actionlib_msgs::GoalStatus::PREEMPTING;
}

bool MoveBaseGoalQueue::isActive() {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  return activeLocked();
}

bool MoveBaseGoalQueue::isPreemptRequested() {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  return preempt_request_;
}

bool MoveBaseGoalQueue::isNewGoalAvailable() {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  return new_goal_;
}

void MoveBaseGoalQueue::onGoal(GoalHandle goal) {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  const ros::Time stamp = goal.getGoalID().stamp;
  const bool newer_than_current = !current_.getGoal() || stamp >= current_.getGoalID().stamp;
  const bool newer_than_next = !next_.getGoal() || stamp >= next_.getGoalID().stamp;
  if (!(newer_than_current && newer_than_next)) {
    goal.setCanceled(Result(), "canceled: a newer goal was received before this one");
    return;
  }
  if (next_.getGoal() && (!current_.getGoal() || next_ != current_))
    next_.setCanceled(Result(), "canceled: another goal was received before this one started");
  next_ = goal;
  new_goal_ = true;
  new_goal_preempt_request_ = false;
  if (activeLocked()) preempt_request_ = true;
  wake_.notify_all();
}

void MoveBaseGoalQueue::onCancel(GoalHandle goal) {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  if (goal == current_)
    preempt_request_ = true;
  else if (goal == next_)
    new_goal_preempt_request_ = true;
}

MoveBaseGoalQueue::Goal MoveBaseGoalQueue::acceptNewGoal(std::string& id) {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  if (!new_goal_ || !next_.getGoal()) {
    id.clear();
    return Goal();
  }
  if (activeLocked() && current_ != next_)
    current_.setCanceled(Result(), "canceled: preempted by a new goal");
  current_ = next_;
  new_goal_ = false;
  preempt_request_ = new_goal_preempt_request_;
  new_goal_preempt_request_ = false;
  current_.setAccepted("accepted");
  id = current_.getGoalID().id;
  return *current_.getGoal();
}

void MoveBaseGoalQueue::publishFeedback(const move_base_msgs::MoveBaseFeedback& feedback) {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  if (current_.getGoal()) current_.publishFeedback(feedback);
}

void MoveBaseGoalQueue::setSucceeded(const Result& result, const std::string& text) {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  if (activeLocked()) current_.setSucceeded(result, text);
}

void MoveBaseGoalQueue::setAborted(const Result& result, const std::string& text) {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  if (activeLocked()) current_.setAborted(result, text);
}

void MoveBaseGoalQueue::setPreempted(const Result& result, const std::string& text) {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  if (activeLocked()) current_.setCanceled(result, text);
}

void MoveBaseGoalQueue::executeLoop() {
  std::unique_lock<std::recursive_mutex> lock(mutex_);
  while (!terminate_ && nh_.ok()) {
    if (new_goal_ && !activeLocked()) {
      std::string id;
      const Goal goal = acceptNewGoal(id);
      lock.unlock();
      execute_(goal, id);
      lock.lock();
      if (activeLocked()) {
        ROS_WARN_STREAM("move_base: goal " << id << " ended without a terminal state; aborted");
        current_.setAborted(Result(), "aborted: the server ended the goal without a result");
      }
    } else {
      wake_.wait_for(lock, std::chrono::milliseconds(100));
    }
  }
}

}  // namespace harmonic_nav_ros
