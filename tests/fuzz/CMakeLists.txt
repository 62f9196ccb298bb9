# One libFuzzer target per parser that takes outside input. With MSL_FUZZ (clang, ASan + UBSan) each runs for a
# bounded time (label fuzz, FUZZ_SECONDS each, 20 by default) from its seed corpus (corpus/<target>, never
# written: new inputs go to the build tree) and prints -print_final_stats. Every build replays the seeds and the
# crashes found (regressions/<target>) through replay_main.cpp, so a fixed crash stays fixed.
set(fuzz_here ${CMAKE_CURRENT_SOURCE_DIR})
set(FUZZ_SECONDS 20 CACHE STRING "how long each fuzz test runs [s]")
# A fixed seed: .ci/run replays the same search every time (a regression check, not a lottery); explore with
# another seed and longer runs by hand (-DFUZZ_SEED=0 is libFuzzer's random seed).
set(FUZZ_SEED 1 CACHE STRING "libFuzzer -seed of the fuzz tests")
# name:library:... (a target is built only when its libraries are).
set(fuzz_candidates
    "mcap_reader:msl_recorder_core"
    "params:msl_params"
    "deployment:msl_launch_core"
    "dataset:msl_dataset:msl_robot_description:msl_robot_sim_core"
    "camera_info:msl_geometry:msl_camera_driver_core:msl_robot_description"
    "detector:msl_ball_detector_core"
    "nav_fuser:msl_nav_fuser_core"
    "estimator:msl_trajectory_estimator_core"
    "cdr:msl_runtime:msl_msgs_all")
set(fuzz_targets)
foreach(entry ${fuzz_candidates})
  string(REPLACE ":" ";" libs ${entry})
  list(POP_FRONT libs name)
  set(have TRUE)
  foreach(lib ${libs})
    if(NOT TARGET ${lib})
      set(have FALSE)
    endif()
  endforeach()
  if(have)
    list(APPEND fuzz_targets "${entry}")
  endif()
endforeach()
set(all_fuzzers)
foreach(entry ${fuzz_targets})
  string(REPLACE ":" ";" libs ${entry})
  list(POP_FRONT libs name)
  # Every build replays the seeds and the regressions; the sanitizer build also fuzzes from them.
  add_executable(replay_${name} fuzz_${name}.cpp replay_main.cpp)
  target_link_libraries(replay_${name} PRIVATE ${libs})
  set(inputs ${fuzz_here}/corpus/${name})
  if(EXISTS ${fuzz_here}/regressions/${name})
    list(APPEND inputs ${fuzz_here}/regressions/${name})
  endif()
  add_test(NAME fuzz_replay.${name} COMMAND replay_${name} ${inputs})
  if(MSL_FUZZ)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_libraries(fuzz_${name} PRIVATE ${libs})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name} ${CMAKE_CURRENT_BINARY_DIR}/artifacts)
    add_test(NAME fuzz.${name}
             COMMAND fuzz_${name} -max_total_time=${FUZZ_SECONDS} -seed=${FUZZ_SEED} -timeout=60 -print_final_stats=1 -max_len=65536
                     -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/artifacts/${name}-
                     ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name} ${fuzz_here}/corpus/${name})
    set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 600 FIXTURES_REQUIRED fuzz_folders)
    list(APPEND all_fuzzers fuzz_${name})
  endif()
endforeach()
if(MSL_FUZZ)
  add_custom_target(fuzzers DEPENDS ${all_fuzzers})
  # The output corpus and artifact folders, made again at test time (libFuzzer stops if one is missing).
  set(folders ${CMAKE_CURRENT_BINARY_DIR}/artifacts)
  foreach(entry ${fuzz_targets})
    string(REPLACE ":" ";" libs ${entry})
    list(POP_FRONT libs name)
    list(APPEND folders ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})
  endforeach()
  add_test(NAME fuzz.folders COMMAND ${CMAKE_COMMAND} -E make_directory ${folders})
  set_tests_properties(fuzz.folders PROPERTIES LABELS fuzz FIXTURES_SETUP fuzz_folders)
endif()
