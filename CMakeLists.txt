cmake_minimum_required(VERSION 3.22)
project(msl_ball_perception VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Every executable in one folder: the launcher finds its siblings there.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(MSL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MSL_BUILD_TESTS "Build tests and benchmarks" ON)
option(MSL_WITH_DDS "Build the DDS runtime, generated types and nodes (OFF: DDS-free cores only)" ON)
option(MSL_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; with MSL_SANITIZE)" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

add_compile_options(-Wall -Wextra)
if(MSL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(MSL_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MSL_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
  endif()
  # Coverage instrumentation everywhere; each fuzz target links libFuzzer's main itself.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

if(MSL_WITH_DDS)
  find_package(fastcdr REQUIRED)
  find_package(fastrtps REQUIRED)
endif()
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d)
find_package(Ceres REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)

# Generated DDS types never get our warning flags: they are not our code.
if(MSL_WITH_DDS)
  add_subdirectory(idl)
endif()
add_subdirectory(components)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/launcher/CMakeLists.txt)
  add_subdirectory(launcher)
endif()

if(MSL_BUILD_TESTS)
  find_package(GTest REQUIRED)
  find_package(benchmark REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()

# Install on the robot PC: the executables, config/ (components, deployments, scenarios, robots), the IDL and
# the msl_msgs ROS 2 package, and the systemd unit msl-launch@.service. `cpack` in a build tree makes the .deb.
include(GNUInstallDirs)
set(msl_programs msl-launch msl-keystore msl-eval msl-export msl_landing_crlb msl_camera_driver msl_ball_detector msl_nav_fuser
                 msl_trajectory_estimator msl_recorder msl_player msl_robot_sim msl_sim_report msl_scene_export
                 msl_probe_pub msl_probe_sub)
foreach(program ${msl_programs})
  if(TARGET ${program})
    install(TARGETS ${program} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endforeach()
install(DIRECTORY config/ DESTINATION ${CMAKE_INSTALL_DATADIR}/msl/config PATTERN systemd EXCLUDE)
install(DIRECTORY idl/ DESTINATION ${CMAKE_INSTALL_DATADIR}/msl/idl PATTERN CMakeLists.txt EXCLUDE)
install(FILES idl/msl_msgs/CMakeLists.txt DESTINATION ${CMAKE_INSTALL_DATADIR}/msl/idl/msl_msgs)
# The unit names absolute paths: written at install time, for the prefix installed to (cpack: /usr).
set(MSL_SYSTEMD_UNIT_DIR lib/systemd/system CACHE STRING "where msl-launch@.service goes, in the prefix")
install(CODE "
  set(MSL_BINDIR \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}\")
  set(MSL_DEPLOYMENTS_DIR \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/msl/config/deployments\")
  set(unit \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${MSL_SYSTEMD_UNIT_DIR}/msl-launch@.service\")
  message(STATUS \"Installing: \${unit}\")
  configure_file(\"${CMAKE_SOURCE_DIR}/config/systemd/msl-launch@.service\" \"\${unit}\" @ONLY)
")

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME msl-ball-perception)
set(CPACK_PACKAGE_VENDOR "MSL ball perception team")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Real-time 3D ball trajectory estimation for RoboCup MSL over DDS")
set(CPACK_PACKAGE_CONTACT "MSL ball perception team <msl@localhost>")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
# Dependencies on Debian's runtime packages, read off the executables' shared libraries (dpkg-shlibdeps).
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
include(CPack)
