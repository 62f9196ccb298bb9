# DDS-free team ball core (issue 16): several robots' camera frames fused in one multi-target manager.
add_library(msl_team_estimator_core STATIC src/team_fusion.cpp)
target_include_directories(msl_team_estimator_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(msl_team_estimator_core PUBLIC msl_trajectory_estimator_core)
target_compile_features(msl_team_estimator_core PUBLIC cxx_std_17)

if(MSL_WITH_DDS)
  # The node reuses the trajectory estimator node's parameter keys and message conversions.
  add_executable(msl_team_estimator node/main.cpp node/team_node.cpp node/team_params.cpp
                 ${CMAKE_SOURCE_DIR}/components/trajectory_estimator/node/estimator_params.cpp
                 ${CMAKE_SOURCE_DIR}/components/trajectory_estimator/node/track_messages.cpp)
  target_include_directories(msl_team_estimator PRIVATE ${CMAKE_SOURCE_DIR}/components/trajectory_estimator/node)
  target_link_libraries(msl_team_estimator PRIVATE msl_team_estimator_core msl_robot_description msl_runtime)
endif()
