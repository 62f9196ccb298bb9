# The default deployment: the whole system on one machine, no hardware. The synthetic renderer stands in for
# the camera, robot_sim for the robot (wheels, IMU, and the ball's ground truth on /sim/ball_truth).
#   msl-launch                      (= msl-launch sim)
#   msl-launch sim --set SCENARIO=keeper_lob --set domain_id=12
# Schema: example.yaml. Each component reads config/<component>.yaml; params here are only what differs.
name: sim
namespace: ${NAMESPACE:-}
domain_id: ${ROS_DOMAIN_ID:-0}
variables:
  SCENARIO: moving_lob          # config/scenarios/<SCENARIO>.yaml
  RECORDING: /tmp/msl/recordings/sim.mcap

processes:
  # The scene both the renderer and robot_sim follow; started first so their clocks agree.
  - name: robot_sim
    executable: msl_robot_sim
    config: ../robot_sim.yaml
    params: {scenario: "${DEPLOYMENT_DIR}/../scenarios/${SCENARIO}.yaml"}
    respawn: {policy: on-failure, max_retries: 3}
    required: true

  - name: camera_driver
    executable: msl_camera_driver
    config: ../camera_driver.yaml
    params:
      source: synthetic
      scenario: "${DEPLOYMENT_DIR}/../scenarios/${SCENARIO}.yaml"
    depends_on: [{name: robot_sim, condition: healthy}]
    respawn: {policy: on-failure, max_retries: 3}

  - name: nav_fuser
    executable: msl_nav_fuser
    config: ../nav_fuser.yaml
    depends_on: [{name: robot_sim, condition: healthy}]
    respawn: {policy: on-failure, max_retries: 3}

  - name: ball_detector
    executable: msl_ball_detector
    config: ../ball_detector.yaml
    depends_on: [{name: camera_driver, condition: healthy}]
    respawn: {policy: on-failure, max_retries: 3}

  - name: trajectory_estimator
    executable: msl_trajectory_estimator
    config: ../trajectory_estimator.yaml
    depends_on:
      - {name: ball_detector, condition: healthy}
      - {name: nav_fuser, condition: healthy}
    respawn: {policy: on-failure, max_retries: 3}

  # Records every topic to MCAP. It depends on nobody, so it starts at once and catches the first messages.
  - name: recorder
    executable: msl_recorder
    config: ../recorder.yaml
    params: {output: "${RECORDING}"}
    stop_timeout_s: 10          # finishing the MCAP file (index, summary) can take a moment
