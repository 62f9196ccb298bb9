# Google Benchmark of the estimator core (not registered as a test).
add_executable(bench_trajectory_estimator bench_trajectory_estimator.cpp)
target_link_libraries(bench_trajectory_estimator PRIVATE msl_te_scene_sim benchmark::benchmark)
