# msl-eval on scenarios exported as datasets (tests/integration/eval/eval.sh). The offline test needs chromium
# (skipped, exit 77, without it).
if(TARGET msl-eval AND TARGET msl_scene_export)
  set(eval_bin $<TARGET_FILE_DIR:msl-eval>)
  set(eval_here ${CMAKE_CURRENT_SOURCE_DIR})
  add_test(NAME integration.eval_offline COMMAND ${eval_here}/eval.sh ${eval_bin} ${CMAKE_SOURCE_DIR} offline)
  set_tests_properties(integration.eval_offline PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
  # Footage from an independent simulator, shipped defaults (../shared/datasets beside the checkout).
  add_test(NAME integration.eval_foreign_datasets COMMAND ${eval_here}/foreign.sh ${eval_bin} ${CMAKE_SOURCE_DIR})
  set_tests_properties(integration.eval_foreign_datasets PROPERTIES TIMEOUT 300)
  # A team dataset: msl_scene_export --team, msl-eval and msl_landing_crlb on it.
  add_test(NAME integration.eval_team_dataset COMMAND ${eval_here}/team.sh ${eval_bin} ${CMAKE_SOURCE_DIR})
  set_tests_properties(integration.eval_team_dataset PROPERTIES TIMEOUT 300)
  # A match of six lobs seen by two robots: the team learns the ball's Cd from flight to flight.
  add_test(NAME integration.eval_team_match COMMAND ${eval_here}/team_match.sh ${eval_bin} ${CMAKE_SOURCE_DIR})
  set_tests_properties(integration.eval_team_match PROPERTIES TIMEOUT 300)
  # Bad dataset folders (missing, empty, NaN, out of order, truncated, a corrupt image) named by msl-eval.
  if(TARGET msl-launch)
    add_test(NAME integration.eval_bad_datasets COMMAND ${eval_here}/bad_datasets.sh ${eval_bin} ${CMAKE_SOURCE_DIR})
    set_tests_properties(integration.eval_bad_datasets PROPERTIES TIMEOUT 300)
  endif()
  # Live vs offline for every scenario: tests/integration/e2e.
endif()
