# Parameter declarations (DDS-free: the unit test checks config/nav_fuser.yaml with them).
add_library(msl_nav_fuser_params STATIC nav_fuser_params.cpp)
target_include_directories(msl_nav_fuser_params PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(msl_nav_fuser_params PUBLIC msl_nav_fuser_core msl_params msl_robot_description)

add_library(msl_nav_fuser_node STATIC nav_fuser_node.cpp)
target_link_libraries(msl_nav_fuser_node PUBLIC msl_nav_fuser_params msl_runtime)

add_executable(msl_nav_fuser main.cpp)
target_link_libraries(msl_nav_fuser PRIVATE msl_nav_fuser_node)
