# Camera driver: DDS-free sources (v4l2, video, dataset) and calibration loading; the synthetic source (the
# simulator's renderer) in a library of its own; the DDS node.
add_library(msl_camera_driver_core STATIC src/camera_driver.cpp src/delivery_queue.cpp)
target_include_directories(msl_camera_driver_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(msl_camera_driver_core PUBLIC msl_common_core msl_robot_description opencv_core
                      PRIVATE msl_dataset opencv_imgcodecs opencv_imgproc opencv_videoio
                              yaml-cpp)
target_compile_features(msl_camera_driver_core PUBLIC cxx_std_17)

add_library(msl_camera_synthetic STATIC src/synthetic_source.cpp)
target_link_libraries(msl_camera_synthetic PUBLIC msl_camera_driver_core PRIVATE msl_scene)

if(MSL_WITH_DDS)
  add_executable(msl_camera_driver node/main.cpp)
  target_link_libraries(msl_camera_driver PRIVATE msl_camera_driver_core msl_camera_synthetic msl_robot_description
                                                  msl_runtime)
endif()
