# DDS-free team ball core (issue 16): several robots' camera frames fused in one multi-target manager.
add_library(msl_team_estimator_core STATIC src/team_fusion.cpp)
target_include_directories(msl_team_estimator_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(msl_team_estimator_core PUBLIC msl_trajectory_estimator_core)
target_compile_features(msl_team_estimator_core PUBLIC cxx_std_17)
