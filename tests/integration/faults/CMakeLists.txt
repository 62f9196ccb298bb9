# Faults of real processes (issue 15): each component killed mid-flight of a six-kick sim run (domain 107).
if(TARGET msl-launch AND TARGET msl-export AND TARGET msl_landing_crlb)
  add_test(NAME integration.kill_components
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/kill_components.sh $<TARGET_FILE_DIR:msl-launch> ${CMAKE_SOURCE_DIR} 107)
  set_tests_properties(integration.kill_components PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE LABELS realtime)
endif()

# Sensor faults (issue 15): IMU stall, wheel time jump, duplicated / reordered / burst / 10 fps frames (domain 108).
if(TARGET msl-launch AND TARGET msl-export)
  add_test(NAME integration.sensor_faults
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sensor_faults.sh $<TARGET_FILE_DIR:msl-launch> ${CMAKE_SOURCE_DIR} 108)
  set_tests_properties(integration.sensor_faults PROPERTIES TIMEOUT 240 RUN_SERIAL TRUE LABELS realtime)
endif()

# CPU starvation (issue 15): both cores loaded for 10 s mid-run (domain 100).
if(TARGET msl-launch)
  add_test(NAME integration.cpu_starvation
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cpu_starvation.sh $<TARGET_FILE_DIR:msl-launch> ${CMAKE_SOURCE_DIR} 100)
  set_tests_properties(integration.cpu_starvation PROPERTIES TIMEOUT 240 RUN_SERIAL TRUE LABELS realtime)
endif()

# Malformed messages on each node's topics (issue 15), real processes under the sanitizers (domain 86).
add_executable(msl_bad_messages bad_messages.cpp)
target_link_libraries(msl_bad_messages PRIVATE msl_runtime)
add_test(NAME integration.bad_messages
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bad_messages.sh $<TARGET_FILE_DIR:msl_bad_messages> ${CMAKE_SOURCE_DIR} 86)
set_tests_properties(integration.bad_messages PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)
