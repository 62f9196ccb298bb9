# DDS-free unit tests of the launcher core (no DDS, no processes).
add_executable(test_launcher test_deployment.cpp test_supervisor.cpp test_command_output.cpp
  test_param_check.cpp)
target_link_libraries(test_launcher PRIVATE msl_launch_core GTest::gtest_main)
gtest_discover_tests(test_launcher TEST_PREFIX launcher.)

add_executable(test_launcher_posix test_shm_cleanup.cpp test_stuck_report.cpp)
target_link_libraries(test_launcher_posix PRIVATE msl_launch_posix GTest::gtest_main)
gtest_discover_tests(test_launcher_posix TEST_PREFIX launcher.)

# Real processes (tests/integration/launcher). Registered from here so they run without an edit to
# tests/integration/CMakeLists.txt; that file includes a guard so adding it there as well is harmless.
if(MSL_WITH_DDS AND TARGET msl-launch)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/integration/launcher ${CMAKE_CURRENT_BINARY_DIR}/integration)
endif()
