# msl-launch with real processes. Domain ids 70-79, one per test, so ctest -j runs them side by side.
# Included from tests/unit/launcher (and possibly tests/integration): register once.
get_property(registered GLOBAL PROPERTY MSL_LAUNCHER_INTEGRATION_REGISTERED)
if(registered)
  return()
endif()
set_property(GLOBAL PROPERTY MSL_LAUNCHER_INTEGRATION_REGISTERED TRUE)

set(here ${CMAKE_CURRENT_LIST_DIR})
set(launch $<TARGET_FILE:msl-launch>)
add_test(NAME integration.launcher_order COMMAND ${here}/order.sh ${launch} 70)
add_test(NAME integration.launcher_respawn COMMAND ${here}/respawn.sh ${launch} 71)
add_test(NAME integration.launcher_max_retries COMMAND ${here}/max_retries.sh ${launch} 72)
add_test(NAME integration.launcher_shutdown COMMAND ${here}/shutdown.sh ${launch} 73)
add_test(NAME integration.launcher_validation COMMAND ${here}/validation.sh ${launch} 74 ${PROJECT_SOURCE_DIR}/config/deployments)
add_test(NAME integration.launcher_demo COMMAND ${here}/demo.sh ${launch} 75 ${PROJECT_SOURCE_DIR}/config/deployments)
set_tests_properties(integration.launcher_order integration.launcher_respawn integration.launcher_max_retries
  integration.launcher_shutdown integration.launcher_validation integration.launcher_demo PROPERTIES TIMEOUT 60)
# Counts 30 fps frames: keep the CPU free of other tests meanwhile.
set_tests_properties(integration.launcher_demo PROPERTIES RUN_SERIAL TRUE)
