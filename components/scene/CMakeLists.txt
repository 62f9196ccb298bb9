# Synthetic scene: scenario loading, ball physics, robot motion, ground truth and the ray-casting renderer
# (DDS-free; used by camera_driver, robot_sim and the tests).
add_library(msl_scene STATIC
  src/scenario.cpp
  src/ball_physics.cpp
  src/robot_motion.cpp
  src/scene.cpp
  src/renderer.cpp
  src/dataset_export.cpp
  src/robot_of_scenario.cpp)
target_include_directories(msl_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(msl_scene PUBLIC msl_geometry msl_common_core msl_robot_description Eigen3::Eigen opencv_core
                      PRIVATE msl_dataset opencv_imgcodecs yaml-cpp)
target_compile_features(msl_scene PUBLIC cxx_std_17)

add_executable(msl_scene_export tools/scene_export_main.cpp)
target_link_libraries(msl_scene_export PRIVATE msl_scene)
