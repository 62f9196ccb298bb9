add_executable(test_team_estimator test_team_fusion.cpp)
target_link_libraries(test_team_estimator PRIVATE msl_team_estimator_core msl_landing_bound msl_te_scene_sim
                                                  GTest::gtest_main)
gtest_discover_tests(test_team_estimator DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

if(TARGET msl_team_estimator)
  # The shipped config loads (--check-params touches no DDS) and a bad robot list is a configuration error.
  add_test(NAME team_estimator.config_loads
           COMMAND msl_team_estimator --config ${CMAKE_SOURCE_DIR}/config/team_estimator.yaml --check-params)
  add_test(NAME team_estimator.bad_robot_list
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bad_robot_list.sh $<TARGET_FILE:msl_team_estimator>
                   ${CMAKE_SOURCE_DIR}/config/team_estimator.yaml)
endif()
