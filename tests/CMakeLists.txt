include(GoogleTest)

# Label "realtime": tests whose processes must keep 30 fps (renderer, live pipeline, recorder at full rate).
# scripts/test.sh runs them against the optimised build; everything else runs under ASan/UBSan.

# Every unit test folder builds one gtest executable; every benchmarks folder Google Benchmark executables.
foreach(component security common geometry robot_description dataset trajectory_estimator team_estimator scene ball_detector nav_fuser camera_driver robot_sim recorder evaluation launcher)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/unit/${component}/CMakeLists.txt)
    add_subdirectory(unit/${component})
  endif()
  # Benchmarks measure the optimised build; the sanitizer tree skips them (they run no test there).
  if(NOT MSL_SANITIZE AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/${component}/CMakeLists.txt)
    add_subdirectory(benchmarks/${component})
  endif()
endforeach()

# Fuzz targets (MSL_FUZZ, clang) or, in every other build, their seed and regression inputs replayed.
add_subdirectory(fuzz)

if(MSL_WITH_DDS)
  add_subdirectory(benchmarks/pipeline)
  add_subdirectory(benchmarks/soak)
  add_subdirectory(interop)
  add_subdirectory(integration)
  if(TARGET msl_trajectory_estimator)
    add_subdirectory(container)
  endif()
endif()
