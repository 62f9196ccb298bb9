# Parameter declarations (DDS-free: the unit test checks config/robot_sim.yaml with them).
add_library(msl_robot_sim_params STATIC robot_sim_params.cpp)
target_include_directories(msl_robot_sim_params PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(msl_robot_sim_params PUBLIC msl_params)

add_executable(msl_robot_sim main.cpp)
target_link_libraries(msl_robot_sim PRIVATE msl_robot_sim_params msl_robot_sim_scene msl_runtime)
