// The local planner's move_base interface beyond the action
// (harmonic_nav/ros/local_planner_node.hpp): make_plan, clear_costmaps, the two costmaps and the
// recovery behaviours around the window.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include <geometry_msgs/PolygonStamped.h>
#include <map_msgs/OccupancyGridUpdate.h>
#include <move_base_msgs/RecoveryStatus.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>

#include "harmonic_nav/core/geometry.hpp"
#include "harmonic_nav/ros/conversions.hpp"
#include "harmonic_nav/ros/costmap.hpp"
#include "harmonic_nav/ros/local_planner_node.hpp"

namespace harmonic_nav_ros {

using harmonic_nav::Pose2D;
namespace nav = harmonic_nav::navigation;

namespace {
/// After a clearing recovery the laser is given this long to enter what it still sees before
/// the goal is planned again (costmap_2d's layers update before move_base's next plan).
constexpr double kClearSettle = 0.5;  // [s]
/// Planning retries while the window cannot plan (move_base retries at once; a Dijkstra on a
/// large map each control cycle would load the node for nothing).
constexpr double kRetryPeriod = 0.2;  // [s]
}  // namespace

bool HarmonicController::poseInGlobal(const geometry_msgs::PoseStamped& in, Pose2D& out,
                                      std::string& error) {
  try {
    if (in.header.frame_id.empty()) {  // move_base's make_plan: the robot's pose
      out = fromRos(tf_.lookupTransform(options_.global_frame, robot_base_frame_, ros::Time(0),
                                        ros::Duration(0.5))
                        .transform);
      return true;
    }
    geometry_msgs::PoseStamped g = in;
    if (in.header.frame_id != options_.global_frame)
      g = tf_.transform(in, options_.global_frame, ros::Duration(0.5));
    out = fromRos(g.pose);
    return true;
  } catch (const std::exception& e) {
    error = "cannot have the pose in " + options_.global_frame + ": " + e.what();
    return false;
  }
}

bool HarmonicController::onMakePlan(nav_msgs::GetPlan::Request& req,
                                    nav_msgs::GetPlan::Response& res) {
  res.plan.header.frame_id = options_.global_frame;
  res.plan.header.stamp = ros::Time::now();
  Pose2D start, goal;
  std::string error;
  if (!poseInGlobal(req.start, start, error) || !poseInGlobal(req.goal, goal, error)) {
    ROS_WARN_STREAM("local_planner: make_plan: " << error);
    return true;  // an empty plan, as move_base answers
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (!planner_ || !window_) {
    ROS_WARN("local_planner: make_plan before any map");
    return true;
  }
  planner_->setMask(window_->hitLayer().mask());  // the C-space with the laser hits as they are now
  const nav::GlobalPlanResult r =
      planner_->plan(start, goal, req.tolerance > 0.0f ? req.tolerance : -1.0);
  if (!r.found()) {
    ROS_WARN_STREAM("local_planner: make_plan: " << r.summary());
    return true;
  }
  res.plan = toRos(r.poses, options_.global_frame, res.plan.header.stamp);
  return true;
}

bool HarmonicController::onClearCostmaps(std_srvs::Empty::Request&, std_srvs::Empty::Response&) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!window_) return true;
  const std::size_t n = window_->hitCells();
  window_->clearHits();
  ROS_INFO_STREAM("local_planner: clear_costmaps: " << n << " laser-hit cells cleared");
  publishCostmapsLocked(true);
  publishCleared(nullptr, 0.0);
  return true;
}

void HarmonicController::publishCleared(const Pose2D* centre, double side) {
  geometry_msgs::PolygonStamped m;
  m.header.frame_id = options_.global_frame;
  m.header.stamp = ros::Time::now();
  if (centre) {
    for (const auto& d : {std::make_pair(-1, -1), std::make_pair(1, -1), std::make_pair(1, 1),
                          std::make_pair(-1, 1)}) {
      geometry_msgs::Point32 p;
      p.x = static_cast<float>(centre->x + 0.5 * side * d.first);
      p.y = static_cast<float>(centre->y + 0.5 * side * d.second);
      m.polygon.points.push_back(p);
    }
  }
  cleared_pub_.publish(m);
}

void HarmonicController::onCostmapTimer(const ros::WallTimerEvent&) {
  std::lock_guard<std::mutex> lock(mutex_);
  publishCostmapsLocked(false);
}

void HarmonicController::publishCostmapsLocked(bool force) {
  if (!window_ || static_cost_.empty()) return;
  const ros::Time stamp = ros::Time::now();
  const nav::HitLayer& hits = window_->hitLayer();
  const auto hit = [&hits](const harmonic_nav::Cell& c) { return hits.isHit(c); };
  // One costmap and its updates: the whole grid the first time, when its geometry changed, or
  // when forced; otherwise the rectangle that changed (none when nothing did). False when
  // nobody listens (nothing computed: `last` stays what was last sent).
  const auto publish = [&](const harmonic_nav::GridInfo& area, ros::Publisher& full,
                           ros::Publisher& updates, nav_msgs::OccupancyGrid& last, bool& sent,
                           bool always_full) {
    if (!force && full.getNumSubscribers() == 0 && updates.getNumSubscribers() == 0) return false;
    nav_msgs::OccupancyGrid g =
        costmapGrid(layeredCosts(static_cost_, area, hit), options_.global_frame, stamp);
    map_msgs::OccupancyGridUpdate u;
    if (force || !sent || !costmapUpdate(last, g, u)) {
      full.publish(g);
      sent = true;
    } else if (u.width * u.height > 0) {
      if (always_full)
        full.publish(g);
      else
        updates.publish(u);
    }
    last = std::move(g);
    return true;
  };
  // The global costmap changes only with the hits (the whole map: skip the work otherwise).
  if (force || !global_costmap_sent_ || hits.version() != global_costmap_version_) {
    if (publish(static_cost_.info(), global_costmap_pub_, global_costmap_updates_pub_,
                last_global_costmap_, global_costmap_sent_,
                options_.global_always_send_full_costmap))
      global_costmap_version_ = hits.version();
  }
  if (window_->windowValid())
    publish(window_->windowInfo(), local_costmap_pub_, local_costmap_updates_pub_,
            last_local_costmap_, local_costmap_sent_, options_.local_always_send_full_costmap);
}

std::string HarmonicController::resultNote() const {
  const std::vector<std::string>& ran = recovery_.ran();
  if (ran.empty()) return "";
  std::string s = " after recovery behaviours:";
  for (std::size_t i = 0; i < ran.size(); ++i) s += (i ? ", " : " ") + ran[i];
  return s;
}

bool HarmonicController::recoveryStepLocked(const Pose2D& pose, double t, double dt,
                                            nav::NavStep& s, ControlStep& out) {
  out.status = ControlStep::Status::kRunning;
  out.cmd = harmonic_nav::sim::Twist2D{};
  // A failure no clearing can mend (the goal off the map, in a wall, walled off by the map
  // itself) ends the goal at once: every recovery clears laser hits only.
  const auto hopeless = [&]() {
    return window_->hitCells() == 0 || !window_->reachableWithoutHits(pose);
  };
  const auto fail = [&](const std::string& why) {
    out.status = ControlStep::Status::kFailed;
    out.message = why;
    window_->cancel();
    return false;
  };
  bool handled = false;  // out is this cycle's answer (no steering)
  if (rotating_) {
    rotated_ += std::fabs(harmonic_nav::wrapAngle(pose.yaw - last_yaw_));
    last_yaw_ = pose.yaw;
    if (rotated_ < 2.0 * harmonic_nav::kPi - 0.05) {
      const double w =
          std::min(options_.recovery_rotation_speed, base_options_.limits.max_vel_theta);
      out.cmd.wz = w;
      out.message = "recovery: rotate_recovery, " + std::to_string(rotated_) + " rad turned";
      return false;
    }
    rotating_ = false;
    ROS_INFO_STREAM("local_planner: rotate_recovery done (" << rotated_ << " rad)");
    recovery_.recovered(t);
    replanning_ = true;
    next_retry_ = t;
  }
  if (replanning_) {
    if (t < next_retry_) {
      handled = true;
      out.message = "planning: waiting to retry";
    } else {
      s = window_->setGoal(goal_, pose, t);
      if (s.status == nav::NavStatus::kUnreachable) {
        if (hopeless()) return fail(s.summary);
        recovery_.planFailed(t, s.summary);
        next_retry_ = t + kRetryPeriod;
        plan_failed_ = true;
        handled = true;
        out.message = "planning failed, retrying: " + s.summary;
      } else {
        replanning_ = false;
        // A retry that found a path (after a recovery, or hits that left): global_planner's plan
        // for the goal was made before; ask for a new one to follow.
        if (plan_failed_) replan_wanted_ = true;
        plan_failed_ = false;
        if (s.blocked_by_hits)
          recovery_.planFailed(t, s.summary);  // the window waits for them
        else
          recovery_.planFound(t);
        global_plan_pub_.publish([&] {
          std::vector<Pose2D> pts;
          for (const auto& c : window_->globalPath())
            pts.push_back(window_->globalInfo().cellCentre(c));
          return toRos(pts, options_.global_frame, ros::Time::now());
        }());
      }
    }
  }
  if (!handled) {
    s = window_->step(pose, t, dt);
    switch (s.status) {
      case nav::NavStatus::kRunning:
        recovery_.controlFound(t);
        break;
      case nav::NavStatus::kWaiting:
        if (s.blocked_by_hits)
          recovery_.planFailed(t, s.summary);  // no path while the hits stay
        else
          recovery_.controlFailed(t, s.summary);
        break;
      case nav::NavStatus::kNoProgress:
        recovery_.controlAbandoned(t, s.summary);
        replanning_ = true, next_retry_ = t, handled = true;
        out.message = s.summary;
        break;
      case nav::NavStatus::kUnreachable:
        if (hopeless()) return fail(s.summary);
        recovery_.planFailed(t, s.summary);
        replanning_ = true, next_retry_ = t + kRetryPeriod, handled = true;
        out.message = "planning failed, retrying: " + s.summary;
        break;
      default:
        break;
    }
    if (s.replanned && s.status != nav::NavStatus::kUnreachable && !s.blocked_by_hits)
      recovery_.planFound(t);
  }
  recovery_.pose(t, pose.x, pose.y);
  const nav::RecoveryDecision d = recovery_.next(t);
  if (d.action == nav::RecoveryDecision::Action::kAbort) {
    ROS_WARN_STREAM("local_planner: aborting the goal: " << d.reason);
    return fail(d.reason);
  }
  if (d.action == nav::RecoveryDecision::Action::kContinue) return !handled;
  // A recovery behaviour: logged, on ~recovery_status and in the next messages.
  std::ostringstream m;
  m << "recovery " << d.number << " of " << d.total << ": " << d.behavior.name << " ("
    << nav::toString(d.behavior.kind) << ", trigger " << nav::toString(d.trigger) << ": "
    << d.reason << ")";
  ROS_WARN_STREAM("local_planner: " << m.str());
  move_base_msgs::RecoveryStatus rs;
  rs.pose_stamped = toRosStamped(pose, options_.global_frame, ros::Time::now());
  rs.current_recovery_number = static_cast<std::uint16_t>(d.number - 1);
  rs.total_number_of_recoveries = static_cast<std::uint16_t>(d.total);
  rs.recovery_behavior_name = d.behavior.name;
  recovery_status_pub_.publish(rs);
  window_->cancel();
  out.cmd = harmonic_nav::sim::Twist2D{};
  out.message = m.str();
  if (d.behavior.kind == nav::RecoveryKind::kRotate) {
    rotating_ = true;
    rotated_ = 0.0;
    last_yaw_ = pose.yaw;
    replanning_ = false;
    return false;
  }
  const std::size_t cleared = d.behavior.reset_distance > 0.0
                                  ? window_->clearHitsOutside(pose, d.behavior.reset_distance)
                                  : window_->hitCells();
  if (!(d.behavior.reset_distance > 0.0)) window_->clearHits();
  publishCleared(d.behavior.reset_distance > 0.0 ? &pose : nullptr, d.behavior.reset_distance);
  ROS_INFO_STREAM("local_planner: " << d.behavior.name << ": " << cleared
                                    << " laser-hit cells cleared outside "
                                    << d.behavior.reset_distance << " m around the robot");
  publishCostmapsLocked(true);
  recovery_.recovered(t);
  replanning_ = true;
  next_retry_ = t + kClearSettle;
  return false;
}

}  // namespace harmonic_nav_ros
