# Recorder, player and msl-export as real processes over real DDS (domains 90-99).
set(rec_bin ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
set(rec_here ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(msl_rec_test_pub rec_test_pub.cpp)
target_link_libraries(msl_rec_test_pub PRIVATE msl_runtime)

# The whole pipeline load for 60 s (the issue asks for 60 s; DURATION is the script's third argument).
add_test(NAME integration.recorder_nothing_lost
         COMMAND ${rec_here}/nothing_lost.sh ${rec_bin} 90 60 ${CMAKE_SOURCE_DIR}/tests)
set_tests_properties(integration.recorder_nothing_lost PROPERTIES TIMEOUT 240 RUN_SERIAL TRUE LABELS realtime)

add_test(NAME integration.recorder_sigkill COMMAND ${rec_here}/sigkill.sh ${rec_bin} 91 ${CMAKE_SOURCE_DIR}/tests)
set_tests_properties(integration.recorder_sigkill PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE LABELS realtime)

# compression=zstd and lz4 (and none for the size ratio), read back by our reader and by @mcap/core.
add_test(NAME integration.recorder_compressed
         COMMAND ${rec_here}/compressed.sh ${rec_bin} 95 ${CMAKE_SOURCE_DIR}/tests)
set_tests_properties(integration.recorder_compressed PROPERTIES TIMEOUT 180 RUN_SERIAL TRUE LABELS realtime)

add_test(NAME integration.recorder_write_error COMMAND ${rec_here}/write_error.sh ${rec_bin} 92)
set_tests_properties(integration.recorder_write_error PROPERTIES TIMEOUT 60)

# msl_estimator_feed is defined by tests/integration/CMakeLists.txt (same bin/ folder).
if(TARGET msl_trajectory_estimator AND TARGET msl_te_scene_sim)
  add_test(NAME integration.recorder_estimator_replay
           COMMAND ${rec_here}/estimator_replay.sh ${rec_bin} 93 ${CMAKE_SOURCE_DIR}/config/trajectory_estimator.yaml)
  set_tests_properties(integration.recorder_estimator_replay PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)
endif()

# A recording of the live sim deployment exported with msl-export --dataset and evaluated with msl-eval: the
# track is found and its landing error at the last frame is within 5 cm of the live run's.
if(TARGET msl-eval AND TARGET msl-launch)
  add_test(NAME integration.recorder_export_eval
           COMMAND ${rec_here}/export_eval.sh ${rec_bin} ${CMAKE_SOURCE_DIR} 96)
  set_tests_properties(integration.recorder_export_eval PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE LABELS realtime)
endif()
# The same for a team: team.yaml live, msl-export --team-dataset, msl-eval on the team folder.
if(TARGET msl-eval AND TARGET msl-launch AND TARGET msl_team_estimator)
  add_test(NAME integration.recorder_team_export_eval
           COMMAND ${rec_here}/team_export_eval.sh ${rec_bin} ${CMAKE_SOURCE_DIR} 123)
  set_tests_properties(integration.recorder_team_export_eval PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE LABELS realtime)
endif()

# A reader whose side of discovery is late still gets the recording's first samples from the player.
add_executable(msl_slow_reader slow_reader.cpp)
target_link_libraries(msl_slow_reader PRIVATE msl_runtime)
add_test(NAME integration.player_slow_discovery COMMAND ${rec_here}/slow_discovery.sh ${rec_bin} 124)
set_tests_properties(integration.player_slow_discovery PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE LABELS realtime)
