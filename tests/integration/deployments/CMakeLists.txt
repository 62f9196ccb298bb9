# Every shipped deployment started for real (not only parsed): dataset.yaml on a foreign dataset, robot.yaml
# with a video file for the camera and a CycloneDDS peer for the robot's joints and IMU, replay.yaml on a
# recording of sim.yaml, team.yaml with two robots (domains 101-104, 122). Real time at 30 fps: optimised
# build (label realtime), one at a time.
set(dep_here ${CMAKE_CURRENT_SOURCE_DIR})
set(dep_bin $<TARGET_FILE_DIR:msl-launch>)
set(foreign_dataset ${CMAKE_SOURCE_DIR}/../shared/datasets/keeper_lob_s101)
if(TARGET msl-launch AND TARGET msl-eval AND TARGET msl-export)
  add_test(NAME integration.deployment_dataset
           COMMAND ${dep_here}/dataset.sh ${dep_bin} ${CMAKE_SOURCE_DIR} ${foreign_dataset} 101)
  set_tests_properties(integration.deployment_dataset PROPERTIES TIMEOUT 180 RUN_SERIAL TRUE LABELS realtime)
endif()
if(TARGET msl-launch AND TARGET msl_cyclone_peer AND TARGET msl_test_video_writer AND TARGET msl-eval)
  add_test(NAME integration.deployment_robot COMMAND ${dep_here}/robot.sh ${dep_bin} ${CMAKE_SOURCE_DIR} 102)
  set_tests_properties(integration.deployment_robot PROPERTIES TIMEOUT 180 RUN_SERIAL TRUE LABELS realtime)
endif()
if(TARGET msl-launch AND TARGET msl_player AND TARGET msl-export)
  add_test(NAME integration.deployment_replay COMMAND ${dep_here}/replay.sh ${dep_bin} ${CMAKE_SOURCE_DIR} 103)
  set_tests_properties(integration.deployment_replay PROPERTIES TIMEOUT 240 RUN_SERIAL TRUE LABELS realtime)
endif()
# team.yaml: two robots' pipelines and the team estimator (domain 122).
if(TARGET msl-launch AND TARGET msl_team_estimator)
  add_test(NAME integration.deployment_team COMMAND ${dep_here}/team.sh ${dep_bin} ${CMAKE_SOURCE_DIR} 122)
  set_tests_properties(integration.deployment_team PROPERTIES TIMEOUT 240 RUN_SERIAL TRUE LABELS realtime)
endif()
