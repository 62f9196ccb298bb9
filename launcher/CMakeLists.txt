# msl-launch: starts and supervises a deployment (config/deployments/*.yaml).

# DDS-free core: deployment model, parser and validator, supervisor state machine, command lines, output, tables.
add_library(msl_launch_core STATIC
  src/deployment.cpp src/variables.cpp src/supervisor.cpp src/command.cpp src/output.cpp src/status_table.cpp
  src/param_check.cpp)
target_include_directories(msl_launch_core PUBLIC include)
target_link_libraries(msl_launch_core PUBLIC yaml-cpp)

# POSIX process handling (fork/exec, process groups, signalfd, poll loop); still no DDS.
add_library(msl_launch_posix STATIC src/spawn.cpp src/runner.cpp src/run_commands.cpp src/shm_cleanup.cpp
  src/stuck_report.cpp)
target_link_libraries(msl_launch_posix PUBLIC msl_launch_core Threads::Threads)

if(MSL_WITH_DDS)
  add_executable(msl-launch node/main.cpp node/health_monitor.cpp)
  target_link_libraries(msl-launch PRIVATE msl_launch_posix msl_runtime)
  add_executable(msl-keystore node/keystore_main.cpp)
  target_link_libraries(msl-keystore PRIVATE msl_launch_core msl_runtime msl_security)
  target_compile_definitions(msl-launch PRIVATE
    MSL_DEPLOYMENTS_DIR="${PROJECT_SOURCE_DIR}/config/deployments"
    MSL_BUILD_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
endif()
