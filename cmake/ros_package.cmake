# The catkin side of harmonic_nav: dependencies and catkin_package(), before any target.
set(HARMONIC_NAV_ROS_COMPONENTS
  roscpp rosconsole std_msgs std_srvs geometry_msgs nav_msgs sensor_msgs visualization_msgs
  tf2 tf2_ros tf2_geometry_msgs actionlib actionlib_msgs move_base_msgs)
find_package(catkin REQUIRED COMPONENTS ${HARMONIC_NAV_ROS_COMPONENTS})

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES harmonic_nav_core harmonic_nav_ros
  CATKIN_DEPENDS ${HARMONIC_NAV_ROS_COMPONENTS}
  DEPENDS EIGEN3)
