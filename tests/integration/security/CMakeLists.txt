# DDS Security (SROS2 keystores): the secured sim deployment with outsiders on its domain (domain 113, real
# time: optimised build), and bad keystores named at start-up.
set(sec_here ${CMAKE_CURRENT_SOURCE_DIR})
set(sec_bin $<TARGET_FILE_DIR:msl-launch>)
if(TARGET msl-launch AND TARGET msl-keystore)
  add_test(NAME integration.security_bad_keystore COMMAND ${sec_here}/bad_keystore.sh ${sec_bin} ${CMAKE_SOURCE_DIR})
  set_tests_properties(integration.security_bad_keystore PROPERTIES TIMEOUT 120)
endif()
if(TARGET msl-launch AND TARGET msl-keystore AND TARGET msl_cyclone_peer)
  add_test(NAME integration.security_sim COMMAND ${sec_here}/secured_sim.sh ${sec_bin} ${CMAKE_SOURCE_DIR} 113)
  set_tests_properties(integration.security_sim PROPERTIES TIMEOUT 240 RUN_SERIAL TRUE LABELS realtime)
endif()
