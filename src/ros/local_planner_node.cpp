#include "harmonic_nav/ros/local_planner_node.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <map_msgs/OccupancyGridUpdate.h>
#include <move_base_msgs/MoveBaseActionGoal.h>
#include <move_base_msgs/RecoveryStatus.h>
#include <std_msgs/Empty.h>

#include "harmonic_nav/core/error.hpp"

#include "harmonic_nav/core/sim/kinematics.hpp"
#include "harmonic_nav/ros/conversions.hpp"
#include "harmonic_nav/ros/global_planner_node.hpp"
#include "harmonic_nav/ros/markers.hpp"
#include "harmonic_nav/ros/params.hpp"

namespace harmonic_nav_ros {

using harmonic_nav::Pose2D;
namespace nav = harmonic_nav::navigation;


double LatencyStats::median() const {
  if (samples.empty()) return 0.0;
  std::vector<double> v(samples.begin(), samples.end());
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
double LatencyStats::max() const {
  return samples.empty() ? 0.0 : *std::max_element(samples.begin(), samples.end());
}

void HarmonicControllerOptions::validate() const {
  if (!(solve_budget_ms > 0.0) || !std::isfinite(solve_budget_ms))
    throw std::invalid_argument("HarmonicControllerOptions.solve_budget_ms must be > 0 (got " +
                                std::to_string(solve_budget_ms) + ")");
  if (!(visualization_rate >= 0.0) || !std::isfinite(visualization_rate))
    throw std::invalid_argument("HarmonicControllerOptions.visualization_rate must be >= 0 (got " +
                                std::to_string(visualization_rate) + ")");
  if (global_frame.empty())
    throw std::invalid_argument("HarmonicControllerOptions.global_frame must not be empty");
  if (!(costmap_publish_frequency > 0.0) || !std::isfinite(costmap_publish_frequency))
    throw std::invalid_argument(
        "HarmonicControllerOptions.costmap_publish_frequency must be > 0 [Hz] (got " +
        std::to_string(costmap_publish_frequency) + ")");
  if (!(recovery_rotation_speed > 0.0) || !std::isfinite(recovery_rotation_speed))
    throw std::invalid_argument(
        "HarmonicControllerOptions.recovery_rotation_speed must be > 0 [rad/s] (got " +
        std::to_string(recovery_rotation_speed) + ")");
  if (gradient_spacing < 1)
    throw std::invalid_argument("HarmonicControllerOptions.gradient_spacing must be >= 1 (got " +
                                std::to_string(gradient_spacing) + ")");
}


namespace {
/// The run-time tunables of cfg/LocalPlanner.cfg as the options hold them (the server starts
/// from the node's parameters, and a refused change is put back).
void toConfig(const nav::LocalWindowOptions& o, harmonic_nav::LocalPlannerConfig& c) {
  c.window_size = o.size;
  c.xy_goal_tolerance = o.xy_goal_tolerance;
  c.yaw_goal_tolerance = o.yaw_goal_tolerance;
  c.max_vel_x = o.limits.max_vel_x;
  c.max_vel_theta = o.limits.max_vel_theta;
  c.lookahead = o.lookahead;
  c.steering_law = harmonic_nav::steering::toString(o.steering_law);
  c.approach = o.approach;
}
}  // namespace

HarmonicController::HarmonicController(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh), pnh_(pnh), listener_(tf_) {
  readParams(pnh_, base_options_);
  readParams(pnh_, cspace_options_);
  readParams(pnh_, options_);
  readParams(pnh_, recovery_options_, cspace_options_.robot_radius);
  recovery_.setOptions(recovery_options_);
  warnIgnoredMoveBaseParams(pnh_);
  start_ = last_update_ = last_viz_ = ros::WallTime::now();
  make_plan_srv_ = pnh_.advertiseService("make_plan", &HarmonicController::onMakePlan, this);
  clear_costmaps_srv_ =
      pnh_.advertiseService("clear_costmaps", &HarmonicController::onClearCostmaps, this);
  global_costmap_pub_ = pnh_.advertise<nav_msgs::OccupancyGrid>("global_costmap/costmap", 1, true);
  global_costmap_updates_pub_ =
      pnh_.advertise<map_msgs::OccupancyGridUpdate>("global_costmap/costmap_updates", 5);
  local_costmap_pub_ = pnh_.advertise<nav_msgs::OccupancyGrid>("local_costmap/costmap", 1, true);
  local_costmap_updates_pub_ =
      pnh_.advertise<map_msgs::OccupancyGridUpdate>("local_costmap/costmap_updates", 5);
  recovery_status_pub_ = pnh_.advertise<move_base_msgs::RecoveryStatus>("recovery_status", 5);
  cleared_pub_ = pnh_.advertise<geometry_msgs::PolygonStamped>("costmaps_cleared", 5);
  costmap_timer_ = pnh_.createWallTimer(ros::WallDuration(1.0 / options_.costmap_publish_frequency),
                                        &HarmonicController::onCostmapTimer, this);
  potential_pub_ = pnh_.advertise<nav_msgs::OccupancyGrid>("potential", 1);
  local_plan_pub_ = pnh_.advertise<nav_msgs::Path>("local_plan", 1);
  global_plan_pub_ = pnh_.advertise<nav_msgs::Path>("global_plan", 1, true);
  window_pub_ = pnh_.advertise<visualization_msgs::Marker>("window", 1);
  gradient_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("gradient", 1);
  diag_pub_ = nh_.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
  task_status_pub_ = pnh_.advertise<std_msgs::String>("task_status", 5, true);
  map_sub_ = nh_.subscribe("map", 1, &HarmonicController::onMap, this);
  if (options_.use_scan) scan_sub_ = nh_.subscribe("scan", 5, &HarmonicController::onScan, this);
  task_sub_ = pnh_.subscribe("task_command", 5, &HarmonicController::onTaskCommand, this);
  if (options_.use_global_plan) {
    plan_sub_ = nh_.subscribe("global_planner/plan", 1, &HarmonicController::onGlobalPlan, this);
    replan_pub_ = pnh_.advertise<std_msgs::Empty>("global_replan", 5);
  }
  // Start the reconfigure server from the options read, so that cfg/LocalPlanner.cfg's
  // defaults never apply; a value outside the .cfg's range is refused, not clamped.
  harmonic_nav::LocalPlannerConfig c;
  toConfig(base_options_, c);
  checkConfigRange(pnh_, c, "cfg/LocalPlanner.cfg");
  reconfigure_ = std::make_unique<dynamic_reconfigure::Server<harmonic_nav::LocalPlannerConfig>>(
      reconfigure_mutex_, pnh_);
  reconfigure_->updateConfig(c);
  reconfigure_->setCallback([this](harmonic_nav::LocalPlannerConfig& config, std::uint32_t level) {
    onReconfigure(config, level);
  });
  solver_thread_ = std::thread(&HarmonicController::solverLoop, this);
}

nav::LocalWindowOptions HarmonicController::goalOptions() const {
  nav::LocalWindowOptions o = base_options_;
  if (!task_.active) return o;
  namespace hs = harmonic_nav::steering;
  const hs::TaskGoal g = hs::taskGoal(task_.command);  // the rule the CLI's --task follows too
  o.approach = g.approach;
  o.ignore_goal_yaw = g.position_only;
  if (g.clear_bias) o.bias = hs::Preposition::kNone;
  if (g.bias != hs::Preposition::kNone) o.bias = g.bias;
  if (g.speed_cap > 0.0) o.limits.max_vel_x = std::min(g.speed_cap, base_options_.limits.max_vel_x);
  return o;
}

void HarmonicController::onReconfigure(harmonic_nav::LocalPlannerConfig& config, std::uint32_t) {
  std::lock_guard<std::mutex> lock(mutex_);
  nav::LocalWindowOptions o = base_options_;
  o.size = config.window_size;
  o.recentre_margin = std::min(o.recentre_margin, 0.45 * o.size);
  o.xy_goal_tolerance = config.xy_goal_tolerance;
  o.yaw_goal_tolerance = config.yaw_goal_tolerance;
  o.limits.max_vel_x = config.max_vel_x;
  o.limits.max_vel_theta = config.max_vel_theta;
  o.min_vel_theta = std::min(o.min_vel_theta, o.limits.max_vel_theta);
  o.lookahead = config.lookahead;
  try {
    o.steering_law = harmonic_nav::steering::parseLaw(config.steering_law);
    o.approach = config.approach;
    if (o.approach) o.bias = harmonic_nav::steering::Preposition::kNone;
    o.validate();
    base_options_ = o;
    if (window_) window_->setOptions(goalOptions());
    ROS_INFO_STREAM("local_planner: reconfigured: window_size "
                    << o.size << ", xy_goal_tolerance " << o.xy_goal_tolerance
                    << ", yaw_goal_tolerance " << o.yaw_goal_tolerance << ", max_vel_x "
                    << o.limits.max_vel_x << ", max_vel_theta " << o.limits.max_vel_theta
                    << ", lookahead " << o.lookahead << ", steering_law " << config.steering_law
                    << ", approach " << (o.approach ? "true" : "false"));
  } catch (const std::invalid_argument& e) {
    ROS_WARN_STREAM("local_planner: reconfigure refused: " << e.what());
    toConfig(base_options_, config);
  }
}

void HarmonicController::onGlobalPlan(const nav_msgs::Path::ConstPtr& msg) {
  std::vector<Pose2D> pts;
  for (const auto& p : msg->poses) pts.push_back(fromRos(p.pose));
  std::lock_guard<std::mutex> lock(mutex_);
  // Only a plan made for the current goal (the planner plans on move_base/current_goal).
  if (msg->header.frame_id != options_.global_frame || msg->header.stamp < goal_started_) return;
  plan_ = std::move(pts);
  plan_new_ = true;
}

void HarmonicController::onTaskCommand(const std_msgs::String::ConstPtr& msg) {
  namespace hs = harmonic_nav::steering;
  std_msgs::String status;
  hs::TaskCommand cmd;
  try {
    cmd = hs::parseTaskCommand(msg->data);
  } catch (const std::exception& e) {
    status.data = std::string("rejected: ") + e.what();
    ROS_WARN_STREAM("local_planner: task command '" << msg->data << "' " << status.data);
    task_status_pub_.publish(status);
    return;
  }
  if (!submit_goal_) {
    status.data = "rejected: no move_base server runs this controller";
    task_status_pub_.publish(status);
    return;
  }
  std::string id;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    pending_task_.active = true;
    pending_task_.command = cmd;
    // The goal id identifies the task's goal when the server hands it to beginGoal().
    id = "task_command_" + std::to_string(++task_count_);
    pending_task_id_ = id;
  }
  // In-process: the goal runs like a client's (action status, feedback, cancel by its id).
  submit_goal_(toRosStamped(cmd.destination, options_.global_frame, ros::Time::now()), id);
  std::ostringstream s;
  s << "accepted: " << id << ": " << cmd.verb << " (" << cmd.destination.x << ", "
    << cmd.destination.y << ")";
  if (cmd.has_approach) s << ", approach heading " << hs::deg(cmd.destination.yaw) << " deg";
  else if (cmd.direction != hs::Preposition::kNone) s << ", bias " << hs::toString(cmd.direction);
  if (cmd.speed > 0.0) s << ", speed " << cmd.speed << " m/s";
  status.data = s.str();
  ROS_INFO_STREAM("local_planner: task command '" << msg->data << "' " << status.data);
  task_status_pub_.publish(status);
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
      window_ = std::make_unique<nav::LocalWindow>(cs, goalOptions());
    planner_ = std::make_unique<nav::GlobalPlanner>(cs);
    static_cost_ = cs.cost;
    publishCostmapsLocked(true);
    ROS_INFO_STREAM("local_planner: map " << msg->info.width << " x " << msg->info.height << ": "
                                          << cs.summary());
  } catch (const std::exception& e) {
    ROS_ERROR_STREAM("local_planner: map refused: " << e.what());
  }
}

void HarmonicController::onScan(const sensor_msgs::LaserScan::ConstPtr& msg) {
  Pose2D laser;
  try {
    laser = fromRos(tf_.lookupTransform(options_.global_frame, msg->header.frame_id,
                                        msg->header.stamp, ros::Duration(0.1))
                        .transform);
  } catch (const std::exception& e) {
    ROS_WARN_STREAM_THROTTLE(5.0, "local_planner: scan dropped: " << e.what());
    return;
  }
  // Returns are hits; beams without one clear up to range_max. Every beam clears the hit cells
  // it passes through.
  std::vector<Pose2D> hits, misses;
  scanPoints(*msg, laser, hits, misses);
  std::lock_guard<std::mutex> lock(mutex_);
  if (!window_) return;
  const std::uint64_t before = window_->windowMapVersion();
  const nav::LocalWindow::ScanUpdate u =
      window_->addScan(laser, hits, misses, (ros::WallTime::now() - start_).toSec());
  scan_cleared_ += u.cleared;
  // Latency: the first scan that changed the window since the last command on a field with it.
  if (window_->hasGoal() && !goal_pending_ && window_->windowMapVersion() != before &&
      !hit_pending_) {
    hit_pending_ = true;
    hit_stamp_ = msg->header.stamp;
    hit_version_ = window_->windowMapVersion();
    hit_seen_ = ros::Time::now();
    hit_solved_ = ros::Time();
  }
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
        if (hit_pending_ && hit_solved_.isZero() && window_->fieldMapVersion() >= hit_version_)
          hit_solved_ = ros::Time::now();
      }
    }
    if (!worked) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    else std::this_thread::yield();
  }
}

void HarmonicController::startGoalLocked(const Pose2D& goal) {
  goal_ = goal;
  goal_pending_ = true;
  hit_pending_ = false;
  blocked_ = false;
  plan_new_ = false;
  replan_wanted_ = false;
  goal_started_ = ros::Time::now();
  if (window_) window_->cancel();
}

void HarmonicController::setGoal(const Pose2D& goal) {
  std::lock_guard<std::mutex> lock(mutex_);
  task_.active = false;
  startGoalLocked(goal);
}

void HarmonicController::beginGoal(const Pose2D& goal,
                                   const geometry_msgs::PoseStamped& /*request*/,
                                   const std::string& goal_id) {
  std::lock_guard<std::mutex> lock(mutex_);
  // A task command's own goal (submitted by onTaskCommand under its id)?
  const bool is_task = pending_task_.active && goal_id == pending_task_id_;
  task_ = is_task ? pending_task_ : TaskOverrides{};
  if (is_task) pending_task_.active = false;
  startGoalLocked(goal);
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
      // The goal is set (planned) by recoveryStepLocked below, which retries it as move_base does.
      goal_pending_ = false;
      window_->setOptions(goalOptions());
      recovery_.start(t, pose.x, pose.y);
      rotating_ = false;
      replanning_ = true;
      plan_failed_ = false;
      next_retry_ = t;
    }
    if (plan_new_ && window_->hasGoal()) {
      plan_new_ = false;
      std::string why;
      if (window_->setGlobalPath(plan_, pose, why)) {
        ROS_INFO_STREAM("local_planner: following global_planner/plan (" << plan_.size()
                                                                         << " poses)");
      } else {
        ROS_WARN_STREAM("local_planner: global_planner/plan not used ("
                        << why << "); the window's own Dijkstra path stays");
        // A plan through hits the global planner had not seen yet: ask again (below).
        if (why.rfind("crosses a blocked cell", 0) == 0) replan_wanted_ = true;
      }
    }
    const bool was_external = window_->externalPath() && window_->hasGoal();
    const bool stepped = recoveryStepLocked(pose, t, dt, s, out);
    // The window dropped the global plan for its own path: laser hits block the plan.
    if (was_external && window_->hasGoal() && !window_->externalPath()) {
      ROS_INFO_STREAM("local_planner: laser hits block global_planner/plan: asking for a new "
                      "plan, following the window's own path meanwhile");
      replan_wanted_ = true;
    }
    if (replan_wanted_ && options_.use_global_plan && t - last_replan_request_ >= 0.5) {
      replan_wanted_ = false;
      last_replan_request_ = t;
      replan_pub_.publish(std_msgs::Empty());
    }
    if (!stepped) return out;  // planning, a recovery, or the abort
    phase_ = s.approach_phase;
    // The command returned now goes out on cmd_vel right after (MoveBaseServer::execute).
    // A wait for expiring hits reacts without the field: the step that starts it (the command
    // turns to a stop) is the sample; hits seen while already waiting change no command.
    if (hit_pending_ && s.blocked_by_hits && blocked_) hit_pending_ = false;
    const bool reacted =
        s.blocked_by_hits ||
        (window_->fieldMapVersion() >= hit_version_ &&
         (s.status == nav::NavStatus::kRunning || s.status == nav::NavStatus::kWaiting));
    if (s.blocked_by_hits && !blocked_) {
      blocked_since_ = now;
      ROS_INFO_STREAM("local_planner: base stopped, " << s.summary);
    } else if (!s.blocked_by_hits && blocked_) {
      ROS_INFO_STREAM("local_planner: laser hits cleared after "
                      << (now - blocked_since_).toSec() << " s of waiting (" << window_->hitCells()
                      << " hit cells, " << scan_cleared_ << " cleared by beams so far)");
    }
    blocked_ = s.blocked_by_hits;
    if (hit_pending_ && reacted) {
      hit_pending_ = false;
      const double ms = (ros::Time::now() - hit_stamp_).toSec() * 1e3;
      latency_.add(ms);
      if (ms > 200.0)
        ROS_INFO_STREAM("local_planner: laser-to-cmd latency "
                        << ms << " ms: scan in the window after "
                        << (hit_seen_ - hit_stamp_).toSec() * 1e3
                        << " ms, field solved on it after "
                        << (hit_solved_.isZero() ? -1.0 : (hit_solved_ - hit_stamp_).toSec() * 1e3)
                        << " ms (" << s.summary << ")");
    }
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
  if (options_.visualization_rate > 0.0 &&
      (now - last_viz_).toSec() >= 1.0 / options_.visualization_rate) {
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
  std_msgs::Header header;
  header.frame_id = options_.global_frame;
  header.stamp = stamp;
  const harmonic_nav::Grid<double>& lu = window_->logField();
  if (!lu.empty()) potential_pub_.publish(potentialGrid(lu, options_.global_frame, stamp));
  local_plan_pub_.publish(toRos(window_->localPlan(pose), options_.global_frame, stamp));
  window_pub_.publish(windowOutline(wi, header));
  // Gradient arrows: the law's descent direction at every gradient_spacing-th cell the field
  // reaches.
  if (!lu.empty())
    gradient_pub_.publish(
        gradientArrows(lu, options_.gradient_spacing, header, [&](double x, double y) {
          const harmonic_nav::steering::Vec2 d = window_->descentDirection({x, y});
          geometry_msgs::Point p;
          p.x = d.x();
          p.y = d.y();
          return p;
        }));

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
  kv("hit cells cleared by beams", std::to_string(scan_cleared_));
  const nav::LocalWindowOptions& wo = window_->options();
  kv("window size [m]", std::to_string(wo.size));
  kv("steering law", harmonic_nav::steering::toString(wo.steering_law));
  kv("approach", wo.approach ? "true" : "false");
  kv("approach phase", harmonic_nav::steering::toString(phase_));
  kv("bias", harmonic_nav::steering::toString(wo.bias));
  kv("max_vel_x [m/s]", std::to_string(wo.limits.max_vel_x));
  kv("task command goal", task_.active ? "true" : "false");
  kv("global path source", window_->externalPath() ? "global_planner/plan" : "own Dijkstra");
  kv("laser-to-cmd latency median [ms]", std::to_string(latency_.median()));
  kv("laser-to-cmd latency max [ms]", std::to_string(latency_.max()));
  kv("laser-to-cmd samples", std::to_string(latency_.total));
  d.status.push_back(st);
  diag_pub_.publish(d);
}

}  // namespace harmonic_nav_ros
