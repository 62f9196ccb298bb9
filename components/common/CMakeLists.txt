# DDS-free parameter loading (yaml-cpp): nodes and tools use it; core libraries never do.
add_library(msl_params STATIC src/params.cpp)
target_include_directories(msl_params PUBLIC include)
target_link_libraries(msl_params PUBLIC yaml-cpp)

# The DDS runtime every node links: participant, QoS, typed endpoints, parameters, signals, diagnostics.
add_library(msl_runtime STATIC src/node.cpp src/peer_watch.cpp src/topics.cpp src/signals.cpp src/log.cpp src/ros_time.cpp)
target_include_directories(msl_runtime PUBLIC include)
target_link_libraries(msl_runtime PUBLIC msl_params msl_security msl_common_core msl_msgs_all fastrtps Threads::Threads)

# A real two-process demo and the transport probe used by tests and the latency benchmark.
add_executable(msl_probe_pub node/probe_pub.cpp)
target_link_libraries(msl_probe_pub PRIVATE msl_runtime)
add_executable(msl_probe_sub node/probe_sub.cpp)
target_link_libraries(msl_probe_sub PRIVATE msl_runtime)
