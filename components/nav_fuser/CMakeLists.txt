# DDS-free nav fuser core (planar EKF: wheel odometry + gyro; camera pose chain, paper eq. 1-2). Node in node/.
add_library(msl_nav_fuser_core STATIC src/planar_ekf.cpp src/nav_fuser.cpp)
target_include_directories(msl_nav_fuser_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(msl_nav_fuser_core PUBLIC msl_geometry msl_common_core Eigen3::Eigen)
target_compile_features(msl_nav_fuser_core PUBLIC cxx_std_17)

if(MSL_WITH_DDS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/node/CMakeLists.txt)
  add_subdirectory(node)
endif()
