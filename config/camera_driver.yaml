# msl_camera_driver parameters (`msl_camera_driver --help` lists every key with its documentation).
source: synthetic            # v4l2 | video | dataset | synthetic
v4l2: {device: /dev/video0, width: 640, height: 480, fps: 30.0, exposure_s: 0.0}
video: {path: "", timestamps: ""}   # timestamps: ns per line (or "stamp,name"), one per frame
dataset: {path: "", pace: recorded, rebase: true}   # rebase: stamps onto time_zero_ns, as robot_sim's
synthetic:                   # frames go out at stamp + delivery_delay_s (a camera's exposure end + readout)
  scenario: config/scenarios/keeper_lob.yaml
  prerender_max_mb: 512.0    # whole scenario rendered at start when it fits (no renderer CPU while streaming)
  render_threads: 2          # live rendering otherwise, one frame ahead of its delivery
  delivery_delay_s: 0.005
time_zero_ns: 0              # launcher passes one value to camera_driver and robot_sim; 0 = now at start
calibration_file: ""         # OpenCV calibration YAML; empty = the source's own
robot: ""                    # robot description or dataset folder: its camera when there is no other calibration
frame_id: camera               # image and camera_info frame: the optical frame `camera` of /tf
retry: {initial_s: 0.5, max_s: 8.0}
exit_at_end: true            # stop when a finite source ends (exit 0) or fails: truncated/corrupt file (exit 1)
wait_for_subscribers: 0      # matched /camera/image_raw subscribers to wait for before the first frame
wait_timeout_s: 30.0
faults: []                   # injected delivery faults (tests): "KIND START_S DURATION_S [VALUE]" on frame stamps
                             # after time zero: duplicate | reorder (VALUE s late) | burst (VALUE fps) | rate (VALUE fps)
