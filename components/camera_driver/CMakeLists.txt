# Camera driver: DDS-free sources (v4l2, video, dataset, synthetic) and calibration loading + DDS node.
add_library(msl_camera_driver_core STATIC src/camera_driver.cpp)
target_include_directories(msl_camera_driver_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(msl_camera_driver_core PUBLIC msl_common_core opencv_core
                      PRIVATE msl_scene opencv_imgcodecs opencv_imgproc opencv_videoio yaml-cpp)
target_compile_features(msl_camera_driver_core PUBLIC cxx_std_17)

if(MSL_WITH_DDS)
  add_executable(msl_camera_driver node/main.cpp)
  target_link_libraries(msl_camera_driver PRIVATE msl_camera_driver_core msl_runtime)
endif()
