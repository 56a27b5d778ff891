#include "harmonic_nav/ros/move_base_server.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/Twist.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>

#include "harmonic_nav/ros/conversions.hpp"
#include "harmonic_nav/ros/params.hpp"

namespace harmonic_nav_ros {

using harmonic_nav::Pose2D;
using harmonic_nav::control::FollowStatus;

StraightLineController::StraightLineController(ros::NodeHandle pnh,
                                               const harmonic_nav::control::StraightLineOptions& o)
    : follower_(o), reconfigure_(pnh) {
  // Start the reconfigure server from the options read (the struct's defaults), so that
  // cfg/StraightLine.cfg's defaults never apply.
  harmonic_nav::StraightLineConfig c;
  c.xy_goal_tolerance = o.xy_goal_tolerance;
  c.yaw_goal_tolerance = o.yaw_goal_tolerance;
  c.max_vel_x = o.max_vel_x;
  c.max_vel_theta = o.max_vel_theta;
  checkConfigRange(pnh, c, "cfg/StraightLine.cfg");
  reconfigure_.updateConfig(c);
  reconfigure_.setCallback([this](harmonic_nav::StraightLineConfig& config, std::uint32_t level) {
    onReconfigure(config, level);
  });
}

void StraightLineController::onReconfigure(harmonic_nav::StraightLineConfig& config,
                                           std::uint32_t) {
  std::lock_guard<std::mutex> lock(mutex_);
  harmonic_nav::control::StraightLineOptions o = follower_.options();
  o.xy_goal_tolerance = config.xy_goal_tolerance;
  o.yaw_goal_tolerance = config.yaw_goal_tolerance;
  o.max_vel_x = config.max_vel_x;
  o.max_vel_theta = config.max_vel_theta;
  o.min_vel_theta = std::min(o.min_vel_theta, o.max_vel_theta);
  try {
    follower_.setOptions(o);
    ROS_INFO_STREAM("move_base: reconfigured: xy_goal_tolerance "
                    << o.xy_goal_tolerance << ", yaw_goal_tolerance " << o.yaw_goal_tolerance
                    << ", max_vel_x " << o.max_vel_x << ", max_vel_theta " << o.max_vel_theta);
  } catch (const std::invalid_argument& e) {
    ROS_WARN_STREAM("move_base: reconfigure refused: " << e.what());
  }
}

void StraightLineController::setGoal(const Pose2D& goal) {
  std::lock_guard<std::mutex> lock(mutex_);
  follower_.setGoal(goal);
}

ControlStep StraightLineController::update(const Pose2D& pose) {
  std::lock_guard<std::mutex> lock(mutex_);
  const harmonic_nav::control::FollowCommand c = follower_.update(pose);
  ControlStep s;
  s.cmd = c.cmd;
  s.status = c.status == FollowStatus::kReached ? ControlStep::Status::kReached
                                                : ControlStep::Status::kRunning;
  s.message = std::string(toString(c.status)) + ", " + std::to_string(c.distance) + " m to go";
  return s;
}


void MoveBaseServerOptions::validate() const {
  if (global_frame.empty())
    throw std::invalid_argument("MoveBaseServerOptions.global_frame must not be empty");
  if (robot_base_frame.empty())
    throw std::invalid_argument("MoveBaseServerOptions.robot_base_frame must not be empty");
  if (!(controller_frequency > 0.0) || !std::isfinite(controller_frequency))
    throw std::invalid_argument("MoveBaseServerOptions.controller_frequency must be > 0 (got " +
                                std::to_string(controller_frequency) + ")");
  if (!(transform_tolerance > 0.0) || !std::isfinite(transform_tolerance))
    throw std::invalid_argument("MoveBaseServerOptions.transform_tolerance must be > 0 (got " +
                                std::to_string(transform_tolerance) + ")");
  if (!(pose_timeout >= transform_tolerance) || !std::isfinite(pose_timeout))
    throw std::invalid_argument(
        "MoveBaseServerOptions.pose_timeout must be >= transform_tolerance (" +
        std::to_string(transform_tolerance) + " s) (got " + std::to_string(pose_timeout) + ")");
  if (!(goal_timeout >= 0.0) || !std::isfinite(goal_timeout))
    throw std::invalid_argument("MoveBaseServerOptions.goal_timeout must be >= 0");
  if (!(diagnostics_period > 0.0) || !std::isfinite(diagnostics_period))
    throw std::invalid_argument("MoveBaseServerOptions.diagnostics_period must be > 0");
}

MoveBaseServer::MoveBaseServer(ros::NodeHandle nh, ros::NodeHandle pnh,
                               std::unique_ptr<GoalController> controller)
    : nh_(nh),
      pnh_(pnh),
      controller_(std::move(controller)),
      listener_(tf_),
      server_(nh_, "move_base",
              [this](const move_base_msgs::MoveBaseGoal& g, const std::string& id) {
                execute(g, id);
              }) {
  readParams(pnh_, options_);
  controller_->setRobotFrame(options_.robot_base_frame);
  cmd_pub_ = nh_.advertise<geometry_msgs::Twist>("cmd_vel", 1);
  current_goal_pub_ = pnh_.advertise<geometry_msgs::PoseStamped>("current_goal", 1, true);
  diag_pub_ = nh_.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
  simple_goal_sub_ = nh_.subscribe("move_base_simple/goal", 1, &MoveBaseServer::onSimpleGoal, this);
  collision_sub_ = nh_.subscribe("collision", 1, &MoveBaseServer::onCollision, this);
  controller_->setGoalSubmitter(
      [this](const geometry_msgs::PoseStamped& target, const std::string& id) {
        move_base_msgs::MoveBaseGoal g;
        g.target_pose = target;
        server_.submit(g, id);
      });
  server_.start();
  ROS_INFO_STREAM("move_base: action server up, controller "
                  << controller_->name() << ", " << options_.controller_frequency << " Hz");
}

MoveBaseServer::~MoveBaseServer() { server_.shutdown(); }

void MoveBaseServer::onSimpleGoal(const geometry_msgs::PoseStamped::ConstPtr& msg) {
  // As move_base does: the pose becomes a goal of the action (in-process; it shows in the
  // action's status as "simple_goal_N" and can be canceled like any other).
  move_base_msgs::MoveBaseGoal g;
  g.target_pose = *msg;
  server_.submit(g, "simple_goal_" + std::to_string(++simple_goals_));
}

bool MoveBaseServer::toGlobal(const geometry_msgs::PoseStamped& in, Pose2D& out,
                              std::string& error) {
  const auto& q = in.pose.orientation;
  const double norm = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  if (!std::isfinite(norm) || norm < 1e-6) {
    error = "goal has an invalid quaternion (length " + std::to_string(norm) + ")";
    return false;
  }
  geometry_msgs::PoseStamped p = in;
  p.pose.orientation.x /= norm;
  p.pose.orientation.y /= norm;
  p.pose.orientation.z /= norm;
  p.pose.orientation.w /= norm;
  if (p.header.frame_id.empty()) p.header.frame_id = options_.global_frame;
  try {
    geometry_msgs::PoseStamped g = p;
    if (p.header.frame_id != options_.global_frame) {
      // Latest transform when the goal carries no time stamp.
      g = tf_.transform(p, options_.global_frame, ros::Duration(options_.transform_tolerance));
    }
    out = fromRos(g.pose);
  } catch (const tf2::TransformException& e) {
    error = "cannot transform the goal from '" + p.header.frame_id + "' to '" +
            options_.global_frame + "': " + e.what();
    return false;
  }
  return true;
}

bool MoveBaseServer::robotPose(Pose2D& pose, std::string& error) {
  try {
    const geometry_msgs::TransformStamped t =
        tf_.lookupTransform(options_.global_frame, options_.robot_base_frame, ros::Time(0));
    // The latest transform of a base that stopped publishing stays in the buffer: too old is
    // unavailable (a transform stamped 0, static, is always current).
    const double age = t.header.stamp.isZero() ? 0.0 : (ros::Time::now() - t.header.stamp).toSec();
    if (age > options_.transform_tolerance) {
      std::ostringstream m;
      m << "the transform " << options_.global_frame << " -> " << options_.robot_base_frame
        << " is " << std::fixed << std::setprecision(2) << age << " s old (transform_tolerance "
        << options_.transform_tolerance << " s)";
      error = m.str();
      return false;
    }
    pose = fromRos(t.transform);
    return true;
  } catch (const tf2::TransformException& e) {
    error = "no transform " + options_.global_frame + " -> " + options_.robot_base_frame + ": " +
            e.what();
    return false;
  }
}

void MoveBaseServer::stopBase() { cmd_pub_.publish(geometry_msgs::Twist()); }

void MoveBaseServer::publishDiagnostics(const std::string& state) {
  diagnostic_msgs::DiagnosticArray arr;
  arr.header.stamp = ros::Time::now();
  diagnostic_msgs::DiagnosticStatus st;
  st.name = ros::this_node::getName() + ": control loop";
  st.hardware_id = "harmonic_nav";
  const double rate = stats_.rate();
  st.level = stats_.periods() > 0 && rate < 0.9 * options_.controller_frequency
                 ? diagnostic_msgs::DiagnosticStatus::WARN
                 : diagnostic_msgs::DiagnosticStatus::OK;
  st.message = state + "; " + stats_.summary();
  auto kv = [&st](const std::string& k, const std::string& v) {
    diagnostic_msgs::KeyValue x;
    x.key = k;
    x.value = v;
    st.values.push_back(x);
  };
  kv("controller", controller_->name());
  kv("state", state);
  kv("controller_frequency [Hz]", std::to_string(options_.controller_frequency));
  kv("rate achieved [Hz]", std::to_string(rate));
  kv("period jitter (stddev) [ms]", std::to_string(stats_.periodStddev() * 1e3));
  kv("period min [ms]", std::to_string(stats_.minPeriod() * 1e3));
  kv("period max [ms]", std::to_string(stats_.maxPeriod() * 1e3));
  kv("cycles", std::to_string(stats_.periods() + (stats_.periods() > 0 ? 1 : 0)));
  kv("work mean [ms]", std::to_string(stats_.meanWork() * 1e3));
  kv("work max [ms]", std::to_string(stats_.maxWork() * 1e3));
  arr.status.push_back(st);
  diag_pub_.publish(arr);
}

void MoveBaseServer::execute(const move_base_msgs::MoveBaseGoal& first_goal,
                             const std::string& first_id) {
  move_base_msgs::MoveBaseResult result;
  std::string error;
  Pose2D goal;
  auto start_goal = [&](const geometry_msgs::PoseStamped& target, const std::string& id) {
    if (!toGlobal(target, goal, error)) return false;
    controller_->beginGoal(goal, target, id);
    current_goal_pub_.publish(toRosStamped(goal, options_.global_frame, ros::Time::now()));
    ROS_INFO_STREAM("move_base: new goal " << id << " (" << goal.x << ", " << goal.y << ", "
                                           << goal.yaw << ") in " << options_.global_frame);
    return true;
  };
  if (!start_goal(first_goal.target_pose, first_id)) {
    ROS_WARN_STREAM("move_base: goal rejected: " << error);
    server_.setAborted(result, error);
    return;
  }
  if (collision_) {
    server_.setAborted(result, "the base is stopped after a collision; clear it first");
    return;
  }
  ros::Time started = ros::Time::now(), last_pose = started;
  ros::Rate rate(options_.controller_frequency);
  stats_.reset();
  last_diag_ = ros::WallTime::now();
  auto finish = [this](const std::string& state) {
    publishDiagnostics(state);
    ROS_INFO_STREAM("move_base: control loop " << stats_.summary());
  };
  while (nh_.ok()) {
    const ros::WallTime cycle = ros::WallTime::now();
    stats_.tick(cycle.toSec());
    if ((cycle - last_diag_).toSec() >= options_.diagnostics_period) {
      last_diag_ = cycle;
      publishDiagnostics("active");
    }
    if (server_.isPreemptRequested()) {
      if (server_.isNewGoalAvailable()) {
        std::string id;
        const move_base_msgs::MoveBaseGoal next = server_.acceptNewGoal(id);
        if (!start_goal(next.target_pose, id)) {
          stopBase();
          server_.setAborted(result, error);
          return;
        }
        started = ros::Time::now();
      } else {
        stopBase();
        ROS_INFO("move_base: goal canceled, base stopped");
        server_.setPreempted(result, "canceled");
        finish("canceled");
        return;
      }
    }
    if (collision_) {
      stopBase();
      ROS_WARN("move_base: aborted, the base reported a collision");
      server_.setAborted(result, "collision: the base reported a collision and stopped");
      finish("aborted: collision");
      return;
    }
    const ros::Time now = ros::Time::now();
    if (options_.goal_timeout > 0.0 && (now - started).toSec() > options_.goal_timeout) {
      stopBase();
      server_.setAborted(result, "goal not reached within goal_timeout = " +
                                     std::to_string(options_.goal_timeout) + " s");
      return;
    }
    Pose2D pose;
    if (!robotPose(pose, error)) {
      stopBase();
      const double lost = (now - last_pose).toSec();
      ROS_WARN_STREAM_THROTTLE(1.0, "move_base: robot pose unavailable, base stopped: " << error);
      if (lost > options_.pose_timeout) {
        std::ostringstream m;
        m << "robot pose unavailable for " << std::fixed << std::setprecision(2) << lost
          << " s (pose_timeout " << options_.pose_timeout << " s): " << error;
        ROS_WARN_STREAM("move_base: aborted: " << m.str());
        server_.setAborted(result, m.str());
        finish("aborted: robot pose unavailable");
        return;
      }
      rate.sleep();
      continue;
    }
    last_pose = now;
    const ControlStep step = controller_->update(pose);
    move_base_msgs::MoveBaseFeedback fb;
    fb.base_position = toRosStamped(pose, options_.global_frame, now);
    server_.publishFeedback(fb);
    if (step.status == ControlStep::Status::kReached) {
      stopBase();
      ROS_INFO_STREAM("move_base: goal reached at (" << pose.x << ", " << pose.y << ", " << pose.yaw
                                                     << ")");
      server_.setSucceeded(result, "goal reached" + controller_->resultNote());
      finish("succeeded");
      return;
    }
    if (step.status == ControlStep::Status::kFailed) {
      stopBase();
      server_.setAborted(result, step.message);
      return;
    }
    cmd_pub_.publish(toRos(step.cmd));
    stats_.work((ros::WallTime::now() - cycle).toSec());
    rate.sleep();
  }
  stopBase();
  server_.setAborted(result, "node shutting down");
}

}  // namespace harmonic_nav_ros
