add_executable(test_dataset test_dataset.cpp)
target_link_libraries(test_dataset PRIVATE msl_dataset GTest::gtest_main)
target_compile_definitions(test_dataset PRIVATE MSL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(test_dataset TEST_PREFIX dataset.)
