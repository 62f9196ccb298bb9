# DDS-free geometry core: camera model, sphere outlines, poses, pose history (shared by the detector, nav_fuser and
# trajectory_estimator).
add_library(msl_geometry STATIC
  src/camera_model.cpp
  src/pose.cpp
  src/pose_history.cpp
  src/sphere_outline.cpp)
target_include_directories(msl_geometry PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(msl_geometry PUBLIC msl_common_core Eigen3::Eigen)
target_compile_features(msl_geometry PUBLIC cxx_std_17)
