add_executable(msl_recorder_tests test_mcap.cpp test_recording.cpp)
target_link_libraries(msl_recorder_tests PRIVATE msl_recorder_core GTest::gtest_main)
gtest_discover_tests(msl_recorder_tests TEST_PREFIX recorder. DISCOVERY_TIMEOUT 30)

if(TARGET msl_recorder_export)
  # msl-export decodes with the generated types (Fast CDR); no DDS entity is created.
  add_executable(msl_recorder_export_tests test_export.cpp)
  target_link_libraries(msl_recorder_export_tests PRIVATE msl_recorder_export GTest::gtest_main)
  gtest_discover_tests(msl_recorder_export_tests TEST_PREFIX recorder. DISCOVERY_TIMEOUT 30)
endif()

# The recorder's real-DDS tests live in tests/integration/recorder; registered from here so they build without
# editing tests/integration/CMakeLists.txt.
if(MSL_WITH_DDS AND TARGET msl_recorder)
  add_subdirectory(${CMAKE_SOURCE_DIR}/tests/integration/recorder ${CMAKE_BINARY_DIR}/tests/integration/recorder)
endif()
