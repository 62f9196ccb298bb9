# Container integration tests without a Docker engine: every component in its own network namespace (ip netns,
# veths on one bridge), UDP only. Root needed; without root or `ip netns` the scripts exit 77 (skipped).
# docker/run_e2e.sh is the same scenario under `docker compose` (not registered: it builds the image).
set(here ${CMAKE_CURRENT_SOURCE_DIR})
set(bin $<TARGET_FILE_DIR:msl_trajectory_estimator>)
add_test(NAME container.netns_e2e COMMAND ${here}/netns_e2e.sh ${bin} 40)
add_test(NAME container.netns_fault COMMAND ${here}/netns_fault.sh ${bin} 41)
# Two robots and the team estimator in three namespaces, one robot behind a lossy, slow link (msl_netns_relay).
add_test(NAME container.netns_team COMMAND ${here}/netns_team.sh ${bin} 42)
# 30 fps 640x480 images over UDP between 7-8 namespaces: keep the CPU free of other tests while they run.
set_tests_properties(container.netns_e2e container.netns_fault container.netns_team PROPERTIES
  RUN_SERIAL TRUE SKIP_RETURN_CODE 77 TIMEOUT 240 LABELS realtime)

# A lossy, slow cable between namespaces (no netem in these kernels): netns_team.sh puts it on one robot's link.
add_executable(msl_netns_relay netns_relay.cpp)
target_link_libraries(msl_netns_relay PRIVATE msl_runtime)
