# Google Benchmark of the team estimator core (not registered as a test).
add_executable(bench_team_estimator bench_team_estimator.cpp)
target_link_libraries(bench_team_estimator PRIVATE msl_team_estimator_core msl_te_scene_sim benchmark::benchmark)
