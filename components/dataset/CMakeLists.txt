# The DATASET.md folder, read and written in one place (DDS-free): cam0 image lists, joints0 / imu0 samples,
# ball0 / robot0 ground truth, their CSV headers, a team's team.yaml, and the track CSV (msl-eval's
# tracks.csv, msl-export --csv).
# The sensor files are the robot description's (msl_robot_description).
add_library(msl_dataset STATIC src/dataset.cpp src/team.cpp src/track_csv.cpp)
target_include_directories(msl_dataset PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(msl_dataset PUBLIC msl_common_core msl_robot_description Eigen3::Eigen PRIVATE yaml-cpp)
target_compile_features(msl_dataset PUBLIC cxx_std_17)
