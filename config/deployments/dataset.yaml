# Offline run on a recorded dataset in the ASL/EuRoC layout (cam0/data.csv + cam0/data/*.png, imu0/data.csv):
# the camera driver plays the images, robot_sim plays the IMU and wheel data of the same folder.
#   msl-launch dataset --set DATASET=/data/msl/lob_03
# Schema: example.yaml.
name: dataset
namespace: ${NAMESPACE:-}
domain_id: ${ROS_DOMAIN_ID:-0}
variables:
  RECORDING: /tmp/msl/recordings/dataset.mcap

processes:
  - name: robot_sim
    executable: msl_robot_sim
    config: ../robot_sim.yaml
    params: {source: dataset, dataset: "${DATASET:?give the dataset folder: --set DATASET=/path/to/folder}"}
    required: true              # the end of the data ends the run

  - name: camera_driver
    executable: msl_camera_driver
    config: ../camera_driver.yaml
    params: {source: dataset, dataset: "${DATASET}"}
    depends_on: {robot_sim: started}
    required: true

  - name: nav_fuser
    executable: msl_nav_fuser
    config: ../nav_fuser.yaml
    depends_on: {robot_sim: started}

  - name: ball_detector
    executable: msl_ball_detector
    config: ../ball_detector.yaml

  - name: trajectory_estimator
    executable: msl_trajectory_estimator
    config: ../trajectory_estimator.yaml

  - name: recorder
    executable: msl_recorder
    config: ../recorder.yaml
    params: {output: "${RECORDING}"}
    stop_timeout_s: 10
