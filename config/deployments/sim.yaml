# The default deployment: the whole system on one machine, no hardware. The synthetic renderer stands in for
# the camera, robot_sim for the robot (wheels, IMU, and the ball's ground truth on /sim/ball_truth); sim_report
# prints, at the end, each kick's track against the true landing point.
#   msl-launch config/deployments/sim.yaml
#   msl-launch config/deployments/sim.yaml --set SCENARIO=keeper_lob --set domain_id=12
# Schema: example.yaml. Each component reads config/<component>.yaml; params here are only what differs.
# The run ends when the camera reaches the end of the scenario (it is required).
name: sim
namespace: ${NAMESPACE:-}
domain_id: ${ROS_DOMAIN_ID:-0}
variables:
  SCENARIO: moving_lob          # config/scenarios/<SCENARIO>.yaml
  # Scenario time zero, shared by the renderer and robot_sim: the launch time plus a margin in which every
  # process starts and matches, so the first kick is seen by a running pipeline.
  START_MARGIN_S: "5"
  # One file per run; camera images are left out to keep a run at a few MB (RECORD_EXCLUDE below).
  RECORDING: /tmp/msl/recordings/sim-${LAUNCH_TIME_NS}.mcap
  # Camera images are recorded only when asked: --set RECORD_EXCLUDE= (empty) keeps them, for replay.yaml.
  RECORD_EXCLUDE: /camera/image_raw
  ROBOT_FILE: /tmp/msl/sim-${LAUNCH_TIME_NS}-robot.yaml
  # DDS Security (SROS2 keystore): msl-keystore enclaves KEYSTORE sim.yaml, then --set SECURITY=true.
  SECURITY: "false"
  KEYSTORE: /tmp/msl/keystore
  SECURITY_STRATEGY: Enforce
  # Injected faults (a YAML list of "KIND START_S DURATION_S [VALUE]", seconds of scenario time): the robot's
  # imu_stall | joint_time_jump, the camera's duplicate | reorder | burst | rate (ctest -R sensor_faults), e.g.
  #   --set CAMERA_FAULTS='[burst 5.5 0.3 120]' --set ROBOT_FAULTS='[imu_stall 9.6 0.5]'
  ROBOT_FAULTS: "[]"
  CAMERA_FAULTS: "[]"
security:
  enable: ${SECURITY}
  keystore: ${KEYSTORE}
  strategy: ${SECURITY_STRATEGY}

processes:
  # The simulated robot as a robot description (config/robots form): the production nodes read no scenarios.
  - name: robot_description
    executable: msl_scene_export
    args: ["${DEPLOYMENT_DIR}/../scenarios/${SCENARIO}.yaml", --robot-description, "${ROBOT_FILE}"]
    node_options: false

  - name: robot_sim
    executable: msl_robot_sim
    config: ../robot_sim.yaml
    params:
      scenario_path: "${DEPLOYMENT_DIR}/../scenarios/${SCENARIO}.yaml"
      time_zero_ns: ${LAUNCH_TIME_NS}
      time_zero_delay_s: ${START_MARGIN_S}
      faults: ${ROBOT_FAULTS}
    required: true

  - name: camera_driver
    executable: msl_camera_driver
    config: ../camera_driver.yaml
    params:
      source: synthetic
      synthetic.scenario: "${DEPLOYMENT_DIR}/../scenarios/${SCENARIO}.yaml"
      time_zero_ns: ${LAUNCH_TIME_NS}
      time_zero_delay_s: ${START_MARGIN_S}
      exit_at_end: true
      faults: ${CAMERA_FAULTS}
    required: true
    # A respawned camera joins the scenario where it is (it skips the frames it missed).
    respawn: {policy: on-failure, max_retries: 3}

  - name: nav_fuser
    executable: msl_nav_fuser
    config: ../nav_fuser.yaml
    params: {robot: "${ROBOT_FILE}"}
    depends_on: {robot_description: completed}
    respawn: {policy: on-failure, max_retries: 3}

  - name: ball_detector
    executable: msl_ball_detector
    config: ../ball_detector.yaml
    respawn: {policy: on-failure, max_retries: 3}

  - name: trajectory_estimator
    executable: msl_trajectory_estimator
    config: ../trajectory_estimator.yaml
    # No depends_on: nav_fuser reports healthy only once robot data flows, which is at scenario time zero;
    # the estimator must be matched before then.
    respawn: {policy: on-failure, max_retries: 3}

  # Records every other topic to MCAP (ros2 bag compatible). Depends on nobody, so it catches the first messages.
  - name: recorder
    executable: msl_recorder
    config: ../recorder.yaml
    params:
      output: "${RECORDING}"
      exclude: ["${RECORD_EXCLUDE}"]
    stop_timeout_s: 10          # closing the file writes its index and summary
    respawn: {policy: on-failure, max_retries: 3}   # a respawned recorder writes the next file (<name>_1.mcap)

  # Judges /ball/tracks against /sim/ball_truth and prints the table when the run stops.
  - name: sim_report
    executable: msl_sim_report
    params:
      scenario_path: "${DEPLOYMENT_DIR}/../scenarios/${SCENARIO}.yaml"
      time_zero_ns: ${LAUNCH_TIME_NS}
      time_zero_delay_s: ${START_MARGIN_S}
    stop_timeout_s: 3
