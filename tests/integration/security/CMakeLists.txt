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
# Access control between our probes (domain 109): without a grant a valid identity can neither publish nor
# subscribe a topic.
if(TARGET msl-keystore AND TARGET msl_probe_pub AND TARGET msl_probe_sub)
  add_test(NAME integration.security_no_permission
           COMMAND ${sec_here}/no_permission.sh $<TARGET_FILE_DIR:msl_probe_pub> 109)
  set_tests_properties(integration.security_no_permission PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)
endif()
