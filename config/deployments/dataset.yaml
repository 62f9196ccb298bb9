# Runs the pipeline live on a dataset folder (../shared/design/DATASET.md): the camera driver plays cam0 at its
# recorded pace, robot_sim plays joints0 + imu0 of the same folder on the same time base, the nav fuser takes
# the robot from the folder's sensor files; the recorder keeps /ball/tracks and the rest. The run ends by
# itself at the end of the images (msl-eval DATASET gives the same tracks offline).
#   msl-launch dataset --set DATASET=../shared/datasets/keeper_lob_s101
# Schema: example.yaml.
name: dataset
namespace: ${NAMESPACE:-}
domain_id: ${ROS_DOMAIN_ID:-0}
variables:
  RECORDING: /tmp/msl/recordings/dataset-${LAUNCH_TIME_NS}.mcap
  # Dataset time zero (its first image) on the wall clock: the launch plus a margin in which every process
  # starts and matches, as sim.yaml does for a scenario.
  START_MARGIN_S: "4"

processes:
  - name: robot_sim
    executable: msl_robot_sim
    config: ../robot_sim.yaml
    params:
      source: dataset
      dataset_path: "${DATASET:?give the dataset folder: --set DATASET=/path/to/folder}"
      time_zero_ns: ${LAUNCH_TIME_NS}
      time_zero_delay_s: ${START_MARGIN_S}
    # Not required: its data may end a moment before the last image, and the images end the run.

  - name: camera_driver
    executable: msl_camera_driver
    config: ../camera_driver.yaml
    params:
      source: dataset
      dataset.path: "${DATASET}"
      dataset.rebase: true
      time_zero_ns: ${LAUNCH_TIME_NS}
      time_zero_delay_s: ${START_MARGIN_S}
      exit_at_end: true
    required: true              # the end of the images ends the run

  - name: nav_fuser
    executable: msl_nav_fuser
    config: ../nav_fuser.yaml
    params: {robot: "${DATASET}"}

  - name: ball_detector
    executable: msl_ball_detector
    config: ../ball_detector.yaml

  - name: trajectory_estimator
    executable: msl_trajectory_estimator
    config: ../trajectory_estimator.yaml

  - name: recorder
    executable: msl_recorder
    config: ../recorder.yaml
    params:
      output: "${RECORDING}"
      exclude: [/camera/image_raw]
    stop_timeout_s: 10
