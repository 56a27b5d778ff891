#include "harmonic_nav/ros/local_planner_node.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <visualization_msgs/Marker.h>

#include "harmonic_nav/core/sim/kinematics.hpp"
#include "harmonic_nav/ros/conversions.hpp"
#include "harmonic_nav/ros/global_planner_node.hpp"
#include "harmonic_nav/ros/params.hpp"

namespace harmonic_nav_ros {

using harmonic_nav::Pose2D;
namespace nav = harmonic_nav::navigation;

void readParams(const ros::NodeHandle& nh, nav::LocalWindowOptions& o) {
  readParam(nh, "window_size", o.size);
  readParam(nh, "window_resolution", o.resolution);
  readParam(nh, "recentre_margin", o.recentre_margin);
  readParam(nh, "xy_goal_tolerance", o.xy_goal_tolerance);
  readParam(nh, "yaw_goal_tolerance", o.yaw_goal_tolerance);
  readParam(nh, "lookahead", o.lookahead);
  readParam(nh, "progress_distance", o.progress_distance);
  readParam(nh, "progress_timeout", o.progress_timeout);
  readParam(nh, "heading_gain", o.heading_gain);
  readParam(nh, "turn_in_place_angle", o.turn_in_place_angle);
  readParam(nh, "slowdown_distance", o.slowdown_distance);
  readParam(nh, "min_vel_theta", o.min_vel_theta);
  readParam(nh, "hit_lifetime", o.hit_lifetime);
  readParam(nh, "hit_radius", o.hit_radius);
  readParams(nh, o.limits);
  std::string method = harmonic_nav::harmonic::toString(o.solver.method);
  readParam(nh, "solver_method", method);
  o.solver.method = harmonic_nav::harmonic::methodFromString(method);
  readParam(nh, "residual_tolerance", o.solver.residual_tolerance);
  o.validate();
}

void HarmonicControllerOptions::validate() const {
  if (!(solve_budget_ms > 0.0) || !std::isfinite(solve_budget_ms))
    throw std::invalid_argument("HarmonicControllerOptions.solve_budget_ms must be > 0 (got " +
                                std::to_string(solve_budget_ms) + ")");
  if (!(visualization_rate >= 0.0) || !std::isfinite(visualization_rate))
    throw std::invalid_argument("HarmonicControllerOptions.visualization_rate must be >= 0 (got " +
                                std::to_string(visualization_rate) + ")");
  if (global_frame.empty()) throw std::invalid_argument("HarmonicControllerOptions.global_frame must not be empty");
}

void readParams(const ros::NodeHandle& nh, HarmonicControllerOptions& o) {
  readParam(nh, "solve_budget_ms", o.solve_budget_ms);
  readParam(nh, "visualization_rate", o.visualization_rate);
  readParam(nh, "use_scan", o.use_scan);
  readParam(nh, "global_frame", o.global_frame);
  o.validate();
}

HarmonicController::HarmonicController(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh), pnh_(pnh), listener_(tf_) {
  readParams(pnh_, window_options_);
  readParams(pnh_, cspace_options_);
  readParams(pnh_, options_);
  start_ = last_update_ = last_viz_ = ros::WallTime::now();
  potential_pub_ = pnh_.advertise<nav_msgs::OccupancyGrid>("potential", 1);
  local_plan_pub_ = pnh_.advertise<nav_msgs::Path>("local_plan", 1);
  global_plan_pub_ = pnh_.advertise<nav_msgs::Path>("global_plan", 1, true);
  window_pub_ = pnh_.advertise<visualization_msgs::Marker>("window", 1);
  diag_pub_ = nh_.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
  map_sub_ = nh_.subscribe("map", 1, &HarmonicController::onMap, this);
  if (options_.use_scan) scan_sub_ = nh_.subscribe("scan", 5, &HarmonicController::onScan, this);
  solver_thread_ = std::thread(&HarmonicController::solverLoop, this);
}

HarmonicController::~HarmonicController() {
  running_ = false;
  if (solver_thread_.joinable()) solver_thread_.join();
}

void HarmonicController::onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg) {
  try {
    const harmonic_nav::CSpace cs = harmonic_nav::buildCSpace(fromRos(*msg), cspace_options_);
    std::lock_guard<std::mutex> lock(mutex_);
    if (window_)
      window_->setMap(cs);
    else
      window_ = std::make_unique<nav::LocalWindow>(cs, window_options_);
    ROS_INFO_STREAM("local_planner: map " << msg->info.width << " x " << msg->info.height << ": " << cs.summary());
  } catch (const std::exception& e) {
    ROS_ERROR_STREAM("local_planner: map refused: " << e.what());
  }
}

void HarmonicController::onScan(const sensor_msgs::LaserScan::ConstPtr& msg) {
  Pose2D laser;
  try {
    laser = fromRos(tf_.lookupTransform(options_.global_frame, msg->header.frame_id, msg->header.stamp,
                                        ros::Duration(0.1)).transform);
  } catch (const std::exception& e) {
    ROS_WARN_STREAM_THROTTLE(5.0, "local_planner: scan dropped: " << e.what());
    return;
  }
  std::vector<Pose2D> hits;
  for (std::size_t i = 0; i < msg->ranges.size(); ++i) {
    const double r = msg->ranges[i];
    if (!std::isfinite(r) || r < msg->range_min || r >= msg->range_max) continue;
    const double a = msg->angle_min + static_cast<double>(i) * msg->angle_increment;
    hits.push_back(harmonic_nav::sim::compose(laser, Pose2D{r * std::cos(a), r * std::sin(a), 0.0}));
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (window_) window_->addHits(hits, (ros::WallTime::now() - start_).toSec());
}

void HarmonicController::solverLoop() {
  while (running_ && ros::ok()) {
    bool worked = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (window_ && window_->hasGoal() && !window_->converged()) {
        harmonic_nav::harmonic::Budget b;
        b.time_ms = options_.solve_budget_ms;
        window_->solve(b);
        worked = true;
      }
    }
    if (!worked) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    else std::this_thread::yield();
  }
}

void HarmonicController::setGoal(const Pose2D& goal) {
  std::lock_guard<std::mutex> lock(mutex_);
  goal_ = goal;
  goal_pending_ = true;
  if (window_) window_->cancel();
}

ControlStep HarmonicController::update(const Pose2D& pose) {
  ControlStep out;
  const ros::WallTime now = ros::WallTime::now();
  const double t = (now - start_).toSec();
  const double dt = std::min(0.5, std::max(0.0, (now - last_update_).toSec()));
  last_update_ = now;
  nav::NavStep s;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!window_) {
      out.message = "waiting for the map";
      return out;
    }
    if (goal_pending_) {
      goal_pending_ = false;
      s = window_->setGoal(goal_, pose, t);
      if (s.status == nav::NavStatus::kUnreachable) {
        out.status = ControlStep::Status::kFailed;
        out.message = s.summary;
        return out;
      }
      global_plan_pub_.publish([&] {
        std::vector<Pose2D> pts;
        for (const auto& c : window_->globalPath()) pts.push_back(window_->globalInfo().cellCentre(c));
        return toRos(pts, options_.global_frame, ros::Time::now());
      }());
    }
    s = window_->step(pose, t, dt);
  }
  out.cmd = s.cmd;
  out.message = s.summary;
  switch (s.status) {
    case nav::NavStatus::kReached: out.status = ControlStep::Status::kReached; break;
    case nav::NavStatus::kUnreachable:
    case nav::NavStatus::kNoProgress:
    case nav::NavStatus::kIdle: out.status = ControlStep::Status::kFailed; break;
    default: out.status = ControlStep::Status::kRunning;
  }
  if (options_.visualization_rate > 0.0 && (now - last_viz_).toSec() >= 1.0 / options_.visualization_rate) {
    last_viz_ = now;
    publishVisualization(pose);
  }
  return out;
}

void HarmonicController::publishVisualization(const Pose2D& pose) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!window_ || !window_->windowValid()) return;
  const ros::Time stamp = ros::Time::now();
  const harmonic_nav::GridInfo& wi = window_->windowInfo();
  // The potential on a rank scale: 0 at the goal .. 100 the farthest reached cell; -1 elsewhere.
  const harmonic_nav::Grid<double>& lu = window_->logField();
  if (!lu.empty()) {
    std::vector<std::pair<double, std::size_t>> v;
    for (std::size_t i = 0; i < lu.size(); ++i)
      if (lu[i] > harmonic_nav::harmonic::kNegInf) v.emplace_back(-lu[i], i);
    std::sort(v.begin(), v.end());
    harmonic_nav::OccupancyGrid g(wi, harmonic_nav::occupancy::kUnknown);
    for (std::size_t k = 0; k < v.size(); ++k)
      g[v[k].second] = static_cast<std::int8_t>(v.size() > 1 ? (100 * k) / (v.size() - 1) : 0);
    potential_pub_.publish(toRos(g, options_.global_frame, stamp));
  }
  local_plan_pub_.publish(toRos(window_->localPlan(pose), options_.global_frame, stamp));
  visualization_msgs::Marker m;
  m.header.frame_id = options_.global_frame;
  m.header.stamp = stamp;
  m.ns = "local_window";
  m.id = 0;
  m.type = visualization_msgs::Marker::LINE_STRIP;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.scale.x = 0.02;
  m.color.r = 0.1f;
  m.color.g = 0.6f;
  m.color.b = 1.0f;
  m.color.a = 1.0f;
  const double corners[5][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0, 0}};
  for (const auto& c : corners) {
    geometry_msgs::Point p;
    wi.gridToWorld(c[0] * wi.width, c[1] * wi.height, p.x, p.y);
    m.points.push_back(p);
  }
  window_pub_.publish(m);

  // The solver's state on /diagnostics (at the visualisation rate).
  const harmonic_nav::harmonic::SolveResult& r = window_->lastSolve();
  diagnostic_msgs::DiagnosticArray d;
  d.header.stamp = stamp;
  diagnostic_msgs::DiagnosticStatus st;
  st.name = ros::this_node::getName() + ": harmonic window";
  st.hardware_id = "local_planner";
  st.level = diagnostic_msgs::DiagnosticStatus::OK;
  st.message = r.summary();
  auto kv = [&st](const std::string& k, const std::string& v) {
    diagnostic_msgs::KeyValue x;
    x.key = k;
    x.value = v;
    st.values.push_back(x);
  };
  kv("solver status", harmonic_nav::harmonic::toString(r.status));
  kv("iterations (total)", std::to_string(r.total_iterations));
  kv("residual", std::to_string(r.residual));
  kv("descent certified", r.descent_certified ? "true" : "false");
  kv("unknowns", std::to_string(r.unknowns));
  kv("window cells", std::to_string(wi.width) + " x " + std::to_string(wi.height));
  kv("sub-goal is the goal", window_->subGoalIsGoal() ? "true" : "false");
  kv("laser-hit cells", std::to_string(window_->hitCells()));
  d.status.push_back(st);
  diag_pub_.publish(d);
}

}  // namespace harmonic_nav_ros
