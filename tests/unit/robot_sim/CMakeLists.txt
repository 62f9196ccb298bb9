add_executable(test_robot_sim test_robot_sim.cpp)
target_link_libraries(test_robot_sim PRIVATE msl_robot_sim_core msl_robot_sim_scene GTest::gtest_main)
target_compile_definitions(test_robot_sim PRIVATE MSL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(test_robot_sim TEST_PREFIX robot_sim. DISCOVERY_TIMEOUT 60)
