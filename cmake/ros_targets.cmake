# The ROS layer: src/ros/*.cpp (message conversions, node classes) and nodes/<name>.cpp
# (a few lines of main each). It only converts: the algorithms live in the core.
set(HARMONIC_NAV_ROS_SOURCES
  src/ros/conversions.cpp
  src/ros/costmap.cpp
  src/ros/global_planner_node.cpp
  src/ros/goal_queue.cpp
  src/ros/local_planner_node.cpp
  src/ros/local_planner_move_base.cpp
  src/ros/map_server_node.cpp
  src/ros/markers.cpp
  src/ros/move_base_server.cpp
  src/ros/params.cpp
  src/ros/sim_base_node.cpp)
add_library(harmonic_nav_ros ${HARMONIC_NAV_ROS_SOURCES})
target_compile_options(harmonic_nav_ros PRIVATE ${HARMONIC_NAV_WARNINGS})
target_include_directories(harmonic_nav_ros PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_include_directories(harmonic_nav_ros SYSTEM PUBLIC ${catkin_INCLUDE_DIRS} ${CATKIN_DEVEL_PREFIX}/include)
target_link_libraries(harmonic_nav_ros PUBLIC harmonic_nav_core ${catkin_LIBRARIES})
if(catkin_EXPORTED_TARGETS)
  add_dependencies(harmonic_nav_ros ${catkin_EXPORTED_TARGETS})
endif()
# Our own services (srv/) and dynamic_reconfigure headers (cfg/) are generated before the layer compiles.
add_dependencies(harmonic_nav_ros ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_gencfg)

file(GLOB HARMONIC_NAV_NODE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/nodes/*.cpp)
set(HARMONIC_NAV_NODES "")
foreach(src ${HARMONIC_NAV_NODE_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE ${HARMONIC_NAV_WARNINGS})
  target_link_libraries(${name} PRIVATE harmonic_nav_ros)
  list(APPEND HARMONIC_NAV_NODES ${name})
endforeach()

install(TARGETS harmonic_nav_core harmonic_nav_ros
        LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS harmonic_nav_plan ${HARMONIC_NAV_TOOLS} ${HARMONIC_NAV_NODES}
        RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/harmonic_nav/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY launch maps rviz DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# rostests: test/ros/*.test (scripts/test runs each with rostest and collects the results).
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  file(GLOB HARMONIC_NAV_ROSTESTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/test/ros/*.test)
  foreach(t ${HARMONIC_NAV_ROSTESTS})
    add_rostest(${t})
  endforeach()

  # GoogleTest programs of the ROS layer: test/ros/test_<name>.cpp, built with the package (so
  # that a test/ros/*.test can run them as test nodes) and run by rostest like any other test.
  find_package(GTest REQUIRED)
  file(GLOB HARMONIC_NAV_ROS_GTESTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/test/ros/test_*.cpp)
  foreach(src ${HARMONIC_NAV_ROS_GTESTS})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_compile_options(${name} PRIVATE ${HARMONIC_NAV_WARNINGS})
    target_link_libraries(${name} PRIVATE harmonic_nav_ros GTest::gtest)
  endforeach()
endif()
