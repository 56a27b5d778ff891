// The simulated robot base node: harmonic_nav::sim::SimBase behind ROS topics.
//
//   in:  cmd_vel (geometry_msgs/Twist), map (nav_msgs/OccupancyGrid, latched),
//        initialpose (geometry_msgs/PoseWithCovarianceStamped, rviz's 2D Pose Estimate)
//   out: odom (nav_msgs/Odometry), tf odom -> base_link and map -> odom, static tf
//        base_link -> laser, scan (sensor_msgs/LaserScan), collision (std_msgs/Bool, latched),
//        ~ground_truth (nav_msgs/Odometry in the map frame), ~footprint (PolygonStamped),
//        ~footprint_marker (visualization_msgs/Marker, frame-locked outline for rviz)
//        ~obstacles (visualization_msgs/MarkerArray, the moving obstacles)
//   services: ~clear_collision, ~relocalize (std_srvs/Trigger), ~add_obstacle
//        (harmonic_nav/AddObstacle), ~remove_obstacle (harmonic_nav/RemoveObstacle),
//        ~reset_random_obstacles (std_srvs/Trigger: re-reads ~random_obstacles/* and
//        ~obstacle_motion/* and scatters the random obstacles anew)
// All names are relative, so a second robot runs the same node in another namespace (with
// ~tf_prefix set and `map` remapped to the shared /map). With ~peers (a list of other
// sim_base nodes, e.g. [/robot2/sim_base]) each peer's footprint, at its ground-truth pose, is an
// obstacle here: the robots see each other in the laser and collide with each other.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <geometry_msgs/PolygonStamped.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <harmonic_nav/AddObstacle.h>
#include <harmonic_nav/RemoveObstacle.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include "harmonic_nav/core/sim/sim_base.hpp"

namespace harmonic_nav_ros {

/// Node-level settings (the simulation's own options are harmonic_nav::sim::SimBaseOptions).
struct SimBaseNodeOptions {
  double rate = 50.0;           ///< [Hz] integration, odom and tf rate, > 0
  double scan_rate = 10.0;      ///< [Hz] laser rate (0: no scan)
  std::string map_frame = "map";
  std::string odom_frame = "odom";
  std::string base_frame = "base_link";
  std::string laser_frame = "base_laser";
  std::string tf_prefix;        ///< prepended with '/' to odom, base and laser frames ("robot1")
  bool publish_map_to_odom = true;  ///< publish map -> odom (off when a localiser does it)
  harmonic_nav::Pose2D
      initial_pose;  ///< ~initial_pose_x, ~initial_pose_y, ~initial_pose_a (amcl's names)
  double obstacle_marker_rate = 10.0; ///< [Hz] ~obstacles MarkerArray rate
  void validate() const;
};
/// rate, scan_rate, map_frame, odom_frame, base_frame, laser_frame, tf_prefix,
/// publish_map_to_odom, initial_pose_x/_y/_a, obstacle_marker_rate; then validate().
void readParams(const ros::NodeHandle& nh, SimBaseNodeOptions& o);

class SimBaseNode {
 public:
  /// Reads all parameters from `pnh`; throws std::invalid_argument naming a bad one.
  SimBaseNode(ros::NodeHandle nh, ros::NodeHandle pnh);

  const harmonic_nav::sim::SimBase& sim() const { return *sim_; }

 private:
  void onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg);
  void onCmdVel(const geometry_msgs::Twist::ConstPtr& msg);
  void onInitialPose(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& msg);
  bool onClearCollision(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  bool onRelocalize(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  bool onAddObstacle(harmonic_nav::AddObstacle::Request& req,
                     harmonic_nav::AddObstacle::Response& res);
  bool onRemoveObstacle(harmonic_nav::RemoveObstacle::Request& req,
                        harmonic_nav::RemoveObstacle::Response& res);
  bool onResetRandomObstacles(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  /// ~random_obstacles/{count,radius,speed,clearance,seed},
  /// ~obstacle_motion/{patience,robot_gap,seed} (seed defaults to the random obstacles' seed);
  /// throws std::invalid_argument naming a bad one.
  void readObstacleParams();
  void publishObstacles(const ros::Time& stamp);
  struct Peer {
    std::string prefix;                          ///< the peer node's name, e.g. /robot2/sim_base
    harmonic_nav::sim::Footprint footprint;      ///< from its latched ~footprint
    bool has_footprint = false;
    ros::Subscriber pose_sub, footprint_sub;
  };
  void onPeerPose(Peer& peer, const nav_msgs::Odometry::ConstPtr& msg);
  void onPeerFootprint(Peer& peer, const geometry_msgs::PolygonStamped::ConstPtr& msg);
  void onStep(const ros::TimerEvent& e);
  void onScan(const ros::TimerEvent& e);
  void publishState(const ros::Time& stamp);
  void publishCollision(bool in_collision);
  std::string frame(const std::string& name) const;

  ros::NodeHandle nh_, pnh_;
  SimBaseNodeOptions node_options_;
  std::unique_ptr<harmonic_nav::sim::SimBase> sim_;
  ros::Subscriber map_sub_, cmd_sub_, pose_sub_;
  ros::Publisher odom_pub_, truth_pub_, scan_pub_, collision_pub_, footprint_pub_,
      footprint_marker_pub_, obstacles_pub_;
  ros::ServiceServer clear_srv_, reloc_srv_, add_srv_, remove_srv_, reset_random_srv_;
  harmonic_nav::sim::RandomObstacleOptions random_obstacles_;
  harmonic_nav::sim::ObstacleMotionOptions obstacle_motion_;
  bool random_placed_ = false;
  std::size_t markers_shown_ = 0;
  ros::Time last_markers_;
  std::vector<std::unique_ptr<Peer>> peers_;
  ros::Timer step_timer_, scan_timer_;
  tf2_ros::TransformBroadcaster tf_;
  tf2_ros::StaticTransformBroadcaster static_tf_;
  bool collision_published_ = false, collision_state_ = false;
};

}  // namespace harmonic_nav_ros
