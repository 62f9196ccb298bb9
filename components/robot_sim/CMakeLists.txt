# DDS-free robot simulator core: drive truth, encoder / IMU models, scene adapter, dataset playback. Node in node/.
add_library(msl_robot_sim_core STATIC src/drive.cpp src/sensors.cpp src/dataset.cpp)
target_include_directories(msl_robot_sim_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(msl_robot_sim_core PUBLIC msl_geometry msl_common_core Eigen3::Eigen PRIVATE msl_dataset)
target_compile_features(msl_robot_sim_core PUBLIC cxx_std_17)

# Truth from the shared scenario (config/scenarios): the same timeline the synthetic camera renders.
add_library(msl_robot_sim_scene STATIC src/scene_truth.cpp)
target_link_libraries(msl_robot_sim_scene PUBLIC msl_robot_sim_core msl_scene)

if(MSL_WITH_DDS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/node/CMakeLists.txt)
  add_subdirectory(node)
endif()
