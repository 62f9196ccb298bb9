# Synthetic scene helper shared by the unit tests and the benchmarks.
add_library(msl_te_scene_sim STATIC scene_sim.cpp)
target_include_directories(msl_te_scene_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(msl_te_scene_sim PUBLIC msl_trajectory_estimator_core)

add_executable(test_trajectory_estimator
  test_basics.cpp
  test_drag.cpp
  test_manager_parts.cpp
  test_measurement.cpp
  test_ml_crlb.cpp
  test_ekf.cpp
  test_motion_and_predictions.cpp
  test_track_manager.cpp)
target_link_libraries(test_trajectory_estimator PRIVATE msl_te_scene_sim GTest::gtest_main)
gtest_discover_tests(test_trajectory_estimator DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
