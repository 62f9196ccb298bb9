# Two robots and the team estimator on one machine, no hardware: the keeper (keeper_lob) and a robot at the
# side of the field (keeper_lob_side: the same ball and kick, seen from 7.9 m away across the flight) each run
# their own pipeline under their namespace (/robot1, /robot2), and msl_team_estimator fuses their
# /ball/observations into /team/ball/tracks. Three reports at the end: each robot alone, and the team.
#   msl-launch config/deployments/team.yaml
#   msl-launch config/deployments/team.yaml --set domain_id=12 --set CLOCK_OFFSETS_S='[0.0, 0.002]'
# Schema: example.yaml. Each component reads config/<component>.yaml; params here are only what differs.
# The run ends when the keeper's camera reaches the end of its scenario.
name: team
namespace: ""
domain_id: ${ROS_DOMAIN_ID:-0}
variables:
  SCENARIO1: keeper_lob         # config/scenarios/<SCENARIO1>.yaml, robot /robot1
  SCENARIO2: keeper_lob_side    # robot /robot2: must extend SCENARIO1 (the same ball and kicks)
  # Scenario time zero, shared by every renderer and robot_sim: the launch time plus a margin in which every
  # process starts and matches (13 processes on this machine).
  START_MARGIN_S: "8"
  RECORDING: /tmp/msl/recordings/team-${LAUNCH_TIME_NS}.mcap
  ROBOT1_FILE: /tmp/msl/team-${LAUNCH_TIME_NS}-robot1.yaml
  ROBOT2_FILE: /tmp/msl/team-${LAUNCH_TIME_NS}-robot2.yaml
  CLOCK_OFFSETS_S: "[]"         # per robot, its clock minus the team clock [s] (team_estimator.yaml)
  # Each robot's self-localisation sigma, put on its /ball/observations (trajectory_estimator.yaml): the
  # simulated robots know where they start, so 0; a real team's robots 0.05 m and 0.005 rad.
  LOCALISATION_SIGMA_M: "0.0"
  LOCALISATION_SIGMA_RAD: "0.0"

processes:
  - name: robot1_description
    executable: msl_scene_export
    args: ["${DEPLOYMENT_DIR}/../scenarios/${SCENARIO1}.yaml", --robot-description, "${ROBOT1_FILE}"]
    node_options: false
  - name: robot2_description
    executable: msl_scene_export
    args: ["${DEPLOYMENT_DIR}/../scenarios/${SCENARIO2}.yaml", --robot-description, "${ROBOT2_FILE}"]
    node_options: false

  # Robot 1: the keeper.
  - name: robot1_sim
    executable: msl_robot_sim
    config: ../robot_sim.yaml
    params:
      node.namespace: /robot1
      scenario_path: "${DEPLOYMENT_DIR}/../scenarios/${SCENARIO1}.yaml"
      time_zero_ns: ${LAUNCH_TIME_NS}
      time_zero_delay_s: ${START_MARGIN_S}
    required: true
  - name: robot1_camera
    executable: msl_camera_driver
    config: ../camera_driver.yaml
    params:
      node.namespace: /robot1
      source: synthetic
      synthetic.scenario: "${DEPLOYMENT_DIR}/../scenarios/${SCENARIO1}.yaml"
      time_zero_ns: ${LAUNCH_TIME_NS}
      time_zero_delay_s: ${START_MARGIN_S}
      exit_at_end: true
    required: true
  - name: robot1_nav_fuser
    executable: msl_nav_fuser
    config: ../nav_fuser.yaml
    params: {node.namespace: /robot1, robot: "${ROBOT1_FILE}"}
    depends_on: {robot1_description: completed}
  - name: robot1_detector
    executable: msl_ball_detector
    config: ../ball_detector.yaml
    params: {node.namespace: /robot1}
  - name: robot1_estimator
    executable: msl_trajectory_estimator
    config: ../trajectory_estimator.yaml
    params:
      node.namespace: /robot1
      observations.localisation_position_sigma_m: ${LOCALISATION_SIGMA_M}
      observations.localisation_heading_sigma_rad: ${LOCALISATION_SIGMA_RAD}

  # Robot 2: at the side of the field.
  - name: robot2_sim
    executable: msl_robot_sim
    config: ../robot_sim.yaml
    params:
      node.namespace: /robot2
      scenario_path: "${DEPLOYMENT_DIR}/../scenarios/${SCENARIO2}.yaml"
      time_zero_ns: ${LAUNCH_TIME_NS}
      time_zero_delay_s: ${START_MARGIN_S}
  - name: robot2_camera
    executable: msl_camera_driver
    config: ../camera_driver.yaml
    params:
      node.namespace: /robot2
      source: synthetic
      synthetic.scenario: "${DEPLOYMENT_DIR}/../scenarios/${SCENARIO2}.yaml"
      time_zero_ns: ${LAUNCH_TIME_NS}
      time_zero_delay_s: ${START_MARGIN_S}
      exit_at_end: true
  - name: robot2_nav_fuser
    executable: msl_nav_fuser
    config: ../nav_fuser.yaml
    params: {node.namespace: /robot2, robot: "${ROBOT2_FILE}"}
    depends_on: {robot2_description: completed}
  - name: robot2_detector
    executable: msl_ball_detector
    config: ../ball_detector.yaml
    params: {node.namespace: /robot2}
  - name: robot2_estimator
    executable: msl_trajectory_estimator
    config: ../trajectory_estimator.yaml
    params:
      node.namespace: /robot2
      observations.localisation_position_sigma_m: ${LOCALISATION_SIGMA_M}
      observations.localisation_heading_sigma_rad: ${LOCALISATION_SIGMA_RAD}

  # The team: fuses both robots' observations (namespace "": it names the robots' topics itself).
  - name: team_estimator
    executable: msl_team_estimator
    config: ../team_estimator.yaml
    params:
      robots: [/robot1, /robot2]
      clock_offsets_s: ${CLOCK_OFFSETS_S}

  # Every topic of both robots and the team, camera images left out.
  - name: recorder
    executable: msl_recorder
    config: ../recorder.yaml
    params:
      output: "${RECORDING}"
      exclude: [/robot1/camera/image_raw, /robot2/camera/image_raw]
    stop_timeout_s: 10

  # Each robot alone, then the team, against the ball's ground truth.
  - name: robot1_report
    executable: msl_sim_report
    params:
      node.namespace: /robot1
      scenario_path: "${DEPLOYMENT_DIR}/../scenarios/${SCENARIO1}.yaml"
      time_zero_ns: ${LAUNCH_TIME_NS}
      time_zero_delay_s: ${START_MARGIN_S}
    stop_timeout_s: 3
  - name: robot2_report
    executable: msl_sim_report
    params:
      node.namespace: /robot2
      scenario_path: "${DEPLOYMENT_DIR}/../scenarios/${SCENARIO2}.yaml"
      time_zero_ns: ${LAUNCH_TIME_NS}
      time_zero_delay_s: ${START_MARGIN_S}
    stop_timeout_s: 3
  - name: team_report
    executable: msl_sim_report
    params:
      tracks_topic: /team/ball/tracks
      truth_topic: /robot1/sim/ball_truth
      frame_period_s: 0.0333333333  # errors N camera frames after the kick, as in the robots' reports
    stop_timeout_s: 3
