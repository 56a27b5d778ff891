#include "harmonic_nav/ros/sim_base_node.hpp"

#include <cmath>
#include <stdexcept>

#include <nav_msgs/Odometry.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/Bool.h>
#include <visualization_msgs/MarkerArray.h>

#include "harmonic_nav/ros/conversions.hpp"
#include "harmonic_nav/ros/markers.hpp"
#include "harmonic_nav/ros/params.hpp"

namespace harmonic_nav_ros {

using harmonic_nav::Pose2D;
using namespace harmonic_nav::sim;

void SimBaseNodeOptions::validate() const {
  if (!(rate > 0.0) || !std::isfinite(rate))
    throw std::invalid_argument("SimBaseNodeOptions.rate must be > 0 (got " + std::to_string(rate) +
                                ")");
  if (!(scan_rate >= 0.0) || !std::isfinite(scan_rate))
    throw std::invalid_argument("SimBaseNodeOptions.scan_rate must be >= 0 (got " +
                                std::to_string(scan_rate) + ")");
  if (map_frame.empty() || odom_frame.empty() || base_frame.empty() || laser_frame.empty())
    throw std::invalid_argument("SimBaseNodeOptions: frame names must not be empty");
  if (!(obstacle_marker_rate > 0.0) || !std::isfinite(obstacle_marker_rate))
    throw std::invalid_argument("SimBaseNodeOptions.obstacle_marker_rate must be > 0");
  if (!std::isfinite(initial_pose.x) || !std::isfinite(initial_pose.y) ||
      !std::isfinite(initial_pose.yaw))
    throw std::invalid_argument("SimBaseNodeOptions.initial_pose must be finite");
}

SimBaseNode::SimBaseNode(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh) {
  SimBaseNodeOptions& n = node_options_;
  readParams(pnh_, n);
  readObstacleParams();
  SimBaseOptions o;
  readParams(pnh_, o);
  o.obstacle_motion = obstacle_motion_;
  sim_ = std::make_unique<SimBase>(o, n.initial_pose);

  odom_pub_ = nh_.advertise<nav_msgs::Odometry>("odom", 10);
  truth_pub_ = pnh_.advertise<nav_msgs::Odometry>("ground_truth", 10);
  scan_pub_ = nh_.advertise<sensor_msgs::LaserScan>("scan", 5);
  collision_pub_ = nh_.advertise<std_msgs::Bool>("collision", 1, true);
  footprint_pub_ = pnh_.advertise<geometry_msgs::PolygonStamped>("footprint", 1, true);
  footprint_marker_pub_ = pnh_.advertise<visualization_msgs::Marker>("footprint_marker", 1, true);
  obstacles_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("obstacles", 1, true);
  map_sub_ = nh_.subscribe("map", 1, &SimBaseNode::onMap, this);
  cmd_sub_ = nh_.subscribe("cmd_vel", 10, &SimBaseNode::onCmdVel, this,
                           ros::TransportHints().tcpNoDelay());
  pose_sub_ = nh_.subscribe("initialpose", 1, &SimBaseNode::onInitialPose, this);
  std::vector<std::string> peer_names;
  pnh_.getParam("peers", peer_names);
  for (const std::string& name : peer_names) {
    auto peer = std::make_unique<Peer>();
    peer->prefix = name;
    Peer* p = peer.get();
    peer->pose_sub = nh_.subscribe<nav_msgs::Odometry>(
        name + "/ground_truth", 1,
        boost::function<void(const nav_msgs::Odometry::ConstPtr&)>(
            [this, p](const nav_msgs::Odometry::ConstPtr& m) { onPeerPose(*p, m); }));
    peer->footprint_sub = nh_.subscribe<geometry_msgs::PolygonStamped>(
        name + "/footprint", 1,
        boost::function<void(const geometry_msgs::PolygonStamped::ConstPtr&)>(
            [this, p](const geometry_msgs::PolygonStamped::ConstPtr& m) {
              onPeerFootprint(*p, m);
            }));
    peers_.push_back(std::move(peer));
  }
  clear_srv_ = pnh_.advertiseService("clear_collision", &SimBaseNode::onClearCollision, this);
  reloc_srv_ = pnh_.advertiseService("relocalize", &SimBaseNode::onRelocalize, this);
  add_srv_ = pnh_.advertiseService("add_obstacle", &SimBaseNode::onAddObstacle, this);
  remove_srv_ = pnh_.advertiseService("remove_obstacle", &SimBaseNode::onRemoveObstacle, this);
  reset_random_srv_ =
      pnh_.advertiseService("reset_random_obstacles", &SimBaseNode::onResetRandomObstacles, this);

  static_tf_.sendTransform(toRosTransformStamped(o.laser_pose, frame(n.base_frame),
                                                 frame(n.laser_frame), ros::Time::now()));
  const geometry_msgs::PolygonStamped fp =
      toRos(o.footprint, frame(n.base_frame), ros::Time::now());
  footprint_pub_.publish(fp);
  footprint_marker_pub_.publish(footprintMarker(fp, o.footprint.circumscribedRadius()));
  publishCollision(false);
  step_timer_ = nh_.createTimer(ros::Duration(1.0 / n.rate), &SimBaseNode::onStep, this);
  if (n.scan_rate > 0.0)
    scan_timer_ = nh_.createTimer(ros::Duration(1.0 / n.scan_rate), &SimBaseNode::onScan, this);
  ROS_INFO_STREAM(
      "sim_base: " << toString(o.kinematics.model) << " drive at (" << n.initial_pose.x << ", "
                   << n.initial_pose.y << ", " << n.initial_pose.yaw << "), footprint "
                   << (o.footprint.isPolygon() ? "polygon"
                                               : "disc r=" + std::to_string(o.footprint.radius))
                   << ", waiting for a map on " << map_sub_.getTopic());
}

void SimBaseNode::readObstacleParams() {
  harmonic_nav::sim::RandomObstacleOptions r;
  harmonic_nav::sim::ObstacleMotionOptions m;
  readParams(pnh_, r, m);
  random_obstacles_ = r;
  obstacle_motion_ = m;
}

bool SimBaseNode::onResetRandomObstacles(std_srvs::Trigger::Request&,
                                         std_srvs::Trigger::Response& res) {
  try {
    readObstacleParams();
  } catch (const std::exception& e) {
    res.success = false;
    res.message = e.what();
    return true;
  }
  if (!sim_->hasMap()) {
    res.success = false;
    res.message = "no map yet";
    return true;
  }
  random_placed_ = true;
  const int placed = sim_->replaceRandomObstacles(random_obstacles_, obstacle_motion_);
  res.success = placed == random_obstacles_.count;
  res.message = std::to_string(placed) + " of " + std::to_string(random_obstacles_.count) +
                " random obstacles placed (seed " + std::to_string(random_obstacles_.seed) +
                ", patience " + std::to_string(obstacle_motion_.patience) + " s)";
  ROS_INFO_STREAM("sim_base: " << res.message);
  publishObstacles(ros::Time::now());
  return true;
}

std::string SimBaseNode::frame(const std::string& name) const {
  if (node_options_.tf_prefix.empty() || name == node_options_.map_frame) return name;
  return node_options_.tf_prefix + "/" + name;
}

void SimBaseNode::onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg) {
  try {
    sim_->setMap(fromRos(*msg));
  } catch (const std::exception& e) {
    ROS_ERROR_STREAM("sim_base: ignoring a bad map: " << e.what());
    return;
  }
  if (!random_placed_ && random_obstacles_.count > 0) {
    random_placed_ = true;
    const int placed = sim_->addRandomObstacles(random_obstacles_);
    ROS_INFO_STREAM("sim_base: " << placed << " of " << random_obstacles_.count
                                 << " random obstacles placed (seed " << random_obstacles_.seed
                                 << ")");
  }
  const CollisionResult c = sim_->checkAt(sim_->truePose());
  ROS_INFO_STREAM("sim_base: map " << msg->info.width << " x " << msg->info.height << "; robot "
                                   << (c.collides() ? "IN COLLISION: " + c.summary() : "free"));
}

void SimBaseNode::onCmdVel(const geometry_msgs::Twist::ConstPtr& msg) {
  sim_->command(fromRos(*msg), ros::Time::now().toSec());
}

void SimBaseNode::onInitialPose(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& msg) {
  if (!msg->header.frame_id.empty() && msg->header.frame_id != node_options_.map_frame)
    ROS_WARN_STREAM("sim_base: initialpose in frame '" << msg->header.frame_id << "', read as '"
                                                       << node_options_.map_frame << "'");
  const Pose2D p = fromRos(msg->pose.pose);
  const CollisionResult c = sim_->reset(p);
  publishCollision(false);
  ROS_INFO_STREAM("sim_base: moved to ("
                  << p.x << ", " << p.y << ", " << p.yaw << ")"
                  << (c.collides() ? ", which is in collision: " + c.summary() : ""));
  publishState(ros::Time::now());
}

bool SimBaseNode::onClearCollision(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  sim_->clearCollision();
  publishCollision(false);
  res.success = true;
  res.message =
      "collision cleared after " + std::to_string(sim_->collisionCount()) + " collision(s)";
  return true;
}

bool SimBaseNode::onRelocalize(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  sim_->relocalize();
  res.success = true;
  res.message = "map -> odom corrected";
  return true;
}

bool SimBaseNode::onAddObstacle(harmonic_nav::AddObstacle::Request& req,
                                harmonic_nav::AddObstacle::Response& res) {
  MovingObstacle o;
  o.id = req.id;
  o.shape.radius = req.radius;
  for (const auto& p : req.polygon) o.shape.polygon.push_back(Point2D{p.x, p.y});
  o.pose = Pose2D{req.pose.x, req.pose.y, req.pose.theta};
  o.velocity = Twist2D{req.velocity.linear.x, req.velocity.linear.y, req.velocity.angular.z};
  std::string detail;
  try {
    o.shape.validate();
  } catch (const std::invalid_argument& e) {
    detail = std::string(": ") + e.what();
  }
  const ObstacleStatus s = sim_->addObstacle(o);
  res.success = s == ObstacleStatus::kAdded || s == ObstacleStatus::kReplaced;
  res.message = std::string(toString(s)) + detail;
  ROS_INFO_STREAM("sim_base: obstacle '" << o.id << "' at (" << o.pose.x << ", " << o.pose.y
                                         << "): " << res.message);
  publishObstacles(ros::Time::now());
  return true;
}

bool SimBaseNode::onRemoveObstacle(harmonic_nav::RemoveObstacle::Request& req,
                                   harmonic_nav::RemoveObstacle::Response& res) {
  res.removed = static_cast<std::uint32_t>(sim_->removeObstacle(req.id));
  res.success = res.removed > 0 || req.id.empty();
  res.message = std::to_string(res.removed) + " obstacle(s) removed";
  publishObstacles(ros::Time::now());
  return true;
}

void SimBaseNode::onPeerFootprint(Peer& peer, const geometry_msgs::PolygonStamped::ConstPtr& msg) {
  Footprint f;
  for (const auto& q : msg->polygon.points) f.polygon.push_back(Point2D{q.x, q.y});
  try {
    f.validate();
  } catch (const std::invalid_argument& e) {
    ROS_WARN_STREAM("sim_base: ignoring the footprint of peer " << peer.prefix << ": " << e.what());
    return;
  }
  peer.footprint = f;
  peer.has_footprint = true;
}

void SimBaseNode::onPeerPose(Peer& peer, const nav_msgs::Odometry::ConstPtr& msg) {
  if (!peer.has_footprint) return;
  MovingObstacle o;
  o.id = "peer:" + peer.prefix;
  o.shape = peer.footprint;
  o.pose = fromRos(msg->pose.pose);
  // Refused while it overlaps this robot (a collision the peer's own simulation reports).
  sim_->addObstacle(o);
}

void SimBaseNode::publishObstacles(const ros::Time& stamp) {
  std_msgs::Header header;
  header.frame_id = node_options_.map_frame;
  header.stamp = stamp;
  const std::vector<MovingObstacle>& obs = sim_->obstacles();
  obstacles_pub_.publish(obstacleMarkers(obs, header, obs.size() < markers_shown_));
  markers_shown_ = obs.size();
}

void SimBaseNode::publishCollision(bool in_collision) {
  if (collision_published_ && collision_state_ == in_collision) return;
  std_msgs::Bool b;
  b.data = in_collision;
  collision_pub_.publish(b);
  collision_published_ = true;
  collision_state_ = in_collision;
}

void SimBaseNode::onStep(const ros::TimerEvent&) {
  const ros::Time now = ros::Time::now();
  const StepResult r = sim_->step(now.toSec());
  if (r.status == StepStatus::kCollision) {
    const Pose2D& p = sim_->truePose();
    ROS_WARN_STREAM("sim_base: COLLISION at (" << p.x << ", " << p.y << ", " << p.yaw
                                               << "): " << r.summary() << "; the base stopped");
    publishCollision(true);
  }
  publishState(now);
  if (!sim_->obstacles().empty() || markers_shown_ > 0) {
    const double period = 1.0 / node_options_.obstacle_marker_rate;
    if ((now - last_markers_).toSec() >= period) {
      last_markers_ = now;
      publishObstacles(now);
    }
  }
}

void SimBaseNode::publishState(const ros::Time& stamp) {
  const SimBaseNodeOptions& n = node_options_;
  const std::string odom = frame(n.odom_frame), base = frame(n.base_frame);
  nav_msgs::Odometry od;
  od.header.stamp = stamp;
  od.header.frame_id = odom;
  od.child_frame_id = base;
  od.pose.pose = toRos(sim_->odomPose());
  od.twist.twist = toRos(sim_->velocity());
  odom_pub_.publish(od);
  nav_msgs::Odometry gt = od;
  gt.header.frame_id = n.map_frame;
  gt.pose.pose = toRos(sim_->truePose());
  truth_pub_.publish(gt);
  tf_.sendTransform(toRosTransformStamped(sim_->odomPose(), odom, base, stamp));
  if (n.publish_map_to_odom)
    tf_.sendTransform(toRosTransformStamped(sim_->mapToOdom(), n.map_frame, odom, stamp));
}

void SimBaseNode::onScan(const ros::TimerEvent&) {
  if (!sim_->hasMap() || scan_pub_.getNumSubscribers() == 0) return;
  const ros::Time now = ros::Time::now();
  const ScanResult s = sim_->scan();
  scan_pub_.publish(toRos(s, sim_->options().laser, frame(node_options_.laser_frame), now,
                          1.0 / node_options_.scan_rate));
}

}  // namespace harmonic_nav_ros
