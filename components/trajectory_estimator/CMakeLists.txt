# DDS-free trajectory estimator core (paper sections 3.2-3.5 + multi-target manager). The node lives in node/.
add_library(msl_trajectory_estimator_core STATIC
  src/chi_square.cpp
  src/drag_learning.cpp
  src/association.cpp
  src/ekf.cpp
  src/hungarian.cpp
  src/measurement.cpp
  src/ml_estimator.cpp
  src/motion_model.cpp
  src/pose_bias.cpp
  src/predictions.cpp
  src/rejection.cpp
  src/track_manager.cpp)
target_include_directories(msl_trajectory_estimator_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                                         PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(msl_trajectory_estimator_core PUBLIC msl_geometry msl_common_core Eigen3::Eigen
                                                    PRIVATE Ceres::ceres)
target_compile_features(msl_trajectory_estimator_core PUBLIC cxx_std_17)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/node/CMakeLists.txt AND MSL_WITH_DDS)
  add_subdirectory(node)
endif()
