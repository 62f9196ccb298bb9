# The sim deployment (config/deployments/sim.yaml) with every component in its own container on one bridge
# network, plus msl_recorder. docker/run_e2e.sh drives it (build, time zero, run, judge, clean up):
#   docker/run_e2e.sh                       # exit 0 PASS, 1 FAIL, 77 no Docker engine
# By hand (TIME_ZERO_NS is the scenario time zero shared by camera_driver and robot_sim; every process must
# be matched before it, hence the margin):
#   export TIME_ZERO_NS=$(date +%s%N) START_MARGIN_S=10 MSL_OUT=$PWD/out; mkdir -p out; chmod 777 out
#   docker compose -f docker/compose.yaml up --build
#
# Transport: node.transport=udp on every service (x-msl-node below), not shared memory, on purpose:
#  - Fast DDS only uses shared memory between participants it considers on the same host, and containers with
#    their own network namespace are different hosts to it (it takes UDP anyway). Shared memory across
#    containers would need `ipc: shareable` on one service and `ipc: "service:<that one>"` on the others (one
#    IPC namespace, so one /dev/shm), and shm_size raised: each participant maps a 16 MiB segment
#    (node.shm_segment_bytes) and Docker's default /dev/shm is 64 MiB, less than 7 participants need. It would
#    also make a container's crash (kill -9 leaves /dev/shm files, see ARCHITECTURE.md) everybody's problem.
#  - UDP is what a real robot network carries, and what tests/container/netns_*.sh measure without an engine:
#    640x480 images 30 fps across namespaces lose nothing with 4 MiB socket buffers (node.udp_buffer_bytes).
#    The kernel caps those buffers at net.core.rmem_max / wmem_max of the host (not settable per container):
#    run_e2e.sh warns when they are below 4 MiB.
# Discovery: Fast DDS multicast (239.255.0.1) works on a single-host bridge network: the Linux bridge
# forwards multicast between its ports, and each container's default route covers 224.0.0.0/4 (a network
# namespace without a default route would need `ip route add 224.0.0.0/4 dev eth0`, as netns_lib.sh does).
# Multicast does not cross hosts on overlay networks (swarm); there, use a discovery server or unicast peers.
# No `network_mode: host`: that would put every container in the host's network namespace, where Fast DDS
# would see one host and try shared memory between containers that do not share /dev/shm.
name: msl-e2e

x-msl-node: &node
  image: ${MSL_IMAGE:-msl-perception:latest}
  pull_policy: never           # a local image: built by the sim_report service below (run_e2e.sh builds first)
  networks: [msl]
  stop_signal: SIGINT          # our nodes shut down cleanly on SIGINT/SIGTERM and print their counters
  stop_grace_period: 10s
  init: true                   # reap and forward signals (PID 1 inside the container)

services:
  # Consumers first: the producers depend on them (service_started), so they are up and matching during the
  # time-zero margin. Readiness is the margin itself: a node is only useful once matched, which no container
  # healthcheck can see cheaply; the margin (START_MARGIN_S) covers container start + discovery.
  sim_report:
    <<: *node
    pull_policy: missing
    build:
      context: ..
      dockerfile: docker/Dockerfile
    command: [msl_sim_report, --set, node.transport=udp, --set, "node.domain_id=${MSL_DOMAIN_ID:-0}"]

  recorder:
    <<: *node
    volumes: ["${MSL_OUT:-./out}:/out"]
    command: [msl_recorder, --config, config/recorder.yaml, --set, node.transport=udp,
              --set, "node.domain_id=${MSL_DOMAIN_ID:-0}", --set, output=/out/rec.mcap]

  trajectory_estimator:
    <<: *node
    command: [msl_trajectory_estimator, --config, config/trajectory_estimator.yaml, --set, node.transport=udp,
              --set, "node.domain_id=${MSL_DOMAIN_ID:-0}"]

  nav_fuser:
    <<: *node
    # The scenario's robot as a robot description first (the fuser reads no scenarios).
    command: [sh, -c, "msl_scene_export config/scenarios/${SCENARIO:-keeper_lob}.yaml --robot-description /tmp/robot.yaml
              && exec msl_nav_fuser --config config/nav_fuser.yaml --set node.transport=udp
              --set node.domain_id=${MSL_DOMAIN_ID:-0} --set robot=/tmp/robot.yaml"]

  ball_detector:
    <<: *node
    command: [msl_ball_detector, --config, config/ball_detector.yaml, --set, node.transport=udp,
              --set, "node.domain_id=${MSL_DOMAIN_ID:-0}"]

  robot_sim:
    <<: *node
    depends_on: &consumers
      sim_report: {condition: service_started}
      recorder: {condition: service_started}
      trajectory_estimator: {condition: service_started}
      nav_fuser: {condition: service_started}
      ball_detector: {condition: service_started}
    command: [msl_robot_sim, --config, config/robot_sim.yaml, --set, node.transport=udp,
              --set, "node.domain_id=${MSL_DOMAIN_ID:-0}",
              --set, "scenario_path=config/scenarios/${SCENARIO:-keeper_lob}.yaml",
              --set, "time_zero_ns=${TIME_ZERO_NS:?set TIME_ZERO_NS (date +%s%N)}",
              --set, "time_zero_delay_s=${START_MARGIN_S:-10}"]

  # Required: its end (end of the scenario, exit 0) is the end of the run; run_e2e.sh waits for it.
  camera_driver:
    <<: *node
    depends_on: *consumers
    command: [msl_camera_driver, --config, config/camera_driver.yaml, --set, node.transport=udp,
              --set, "node.domain_id=${MSL_DOMAIN_ID:-0}", --set, source=synthetic,
              --set, "synthetic.scenario=config/scenarios/${SCENARIO:-keeper_lob}.yaml", --set, exit_at_end=true,
              --set, "time_zero_ns=${TIME_ZERO_NS:?set TIME_ZERO_NS (date +%s%N)}",
              --set, "time_zero_delay_s=${START_MARGIN_S:-10}"]

networks:
  msl:
    driver: bridge
