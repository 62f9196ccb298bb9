# The robot description (DDS-free): wheels, IMU, joints, camera intrinsics + mount, ball. One YAML form
# (config/robots/*.yaml), also read from and written to a DATASET.md folder's sensor files.
add_library(msl_robot_description STATIC src/robot_description.cpp)
target_include_directories(msl_robot_description PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(msl_robot_description PUBLIC msl_common_core PRIVATE msl_params yaml-cpp)
target_compile_features(msl_robot_description PUBLIC cxx_std_17)
