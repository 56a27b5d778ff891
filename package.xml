<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>harmonic_nav</name>
  <version>0.1.0</version>
  <description>
    Mobile-robot navigation with potential fields: a harmonic-function planner (Laplace's
    equation by SOR/ADI relaxation on an occupancy grid, quadtree kernel, local window fed by a
    global Dijkstra planner), distance and path transforms, GJK collision prediction, classical
    potential fields and modified-Newton steering. A ROS-free C++17 core with thin roscpp nodes.
  </description>
  <maintainer email="dev@harmonic-nav.invalid">harmonic_nav developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <!-- core library -->
  <depend>eigen</depend>
  <build_depend>yaml-cpp</build_depend>
  <exec_depend>yaml-cpp</exec_depend>
  <build_depend>libpng-dev</build_depend>
  <exec_depend>libpng-dev</exec_depend>
  <depend>libccd-dev</depend>
  <depend>libfcl-dev</depend>
  <depend>octomap</depend>

  <!-- ROS layer -->
  <depend>roscpp</depend>
  <depend>rosconsole</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>actionlib</depend>
  <depend>actionlib_msgs</depend>
  <depend>move_base_msgs</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>diagnostic_msgs</depend>
  <depend>map_msgs</depend>
  <depend>roslib</depend>
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>rosbash</exec_depend>
  <exec_depend>rviz</exec_depend>

  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>python3-numpy</test_depend>

  <export>
  </export>
</package>
