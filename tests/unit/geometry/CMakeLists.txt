add_executable(test_geometry test_camera_model.cpp test_pose.cpp test_sphere_outline.cpp)
# OpenCV only here, as the reference the Eigen camera model is checked against.
target_link_libraries(test_geometry PRIVATE msl_geometry GTest::gtest_main opencv_core opencv_calib3d)
gtest_discover_tests(test_geometry DISCOVERY_TIMEOUT 60)
