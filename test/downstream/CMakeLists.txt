# A project outside harmonic_nav that finds the installed core and links it, as a user would.
cmake_minimum_required(VERSION 3.16)
project(harmonic_nav_downstream LANGUAGES CXX)
find_package(harmonic_nav 0.1 REQUIRED)
add_executable(downstream_example main.cpp)
target_link_libraries(downstream_example PRIVATE harmonic_nav::core)
