# On the robot: the aerial-ball camera through V4L2; /robot/joint_states and /robot/imu come from the robot's
# own hardware driver (not started here), so there is no robot_sim and no ground truth.
#   msl-launch robot --set CAMERA_DEVICE=/dev/video2 --set namespace=/robot1
# Schema: example.yaml.
name: robot
namespace: ${NAMESPACE:-/robot1}
domain_id: ${ROS_DOMAIN_ID:-0}
variables:
  CAMERA_DEVICE: /dev/video0
  RECORDING_DIR: /var/log/msl

processes:
  - name: camera_driver
    executable: msl_camera_driver
    config: ../camera_driver.yaml
    params: {source: v4l2, device: "${CAMERA_DEVICE}"}
    respawn: {policy: always, max_retries: 10, delay_s: 1, max_delay_s: 10}  # a USB camera can drop out
    stop_timeout_s: 3

  # Joints and IMU from the hardware topics (/robot/joint_states, /robot/imu under the namespace).
  - name: nav_fuser
    executable: msl_nav_fuser
    config: ../nav_fuser.yaml
    respawn: {policy: on-failure, max_retries: 5}
    required: true              # without odometry there is no camera pose

  - name: ball_detector
    executable: msl_ball_detector
    config: ../ball_detector.yaml
    depends_on: {camera_driver: healthy}
    respawn: {policy: on-failure, max_retries: 5}

  - name: trajectory_estimator
    executable: msl_trajectory_estimator
    config: ../trajectory_estimator.yaml
    depends_on: {ball_detector: healthy, nav_fuser: healthy}
    respawn: {policy: on-failure, max_retries: 5}
    required: true

  - name: recorder
    executable: msl_recorder
    config: ../recorder.yaml
    params: {output: "${RECORDING_DIR}/robot.mcap"}
    stop_timeout_s: 10
