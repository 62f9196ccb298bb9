# Real processes over real DDS. Each test has its own domain id so ctest -j can run them side by side.
set(bin $<TARGET_FILE_DIR:msl_probe_pub>)
set(here ${CMAKE_CURRENT_SOURCE_DIR})

add_test(NAME integration.image_throughput_default COMMAND ${here}/image_throughput.sh ${bin} default 61)
add_test(NAME integration.image_throughput_udp COMMAND ${here}/image_throughput.sh ${bin} udp 62)
add_test(NAME integration.param_errors COMMAND ${here}/param_errors.sh ${bin} ${CMAKE_SOURCE_DIR}/tests/data/params)
add_test(NAME integration.sigint COMMAND ${here}/sigint.sh ${bin} 63)
add_test(NAME integration.no_scene_symbols COMMAND ${here}/no_scene_symbols.sh ${bin})
# Every node in every start-up state, and mid-flight in a sim deployment (real time: optimised build).
add_test(NAME integration.shutdown_states COMMAND ${here}/shutdown_states.sh ${bin} ${CMAKE_SOURCE_DIR} 67)
set_tests_properties(integration.shutdown_states PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE LABELS realtime)
# The README's quick start command (builds nothing new: the tree it uses is this one).
add_test(NAME integration.quickstart_run COMMAND ${here}/quickstart_run.sh ${CMAKE_SOURCE_DIR} 68)
set_tests_properties(integration.quickstart_run PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE LABELS realtime)
# pose_source odom (with the kicker joint) gives the tf tracks on a turning kicker (a sim run: real time).
add_test(NAME integration.estimator_pose_source COMMAND ${here}/pose_source.sh ${bin} ${CMAKE_SOURCE_DIR} 105)
set_tests_properties(integration.estimator_pose_source PROPERTIES TIMEOUT 180 RUN_SERIAL TRUE LABELS realtime)
# The /dev/shm comparison needs no other DDS process starting or stopping meanwhile.
set_tests_properties(integration.sigint PROPERTIES RUN_SERIAL TRUE)
# Best-effort frames: keep the CPU free of other tests while counting.
set_tests_properties(integration.image_throughput_default integration.image_throughput_udp PROPERTIES TIMEOUT 60 RUN_SERIAL TRUE)

if(TARGET msl_trajectory_estimator AND TARGET msl_te_scene_sim)
  add_executable(msl_estimator_feed estimator_feed.cpp)
  target_link_libraries(msl_estimator_feed PRIVATE msl_te_scene_sim msl_runtime)
  add_test(NAME integration.trajectory_estimator_node
           COMMAND ${here}/estimator_node.sh ${bin} 64 ${CMAKE_SOURCE_DIR}/config/trajectory_estimator.yaml)
  set_tests_properties(integration.trajectory_estimator_node PROPERTIES TIMEOUT 60 RUN_SERIAL TRUE)
endif()

# A foreign DDS vendor reads our topics by ROS 2 names and types.
if(TARGET msl_cyclone_peer)
  add_test(NAME interop.cyclone_reads_images COMMAND ${here}/cyclone_images.sh ${bin} 65)
  set_tests_properties(interop.cyclone_reads_images PROPERTIES TIMEOUT 60 RUN_SERIAL TRUE)
  if(TARGET msl_nav_fuser)
    add_test(NAME interop.cyclone_feeds_nav_fuser
             COMMAND ${here}/cyclone_nav.sh ${bin} 66 ${CMAKE_SOURCE_DIR}/config/nav_fuser.yaml)
    set_tests_properties(interop.cyclone_feeds_nav_fuser PROPERTIES TIMEOUT 60 RUN_SERIAL TRUE)
  endif()
endif()

# Offline evaluation (msl-eval) on exported scenarios, its HTML report in Chromium, and live vs offline.
add_subdirectory(eval)

# End to end per shipped scenario: live thresholds and live vs offline.
add_subdirectory(e2e)

# camera_driver's video source as a real process (domain 80), ball_detector alongside with camera_info.
add_subdirectory(camera)

# Every file in config/deployments started by a test (after camera/: it uses its video writer).
add_subdirectory(deployments)

# The .deb: built, unpacked, its dataset.yaml run, its systemd unit verified.
add_subdirectory(install)

# The ROS 2 graph (ros_discovery_info) read by a CycloneDDS peer while sim.yaml runs (domain 117).
if(TARGET msl_cyclone_graph AND TARGET msl-launch)
  add_test(NAME interop.ros_graph COMMAND ${here}/ros_graph.sh $<TARGET_FILE_DIR:msl-launch> ${CMAKE_SOURCE_DIR} 117)
  set_tests_properties(interop.ros_graph PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE LABELS realtime)
endif()

# DDS Security: a secured sim deployment against outsiders, bad keystores at start-up.
add_subdirectory(security)

# Faults of real processes: kill -9 of each component mid-flight (domain 107, real time: optimised build).
add_subdirectory(faults)
