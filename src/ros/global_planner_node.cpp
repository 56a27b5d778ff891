#include "harmonic_nav/ros/global_planner_node.hpp"

#include <algorithm>
#include <stdexcept>

#include <tf2_geometry_msgs/tf2_geometry_msgs.h>

#include <cmath>

#include "harmonic_nav/ros/conversions.hpp"
#include "harmonic_nav/ros/costmap.hpp"
#include "harmonic_nav/ros/markers.hpp"
#include "harmonic_nav/ros/params.hpp"

namespace harmonic_nav_ros {

using harmonic_nav::Pose2D;
namespace nav = harmonic_nav::navigation;



GlobalPlannerNode::GlobalPlannerNode(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh), pnh_(pnh), listener_(tf_), start_(ros::WallTime::now()) {
  readParams(pnh_, options_);
  readParams(pnh_, cspace_options_);
  nav::HitLayerOptions hit_options;
  readParams(pnh_, hit_options);
  hits_.setOptions(hit_options);
  readParam(pnh_, "use_scan", use_scan_);
  readParam(pnh_, "global_frame", global_frame_);
  readParam(pnh_, "robot_base_frame", robot_base_frame_);
  plan_pub_ = pnh_.advertise<nav_msgs::Path>("plan", 1, true);
  potential_pub_ = pnh_.advertise<nav_msgs::OccupancyGrid>("potential", 1, true);
  map_sub_ = nh_.subscribe("map", 1, &GlobalPlannerNode::onMap, this);
  std::string goal_topic = "move_base/current_goal";
  readParam(pnh_, "goal_topic", goal_topic);
  goal_sub_ = nh_.subscribe(goal_topic, 1, &GlobalPlannerNode::onGoal, this);
  make_plan_srv_ = pnh_.advertiseService("make_plan", &GlobalPlannerNode::onMakePlan, this);
  costmap_pub_ = pnh_.advertise<nav_msgs::OccupancyGrid>("costmap", 1, true);
  costmap_timer_ =
      pnh_.createWallTimer(ros::WallDuration(0.5), &GlobalPlannerNode::onCostmapTimer, this);
  if (use_scan_) scan_sub_ = nh_.subscribe("scan", 5, &GlobalPlannerNode::onScan, this);
  std::string replan_topic = "move_base/global_replan";
  readParam(pnh_, "replan_topic", replan_topic);
  replan_sub_ = nh_.subscribe(replan_topic, 5, &GlobalPlannerNode::onReplanRequest, this);
  std::string cleared_topic = "move_base/costmaps_cleared";
  readParam(pnh_, "cleared_topic", cleared_topic);
  cleared_sub_ = nh_.subscribe(cleared_topic, 5, &GlobalPlannerNode::onCleared, this);
  double hz = planner_frequency_;
  readParam(pnh_, "planner_frequency", hz);
  setPlannerFrequency(hz);
  // Start the reconfigure server from the values read (the structs' defaults), so that
  // cfg/GlobalPlanner.cfg's defaults never apply.
  // A value outside the .cfg's range is refused, not clamped.
  harmonic_nav::GlobalPlannerConfig c;
  currentConfig(c);
  checkConfigRange(pnh_, c, "cfg/GlobalPlanner.cfg");
  reconfigure_ = std::make_unique<dynamic_reconfigure::Server<harmonic_nav::GlobalPlannerConfig>>(
      reconfigure_mutex_, pnh_);
  reconfigure_->updateConfig(c);
  reconfigure_->setCallback([this](harmonic_nav::GlobalPlannerConfig& config, std::uint32_t level) {
    onReconfigure(config, level);
  });
  ROS_INFO_STREAM("global_planner: " << nav::toString(options_.method) << ", default_tolerance "
                                     << options_.default_tolerance << " m, robot_radius "
                                     << cspace_options_.robot_radius << " m, obstacle layer "
                                     << (use_scan_ ? "on the scan" : "off"));
}

void GlobalPlannerNode::resetHitsLocked(const harmonic_nav::CSpace& cs, bool keep_hits) {
  if (!keep_hits || hits_.info().width != cs.cls.info().width ||
      hits_.info().height != cs.cls.info().height) {
    hits_.setMap(cs);
    plan_cells_ = harmonic_nav::Grid<std::uint8_t>(cs.cls.info(), 0);
  }
  hits_dirty_ = true;
}

void GlobalPlannerNode::applyHitsLocked() {
  if (!hits_dirty_ || !planner_) return;
  planner_->setMask(hits_.mask());
  hits_dirty_ = false;
}

void GlobalPlannerNode::onScan(const sensor_msgs::LaserScan::ConstPtr& msg) {
  Pose2D laser;
  try {
    laser = fromRos(
        tf_.lookupTransform(global_frame_, msg->header.frame_id, msg->header.stamp,
                            ros::Duration(0.1))
            .transform);
  } catch (const std::exception& e) {
    ROS_WARN_STREAM_THROTTLE(5.0, "global_planner: scan dropped: " << e.what());
    return;
  }
  std::vector<Pose2D> returns, misses;
  scanPoints(*msg, laser, returns, misses);
  const double t = (ros::WallTime::now() - start_).toSec();
  bool blocked = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!planner_) return;
    const std::uint64_t before = hits_.version();
    hits_.expireDue(t);
    const nav::HitLayer::Added a = hits_.add(returns, t);
    hits_.clearAlongBeams(laser, returns, misses);
    if (hits_.version() != before) hits_dirty_ = true;
    // New hits on the last plan, away from the laser (the robot may stand in their margin):
    // the plan is blocked.
    const harmonic_nav::GridInfo& gi = hits_.info();
    for (const harmonic_nav::Cell& c : a.cells) {
      const Pose2D w = gi.cellCentre(c);
      if (plan_cells_[c] && std::hypot(w.x - laser.x, w.y - laser.y) > 2.0 * hits_.hitRadius())
        blocked = true;
    }
    plan_blocked_ = (plan_blocked_ || blocked) && has_goal_;
    blocked = plan_blocked_ && t - last_blocked_replan_ >= 0.25;
    if (blocked) last_blocked_replan_ = t, plan_blocked_ = false;
  }
  if (blocked) {
    ROS_INFO("global_planner: laser hits block the plan: replanning");
    planAndPublish();
  }
}

void GlobalPlannerNode::onReplanRequest(const std_msgs::Empty::ConstPtr&) {
  ROS_INFO("global_planner: replan requested");
  planAndPublish();
}

void GlobalPlannerNode::onCleared(const geometry_msgs::PolygonStamped::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!planner_) return;
  const std::size_t before = hits_.count();
  if (msg->polygon.points.empty()) {
    hits_.clear();
  } else {  // the square kept: its centre and side from the corners
    double x0 = HUGE_VAL, x1 = -HUGE_VAL, y0 = HUGE_VAL, y1 = -HUGE_VAL;
    for (const geometry_msgs::Point32& p : msg->polygon.points) {
      x0 = std::min(x0, double(p.x)), x1 = std::max(x1, double(p.x));
      y0 = std::min(y0, double(p.y)), y1 = std::max(y1, double(p.y));
    }
    hits_.clearOutside(0.5 * (x0 + x1), 0.5 * (y0 + y1), std::max(x1 - x0, y1 - y0));
  }
  hits_dirty_ = true;
  ROS_INFO_STREAM("global_planner: the local planner cleared its costmaps: "
                  << before - hits_.count() << " laser-hit cells cleared");
}

void GlobalPlannerNode::onCostmapTimer(const ros::WallTimerEvent&) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!planner_ || costmap_pub_.getNumSubscribers() == 0) return;
  if (hits_.version() == costmap_version_) return;
  costmap_version_ = hits_.version();
  const harmonic_nav::CSpace& cs = planner_->cspace();
  costmap_pub_.publish(
      costmapGrid(layeredCosts(cs.cost, cs.cls.info(),
                               [this](const harmonic_nav::Cell& c) { return hits_.isHit(c); }),
                  global_frame_, ros::Time::now()));
}

void GlobalPlannerNode::currentConfig(harmonic_nav::GlobalPlannerConfig& c) const {
  c.planner = nav::toString(options_.method);
  c.default_tolerance = options_.default_tolerance;
  c.alpha = options_.path_transform.alpha;
  c.influence_distance = options_.path_transform.influence_distance;
  c.planner_frequency = planner_frequency_;
  c.robot_radius = cspace_options_.robot_radius;
  c.cspace_tolerance = cspace_options_.tolerance;
  c.inflation_radius = cspace_options_.inflation_radius;
}

void GlobalPlannerNode::setPlannerFrequency(double hz) {
  if (!(hz >= 0.0) || !std::isfinite(hz))
    throw std::invalid_argument("planner_frequency must be >= 0 [Hz] (got " + std::to_string(hz) +
                                ")");
  planner_frequency_ = hz;
  replan_timer_.stop();
  if (hz > 0.0)
    replan_timer_ =
        nh_.createTimer(ros::Duration(1.0 / hz), &GlobalPlannerNode::onReplanTimer, this);
}

void GlobalPlannerNode::onReplanTimer(const ros::TimerEvent&) { planAndPublish(); }

void GlobalPlannerNode::onReconfigure(harmonic_nav::GlobalPlannerConfig& config, std::uint32_t) {
  nav::GlobalPlannerOptions o = options_;
  harmonic_nav::CSpaceOptions cs = cspace_options_;
  try {
    o.method = nav::globalMethodFromString(config.planner);
    o.default_tolerance = config.default_tolerance;
    o.path_transform.alpha = config.alpha;
    o.path_transform.influence_distance = config.influence_distance;
    o.validate();
    cs.robot_radius = config.robot_radius;
    cs.tolerance = config.cspace_tolerance;
    cs.inflation_radius = config.inflation_radius;
    cs.validate();
    const bool rebuild = cs.robot_radius != cspace_options_.robot_radius ||
                         cs.tolerance != cspace_options_.tolerance ||
                         cs.inflation_radius != cspace_options_.inflation_radius;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (planner_) {
        const harmonic_nav::CSpace space = rebuild && last_map_
                                               ? harmonic_nav::buildCSpace(fromRos(*last_map_), cs)
                                               : planner_->cspace();
        planner_ = std::make_unique<nav::GlobalPlanner>(space, o);
        resetHitsLocked(space, !rebuild);
      }
      options_ = o;
      cspace_options_ = cs;
    }
    if (config.planner_frequency != planner_frequency_)
      setPlannerFrequency(config.planner_frequency);
    ROS_INFO_STREAM("global_planner: reconfigured: "
                    << nav::toString(o.method) << ", default_tolerance " << o.default_tolerance
                    << " m, planner_frequency " << planner_frequency_ << " Hz, robot_radius "
                    << cs.robot_radius << " m" << (rebuild ? " (C-space rebuilt)" : ""));
  } catch (const std::exception& e) {
    ROS_WARN_STREAM("global_planner: reconfigure refused: " << e.what());
    currentConfig(config);  // show the values in force again
    return;
  }
  planAndPublish();
}

void GlobalPlannerNode::onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg) {
  try {
    harmonic_nav::CSpaceOptions cs_options;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      cs_options = cspace_options_;
    }
    const harmonic_nav::CSpace cs = harmonic_nav::buildCSpace(fromRos(*msg), cs_options);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      last_map_ = msg;
      if (planner_)
        planner_->setMap(cs);
      else
        planner_ = std::make_unique<nav::GlobalPlanner>(cs, options_);
      resetHitsLocked(cs, false);  // a new map: the hits are dropped
      costmap_version_ = ~std::uint64_t{0};
    }
    ROS_INFO_STREAM("global_planner: map " << msg->info.width << " x " << msg->info.height << ": "
                                           << cs.summary());
    planAndPublish();  // replan the last goal on the new map
  } catch (const std::exception& e) {
    ROS_ERROR_STREAM("global_planner: map refused: " << e.what());
  }
}

bool GlobalPlannerNode::toGlobal(const geometry_msgs::PoseStamped& in, Pose2D& out,
                                 std::string& error) {
  try {
    geometry_msgs::PoseStamped g = in;
    if (!in.header.frame_id.empty() && in.header.frame_id != global_frame_)
      g = tf_.transform(in, global_frame_, ros::Duration(0.5));
    out = fromRos(g.pose);
    return true;
  } catch (const std::exception& e) {
    error = std::string("transform to ") + global_frame_ + " failed: " + e.what();
    return false;
  }
}

bool GlobalPlannerNode::robotPose(Pose2D& pose, std::string& error) {
  try {
    pose = fromRos(
        tf_.lookupTransform(global_frame_, robot_base_frame_, ros::Time(0), ros::Duration(0.5))
            .transform);
    return true;
  } catch (const std::exception& e) {
    error = std::string("robot pose unavailable: ") + e.what();
    return false;
  }
}

void GlobalPlannerNode::onGoal(const geometry_msgs::PoseStamped::ConstPtr& msg) {
  std::string error;
  Pose2D g;
  if (!toGlobal(*msg, g, error)) {
    ROS_WARN_STREAM("global_planner: goal refused: " << error);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    goal_ = g;
    has_goal_ = true;
  }
  planAndPublish();
}

void GlobalPlannerNode::planAndPublish() {
  Pose2D start, goal;
  std::string error;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!has_goal_ || !planner_) return;
    goal = goal_;
  }
  if (!robotPose(start, error)) {
    ROS_WARN_STREAM("global_planner: " << error);
    return;
  }
  nav::GlobalPlanResult r;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    applyHitsLocked();
    r = planner_->plan(start, goal);
    publishPotentialLocked(r, goal);
    if (plan_cells_.info().width == planner_->cspace().cls.info().width) {
      plan_cells_.fill(0);
      for (const harmonic_nav::Cell& c : r.plan.cells) plan_cells_[c] = 1;
    }
  }
  if (!r.found()) ROS_WARN_STREAM("global_planner: no plan: " << r.summary());
  plan_pub_.publish(toRos(r.poses, global_frame_, ros::Time::now()));  // empty when none
}

void GlobalPlannerNode::publishPotentialLocked(const nav::GlobalPlanResult& r, const Pose2D& goal) {
  if (potential_pub_.getNumSubscribers() == 0) return;
  // navfn's potential: the cost to the goal used (the goal itself when no plan was found) from
  // every cell, on the rank scale of potentialGrid (0 at the goal .. 100 the farthest reached).
  harmonic_nav::Cell g = r.plan.goal_used;
  if (!r.found() && !planner_->cspace().cls.info().worldToCell(goal.x, goal.y, g)) return;
  const harmonic_nav::Grid<double> cost = planner_->potential(g);
  harmonic_nav::Grid<double> log_u(cost.info(), -HUGE_VAL);
  for (std::size_t i = 0; i < cost.size(); ++i)
    if (std::isfinite(cost[i])) log_u[i] = -cost[i];
  potential_pub_.publish(potentialGrid(log_u, global_frame_, ros::Time::now()));
}

bool GlobalPlannerNode::onMakePlan(nav_msgs::GetPlan::Request& req,
                                   nav_msgs::GetPlan::Response& res) {
  res.plan.header.frame_id = global_frame_;
  res.plan.header.stamp = ros::Time::now();
  std::string error;
  Pose2D start, goal;
  if (!toGlobal(req.start, start, error) || !toGlobal(req.goal, goal, error)) {
    ROS_WARN_STREAM("global_planner: make_plan: " << error);
    return true;  // an empty plan, as navfn answers
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (!planner_) {
    ROS_WARN("global_planner: make_plan before any map");
    return true;
  }
  applyHitsLocked();
  const nav::GlobalPlanResult r =
      planner_->plan(start, goal, req.tolerance > 0.0f ? req.tolerance : -1.0);
  publishPotentialLocked(r, goal);
  if (!r.found()) {
    ROS_WARN_STREAM("global_planner: make_plan: " << r.summary());
    return true;
  }
  res.plan = toRos(r.poses, global_frame_, res.plan.header.stamp);
  return true;
}

}  // namespace harmonic_nav_ros
