# Faults of real processes (issue 15): each component killed mid-flight of a six-kick sim run (domain 107).
if(TARGET msl-launch AND TARGET msl-export AND TARGET msl_landing_crlb)
  add_test(NAME integration.kill_components
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/kill_components.sh $<TARGET_FILE_DIR:msl-launch> ${CMAKE_SOURCE_DIR} 107)
  set_tests_properties(integration.kill_components PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE LABELS realtime)
endif()
