# ROS 2 message package msl_msgs (build with colcon on a ROS 2 Humble/Jazzy machine).
# The .msg files here are the ROS 2 twins of the .idl files in the same msg/ folder; the
# project's own Fast DDS build uses the .idl files (see ../CMakeLists.txt) and never this file.
cmake_minimum_required(VERSION 3.8)
project(msl_msgs NONE)

find_package(ament_cmake QUIET)
if(NOT ament_cmake_FOUND)
  # Not a ROS 2 environment (e.g. pulled in by the plain Fast DDS build): nothing to do.
  message(STATUS "msl_msgs: ament_cmake not found, skipping the ROS 2 message package")
  return()
endif()

enable_language(C CXX)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(std_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)
find_package(sensor_msgs REQUIRED)

# Explicit list (not a glob) so the sibling .idl files are never picked up.
rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/BallCandidate.msg"
  "msg/BallCandidateArray.msg"
  "msg/BallObservation.msg"
  "msg/BallObservationArray.msg"
  "msg/BallTrack.msg"
  "msg/BallTrackArray.msg"
  "msg/BallState.msg"
  DEPENDENCIES builtin_interfaces std_msgs geometry_msgs sensor_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
