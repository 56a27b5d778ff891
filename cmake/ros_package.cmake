# The catkin side of harmonic_nav: dependencies and catkin_package(), before any target.
set(HARMONIC_NAV_ROS_COMPONENTS
  roscpp rosconsole std_msgs std_srvs geometry_msgs nav_msgs sensor_msgs visualization_msgs
  tf2 tf2_ros tf2_geometry_msgs actionlib actionlib_msgs move_base_msgs dynamic_reconfigure
  diagnostic_msgs map_msgs roslib)
find_package(catkin REQUIRED COMPONENTS ${HARMONIC_NAV_ROS_COMPONENTS} message_generation)

# Services of our own (srv/): sim_base's obstacle services.
add_service_files(DIRECTORY srv FILES AddObstacle.srv RemoveObstacle.srv)
# Messages of our own (msg/): the robot team's ShareInfo and HelpNego (docs/team.md) and what
# team_world and team_robot exchange.
add_message_files(DIRECTORY msg FILES
  HelpNego.msg ShareInfo.msg TeamAction.msg TeamCommand.msg TeamObstacle.msg TeamPose.msg
  TeamSense.msg TeamSensedRobot.msg TeamSensedTarget.msg TeamTarget.msg TeamTargetState.msg)
generate_messages(DEPENDENCIES geometry_msgs std_msgs)

# dynamic_reconfigure (cfg/*.cfg, one per node that has run-time tunables).
file(GLOB HARMONIC_NAV_CFG RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cfg/*.cfg)
list(SORT HARMONIC_NAV_CFG)
generate_dynamic_reconfigure_options(${HARMONIC_NAV_CFG})

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES harmonic_nav_core harmonic_nav_ros
  CATKIN_DEPENDS ${HARMONIC_NAV_ROS_COMPONENTS} message_runtime
  DEPENDS EIGEN3)
