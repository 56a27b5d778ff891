// move_base action server driving a TRIVIAL straight-line follower (no obstacle avoidance): a
// stand-in that exercises the move_base interface without a planner (tests, and clients of the
// action).
#include <memory>

#include <ros/ros.h>

#include "harmonic_nav/ros/node_main.hpp"
#include "harmonic_nav/ros/move_base_server.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "move_base");
  return harmonic_nav_ros::runNode("straight_line_move_base", [] {
    ros::NodeHandle nh, pnh("~");
    harmonic_nav::control::StraightLineOptions o;
    harmonic_nav_ros::readParams(pnh, o);
    harmonic_nav_ros::MoveBaseServer server(
        nh, pnh, std::make_unique<harmonic_nav_ros::StraightLineController>(pnh, o));
    harmonic_nav_ros::logEffectiveParams("straight_line_move_base");
    ros::spin();
  });
}
