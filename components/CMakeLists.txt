# DDS-free header-only basics every core may use (time type).
add_library(msl_common_core INTERFACE)
target_include_directories(msl_common_core INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/common/include)
target_link_libraries(msl_common_core INTERFACE Eigen3::Eigen)

add_subdirectory(security)
if(MSL_WITH_DDS)
  add_subdirectory(common)
endif()

foreach(component geometry robot_description dataset trajectory_estimator team_estimator scene ball_detector nav_fuser camera_driver robot_sim recorder evaluation)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt)
    add_subdirectory(${component})
  endif()
endforeach()
