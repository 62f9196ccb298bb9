# The soak benchmark (soak.sh), started for half a minute so the README's command is known to run (domain 59).
if(TARGET msl-launch)
  add_test(NAME benchmark.soak_smoke
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/soak_smoke.sh $<TARGET_FILE_DIR:msl-launch> 59)
  set_tests_properties(benchmark.soak_smoke PROPERTIES TIMEOUT 180 RUN_SERIAL TRUE LABELS realtime)
endif()
