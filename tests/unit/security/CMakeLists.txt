add_executable(test_security test_security.cpp)
target_link_libraries(test_security PRIVATE msl_security GTest::gtest_main)
gtest_discover_tests(test_security TEST_PREFIX security.)
