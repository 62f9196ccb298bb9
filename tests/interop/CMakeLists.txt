# A CycloneDDS peer stands in for ROS 2 tools (which cannot be installed here): C types from idlc, generated
# from our IDL rewritten to rosidl's DDS naming (module dds_, trailing _), so it interoperates by name only.
find_package(CycloneDDS QUIET)
find_program(IDLC idlc)
if(NOT CycloneDDS_FOUND OR NOT IDLC)
  message(STATUS "interop: CycloneDDS or idlc missing, the foreign-peer test is not built")
  return()
endif()

set(types builtin_interfaces/Time std_msgs/Header geometry_msgs/Point geometry_msgs/Vector3
          geometry_msgs/Quaternion geometry_msgs/Pose geometry_msgs/PoseWithCovariance geometry_msgs/Twist
          geometry_msgs/TwistWithCovariance sensor_msgs/Image sensor_msgs/Imu sensor_msgs/JointState
          nav_msgs/Odometry msl_msgs/BallTrack msl_msgs/BallTrackArray diagnostic_msgs/KeyValue
          diagnostic_msgs/DiagnosticStatus diagnostic_msgs/DiagnosticArray rmw_dds_common/Gid
          rmw_dds_common/NodeEntitiesInfo rmw_dds_common/ParticipantEntitiesInfo)
set(idl_out ${CMAKE_CURRENT_BINARY_DIR}/idl)
set(c_out ${CMAKE_CURRENT_BINARY_DIR}/c)
set(sources)
foreach(t ${types})
  string(REPLACE "/" ";" parts ${t})
  list(GET parts 0 pkg)
  list(GET parts 1 name)
  set(in ${CMAKE_SOURCE_DIR}/idl/${pkg}/msg/${name}.idl)
  set(rewritten ${idl_out}/${pkg}/msg/${name}.idl)
  add_custom_command(OUTPUT ${rewritten}
    COMMAND ${CMAKE_COMMAND} -DIN=${in} -DOUT=${rewritten} -P ${CMAKE_CURRENT_SOURCE_DIR}/ros_idl_to_dds.cmake
    DEPENDS ${in} ${CMAKE_CURRENT_SOURCE_DIR}/ros_idl_to_dds.cmake VERBATIM)
  list(APPEND rewritten_all ${rewritten})
endforeach()
foreach(t ${types})
  string(REPLACE "/" ";" parts ${t})
  list(GET parts 0 pkg)
  list(GET parts 1 name)
  set(dir ${c_out}/${pkg}/msg)
  add_custom_command(OUTPUT ${dir}/${name}.c ${dir}/${name}.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${dir}
    # -x final: what the types are (plain CDR, as rosidl and fastddsgen make them); idlc says so 18 times otherwise
    COMMAND ${IDLC} -x final -I ${idl_out} -o ${dir} ${idl_out}/${pkg}/msg/${name}.idl
    DEPENDS ${rewritten_all} VERBATIM)
  list(APPEND sources ${dir}/${name}.c)
endforeach()

add_executable(msl_cyclone_peer cyclone_peer.c ${sources})
target_include_directories(msl_cyclone_peer PRIVATE ${c_out})
target_link_libraries(msl_cyclone_peer PRIVATE CycloneDDS::ddsc m)
target_compile_options(msl_cyclone_peer PRIVATE -Wno-unused-parameter)
# The ROS 2 graph as `ros2 node info` reads it: ros_discovery_info plus the builtin endpoint topics.
add_executable(msl_cyclone_graph cyclone_graph.c ${sources})
target_include_directories(msl_cyclone_graph PRIVATE ${c_out})
target_link_libraries(msl_cyclone_graph PRIVATE CycloneDDS::ddsc)
target_compile_options(msl_cyclone_graph PRIVATE -Wno-unused-parameter)
