# Replays a recording (MCAP) into DDS and runs the pipeline on it again, e.g. to compare estimator versions.
# The player publishes the recorded camera and robot topics; the detector, fuser and estimator recompute the rest.
#   msl-launch replay --set RECORDING=/tmp/msl/recordings/sim.mcap
# Schema: example.yaml.
name: replay
namespace: ${NAMESPACE:-}
domain_id: ${ROS_DOMAIN_ID:-0}
variables:
  RECORDING: /tmp/msl/recordings/sim.mcap
  RATE: "1.0"

processes:
  - name: nav_fuser
    executable: msl_nav_fuser
    config: ../nav_fuser.yaml

  - name: ball_detector
    executable: msl_ball_detector
    config: ../ball_detector.yaml

  - name: trajectory_estimator
    executable: msl_trajectory_estimator
    config: ../trajectory_estimator.yaml
    depends_on: {ball_detector: healthy, nav_fuser: healthy}

  # Starts once the whole pipeline listens, so no message of the recording is lost; its end ends the run.
  - name: player
    executable: msl_player
    params:
      input: "${RECORDING}"
      rate: "${RATE}"
      topics: [/camera/image_raw, /camera/camera_info, /robot/joint_states, /robot/imu, /sim/ball_truth]
    depends_on: {trajectory_estimator: healthy}
    required: true
