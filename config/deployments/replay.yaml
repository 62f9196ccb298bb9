# Replays a recording (MCAP) into DDS and runs the pipeline on it again, e.g. to compare estimator versions:
# the player publishes the recorded camera and robot topics; the detector, fuser and estimator recompute the
# rest; the recorder keeps what they publish (REPLAY_RECORDING). The recording needs the camera images, so
# record sim.yaml with them, and give the robot that was recorded (sim.yaml writes its ROBOT_FILE):
#   msl-launch sim --set RECORD_EXCLUDE= --set RECORDING=/tmp/run.mcap --set ROBOT_FILE=/tmp/run-robot.yaml
#   msl-launch replay --set RECORDING=/tmp/run.mcap --set ROBOT=/tmp/run-robot.yaml
# Schema: example.yaml.
name: replay
namespace: ${NAMESPACE:-}
domain_id: ${ROS_DOMAIN_ID:-0}
variables:
  RECORDING: /tmp/msl/recordings/sim.mcap
  ROBOT: ${DEPLOYMENT_DIR}/../robots/default.yaml
  REPLAY_RECORDING: /tmp/msl/recordings/replay-${LAUNCH_TIME_NS}.mcap
  RATE: "1.0"

processes:
  - name: nav_fuser
    executable: msl_nav_fuser
    config: ../nav_fuser.yaml
    params: {robot: "${ROBOT}"}

  - name: ball_detector
    executable: msl_ball_detector
    config: ../ball_detector.yaml

  - name: trajectory_estimator
    executable: msl_trajectory_estimator
    config: ../trajectory_estimator.yaml
    depends_on: {ball_detector: healthy, nav_fuser: healthy}

  - name: recorder
    executable: msl_recorder
    config: ../recorder.yaml
    params:
      output: "${REPLAY_RECORDING}"
      exclude: [/camera/image_raw]
    stop_timeout_s: 10

  # Starts once the whole pipeline listens (and waits until every played topic has a reader), so no message
  # of the recording is lost; its end ends the run.
  - name: player
    executable: msl_player
    config: ../player.yaml
    params:
      input: "${RECORDING}"
      rate: "${RATE}"
      topics: [/camera/image_raw, /camera/camera_info, /robot/joint_states, /robot/imu]
      wait_for_subscribers: 1
    depends_on: {trajectory_estimator: healthy, recorder: started}
    required: true
