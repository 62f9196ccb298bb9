#!/usr/bin/env bash
# config/deployments/robot.yaml with what a robot gives it, under a namespace: the camera is a video file
# through the camera driver's video source (standing in for V4L2), /robot/joint_states and /robot/imu come
# from a process that is not ours (the CycloneDDS peer, playing the joints0/imu0 of the same recording on the
# camera's clock), the robot is a robot description file. The ball is tracked as msl-eval tracks it on the
# recording: first track within 2 frames, impact points within 5 cm once the fit has 7 measurements (before,
# the 6-parameter fit still moves with the video's JPEG noise), and the peer reads our /ball/tracks.
# usage: robot.sh BIN SOURCE_DIR DOMAIN
source "$(dirname "$0")/../lib.sh"
bin=$1 src=$2 domain=$3
ns=/robot7
work=$(mktemp -d)
trap 'cleanup_pids ${peer_pid:-}; rm -rf "$work"' EXIT
scenario=$(dirname "$0")/data/robot_lob.yaml
"$bin/msl_scene_export" "$scenario" "$work/recording" >/dev/null || fail "scene export"
"$bin/msl_scene_export" "$scenario" --robot-description "$work/robot.yaml" || fail "robot description"
"$bin/msl_test_video_writer" --from-dataset "$work/recording" "$work/camera.avi" || fail "video"
"$bin/msl_cyclone_peer" "$domain" --namespace "$ns" --play-dataset "$work/recording" --tracks 20 --timeout 60 \
  >"$work/peer.out" 2>&1 &
peer_pid=$!
# Two image subscribers before frame 0: the ball detector and the peer (which follows the camera's clock).
rc=0
timeout 120 "$bin/msl-launch" "$src/config/deployments/robot.yaml" --no-color --duration 12s \
  --set domain_id="$domain" --set namespace="$ns" --set ROBOT="$work/robot.yaml" --set CAMERA_SOURCE=video \
  --set CAMERA_VIDEO="$work/camera.avi" --set CAMERA_WAIT_FOR_SUBSCRIBERS=2 --set RECORDING_DIR="$work/rec" \
  --set log_dir="$work/log" >"$work/launch.out" 2>&1 || rc=$?
tail -9 "$work/launch.out"
[ "$rc" -eq 0 ] || fail "msl-launch robot.yaml: exit $rc"
grep -q "all 5 processes ended cleanly" "$work/launch.out" || fail "not every process ended cleanly"
peer_rc=0
wait "$peer_pid" || peer_rc=$?
peer_pid=
cat "$work/peer.out"
[ "$peer_rc" -eq 0 ] || fail "CycloneDDS peer exit $peer_rc"
image0=$(sed -nE 's/.*first image stamp ([0-9]+) ns.*/\1/p' "$work/peer.out")
first=$(awk -F, '!done && !/^#/ { print $1; done = 1 }' "$work/recording/cam0/data.csv")  # no head: SIGPIPE + pipefail
"$bin/msl-eval" "$work/recording" --out "$work/eval" >"$work/eval.out" 2>&1 || fail "msl-eval"
"$bin/msl-export" "$work"/rec/robot-*.mcap --topic "$ns/ball/tracks" --csv "$work/live.csv" >/dev/null ||
  fail "msl-export of the robot recording"
"$(dirname "$0")/compare_tracks.sh" "$work/eval/tracks.csv" "$work/live.csv" $((image0 - first)) \
  "$work/recording/cam0/data.csv" "robot.yaml (video + CycloneDDS robot) vs msl-eval" 2 0.05 7
echo "PASS: robot.yaml"
