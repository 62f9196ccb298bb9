# On the robot: the aerial-ball camera through V4L2; /robot/joint_states and /robot/imu come from the robot's
# own hardware driver (not started here), so there is no robot_sim and no ground truth. ROBOT is this robot's
# description (config/robots/*.yaml: wheels, IMU, camera intrinsics and mount); the camera's calibration comes
# from it unless camera_driver.yaml names a calibration file.
#   msl-launch robot --set CAMERA_DEVICE=/dev/video2 --set namespace=/robot1 --set ROBOT=/etc/msl/robot1.yaml
# A video file stands in for the camera (tests, bench runs): --set CAMERA_SOURCE=video --set CAMERA_VIDEO=clip.avi
# Schema: example.yaml.
name: robot
namespace: ${NAMESPACE:-/robot1}
domain_id: ${ROS_DOMAIN_ID:-0}
variables:
  CAMERA_SOURCE: v4l2           # v4l2 | video
  CAMERA_DEVICE: /dev/video0
  CAMERA_VIDEO: ""
  CAMERA_WAIT_FOR_SUBSCRIBERS: "0"  # a video from its first frame: e.g. 1 = the ball detector
  ROBOT: ${DEPLOYMENT_DIR}/../robots/default.yaml
  RECORDING_DIR: /var/log/msl

processes:
  - name: camera_driver
    executable: msl_camera_driver
    config: ../camera_driver.yaml
    params:
      source: "${CAMERA_SOURCE}"
      v4l2.device: "${CAMERA_DEVICE}"
      video.path: "${CAMERA_VIDEO}"
      robot: "${ROBOT}"
      exit_at_end: false        # a video that ends is a camera that went quiet: stay up
      wait_for_subscribers: ${CAMERA_WAIT_FOR_SUBSCRIBERS}  # image subscribers to wait for before frame 0
    respawn: {policy: always, max_retries: 10, delay_s: 1, max_delay_s: 10}  # a USB camera can drop out
    stop_timeout_s: 3

  # Joints and IMU from the hardware topics (/robot/joint_states, /robot/imu under the namespace).
  - name: nav_fuser
    executable: msl_nav_fuser
    config: ../nav_fuser.yaml
    params: {robot: "${ROBOT}"}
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
    params:
      output: "${RECORDING_DIR}/robot-${LAUNCH_TIME_NS}.mcap"
      exclude: [/camera/image_raw]
    stop_timeout_s: 10
