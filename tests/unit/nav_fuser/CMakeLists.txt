add_executable(test_nav_fuser test_nav_fuser.cpp test_nav_fuser_params.cpp)
target_link_libraries(test_nav_fuser PRIVATE msl_nav_fuser_core msl_nav_fuser_params msl_robot_sim_core
                                             msl_robot_sim_scene GTest::gtest_main)
target_compile_definitions(test_nav_fuser PRIVATE MSL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(test_nav_fuser TEST_PREFIX nav_fuser. DISCOVERY_TIMEOUT 60)

if(MSL_WITH_DDS)
  # One real-DDS test: robot_sim -> nav_fuser -> /odom subscriber, domain 87.
  add_executable(test_nav_fuser_dds test_nav_fuser_dds.cpp)
  target_link_libraries(test_nav_fuser_dds PRIVATE msl_runtime msl_scene GTest::gtest_main)
  target_compile_definitions(test_nav_fuser_dds PRIVATE MSL_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
                                                        MSL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_dependencies(test_nav_fuser_dds msl_nav_fuser msl_robot_sim msl_scene_export)
  # 200 Hz best-effort IMU through two processes: real time, so it runs with the other realtime tests in the
  # optimised build (under ASan next to other tests it loses a fifth of the samples).
  gtest_discover_tests(test_nav_fuser_dds TEST_PREFIX nav_fuser. DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS realtime RUN_SERIAL TRUE)
endif()
