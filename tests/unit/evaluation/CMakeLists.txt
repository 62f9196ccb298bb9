add_executable(test_evaluation test_evaluation.cpp)
target_link_libraries(test_evaluation PRIVATE msl_offline_eval msl_scene GTest::gtest_main)
target_compile_definitions(test_evaluation PRIVATE MSL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(test_evaluation TEST_PREFIX evaluation. DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
