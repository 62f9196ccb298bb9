# Runs today with what is built: a stand-in camera (msl_probe_pub: 640x480 bgr8 frames at 30 fps on
# /camera/image_raw) and a frame counter (msl_probe_sub). The camera starts only once the counter's /diagnostics
# heartbeat says OK, so no frame is published before anyone listens.
#   msl-launch demo --duration 10s
#   msl-launch demo --set domain_id=42 --set namespace=/robot2
# Schema: example.yaml.
name: demo
namespace: /demo
# domain_id is not given: ROS_DOMAIN_ID, else 0 (or --set domain_id=N).

processes:
  - name: counter
    executable: msl_probe_sub
    params:
      timeout_s: 86400       # run until stopped
      idle_timeout_s: 600    # a camera respawn must not end the count
    health:
      node: probe_sub        # its node name in /diagnostics
      timeout_s: 20
    respawn: {policy: on-failure, max_retries: 3}
    required: true           # no counter, no demo
    stop_timeout_s: 3
    kill_timeout_s: 2

  - name: camera
    executable: msl_probe_pub
    params:
      rate_hz: 30
      duration_s: 0          # until stopped
    depends_on:
      - {name: counter, condition: healthy}
    respawn: on-failure
    stop_timeout_s: 3
    kill_timeout_s: 2
