# Judging tracks against ground truth (DDS-free), and the process that prints it for simulated runs.
add_library(msl_evaluation STATIC src/flight_evaluator.cpp)
target_include_directories(msl_evaluation PUBLIC include)
target_link_libraries(msl_evaluation PUBLIC msl_common_core Eigen3::Eigen)

# Offline evaluation (DDS-free): the cores run on a dataset folder, metrics, tracks.csv, metrics.json and the
# self-contained report.html.
# The Cramer-Rao bound of the landing point (a robot, or a team), on its own for the team's unit tests.
add_library(msl_landing_bound STATIC src/landing_crlb.cpp)
target_include_directories(msl_landing_bound PUBLIC include)
target_link_libraries(msl_landing_bound PUBLIC msl_trajectory_estimator_core msl_geometry)

add_library(msl_offline_eval STATIC src/offline_run.cpp src/offline_team.cpp src/offline_metrics.cpp
                                    src/html_report.cpp)
target_include_directories(msl_offline_eval PUBLIC include)
target_link_libraries(msl_offline_eval
  PUBLIC msl_evaluation msl_landing_bound msl_ball_detector_core msl_camera_driver_core msl_nav_fuser_core
         msl_trajectory_estimator_core msl_team_estimator_core msl_geometry msl_dataset
  PRIVATE msl_robot_sim_core msl_robot_description)
target_compile_features(msl_offline_eval PUBLIC cxx_std_17)

# The landing-point bound of a scenario's kicks or a dataset's first flight (used by the end-to-end tests).
add_executable(msl_landing_crlb node/landing_crlb_main.cpp)
target_link_libraries(msl_landing_crlb PRIVATE msl_offline_eval msl_scene)

if(MSL_WITH_DDS)
  add_executable(msl_sim_report node/sim_report_main.cpp)
  target_link_libraries(msl_sim_report PRIVATE msl_evaluation msl_scene msl_runtime)

  # msl-eval uses the components' own parameter loaders. The estimators' and the detector's live in their
  # node folders (the detector's file needs the DDS runtime headers), so msl-eval builds with the nodes.
  add_executable(msl-eval
    node/eval_main.cpp
    ${PROJECT_SOURCE_DIR}/components/trajectory_estimator/node/estimator_params.cpp
    ${PROJECT_SOURCE_DIR}/components/team_estimator/node/team_params.cpp
    ${PROJECT_SOURCE_DIR}/components/ball_detector/node/ball_detector_node.cpp)
  target_include_directories(msl-eval PRIVATE
    ${PROJECT_SOURCE_DIR}/components/trajectory_estimator/node
    ${PROJECT_SOURCE_DIR}/components/team_estimator/node
    ${PROJECT_SOURCE_DIR}/components/ball_detector/node)
  target_link_libraries(msl-eval PRIVATE msl_offline_eval msl_nav_fuser_params msl_robot_description msl_params msl_runtime
                                         opencv_imgproc)
  target_compile_definitions(msl-eval PRIVATE MSL_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
endif()
