add_executable(test_scene test_scene.cpp)
target_link_libraries(test_scene PRIVATE msl_scene opencv_imgproc GTest::gtest_main)
target_compile_definitions(test_scene PRIVATE MSL_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/config/scenarios")
gtest_discover_tests(test_scene TEST_PREFIX scene. DISCOVERY_TIMEOUT 60)
