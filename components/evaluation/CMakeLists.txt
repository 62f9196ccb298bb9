# Judging tracks against ground truth (DDS-free), and the process that prints it for simulated runs.
add_library(msl_evaluation STATIC src/flight_evaluator.cpp)
target_include_directories(msl_evaluation PUBLIC include)
target_link_libraries(msl_evaluation PUBLIC msl_common_core Eigen3::Eigen)

if(MSL_WITH_DDS)
  add_executable(msl_sim_report node/sim_report_main.cpp)
  target_link_libraries(msl_sim_report PRIVATE msl_evaluation msl_runtime)
endif()
