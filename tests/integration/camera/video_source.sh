#!/usr/bin/env bash
# msl_camera_driver with the video source as a real process. A 30-frame MJPG/AVI written by OpenCV from rendered
# moving_lob frames plus an irregular timestamps file: every frame arrives on /camera/image_raw over DDS with the
# file's stamp, 640x480 bgr8, step 1920, and the bytes OpenCV decodes from the file; /camera/camera_info comes
# from the calibration file and msl_ball_detector, running alongside, fits with that camera model. Then the
# errors: a corrupt file and a timestamps file with fewer lines are startup errors (exit 2, the configuration
# error msl-launch does not respawn, and a clear message);
# a truncated file plays what it has, then fails with an error line, an error on /diagnostics and exit 1.
# Without a calibration there is no camera_info and the detector counts every frame as uncalibrated.
# (The v4l2 source needs a device; there is none here, so it is not tested.)
# usage: video_source.sh BIN DOMAIN CONFIG_DIR
source "$(dirname "$0")/../lib.sh"
bin=$1 domain=$2 config=$3
work=$(mktemp -d)
trap 'cleanup_pids ${lis_pid:-} ${det_pid:-}; rm -rf "$work"' EXIT
n=30
common=(--set node.domain_id="$domain")

"$bin/msl_test_video_writer" "$config/scenarios/moving_lob.yaml" "$work" "$n" || fail "could not write the video"
[ "$(grep -vc '^#' "$work/stamps.txt")" -eq "$n" ] || fail "stamps file"
# drive VIDEO [--set ...]: the driver on a video file with the calibration file.
drive() {
  local video=$1
  shift
  "$bin/msl_camera_driver" --config "$config/camera_driver.yaml" "${common[@]}" --set source=video \
    --set video.path="$video" --set calibration_file="$work/calibration.yaml" "$@"
}

# 1. The whole video, with a listener and the ball detector subscribed before the first frame.
"$bin/msl_test_image_listener" "${common[@]}" --set expect=$n --set timeout_s=40 --set idle_timeout_s=3 \
  >"$work/lis.out" 2>"$work/lis.err" &
lis_pid=$!
"$bin/msl_ball_detector" --config "$config/ball_detector.yaml" "${common[@]}" >"$work/det.out" 2>"$work/det.err" &
det_pid=$!
wait_for_line "$work/lis.err" "running" 10 || fail "listener did not start: $(cat "$work/lis.err")"
wait_for_line "$work/det.err" "running" 10 || fail "ball_detector did not start: $(cat "$work/det.err")"
rc=0
drive "$work/clip.avi" --set video.timestamps="$work/stamps.txt" --set wait_for_subscribers=2 --set wait_timeout_s=20 \
  >"$work/drv.out" 2>"$work/drv.err" || rc=$?
cat "$work/drv.out"
[ "$rc" -eq 0 ] || fail "driver exit $rc: $(cat "$work/drv.err")"
grep -q "published $n frames, dropped 0, read errors 0" "$work/drv.out" || fail "driver summary: $(cat "$work/drv.out")"
wait "$lis_pid" || fail "listener exit $?"
lis_pid=
sleep 0.5
kill -INT "$det_pid"
wait "$det_pid" || fail "ball_detector exit $? after SIGINT: $(tail -5 "$work/det.err")"
det_pid=
tail -1 "$work/lis.out"
cat "$work/det.out"

got=$(grep -c '^image ' "$work/lis.out" || true)
[ "$got" -eq "$n" ] || fail "received $got of $n frames"
# Stamps in order and equal to the file, and the decoded bytes of the same frame.
awk '$1 == "image" {print $2, $9}' "$work/lis.out" >"$work/got.txt"
diff "$work/expected.txt" "$work/got.txt" >"$work/diff.txt" || fail "stamps or frame bytes differ: $(head "$work/diff.txt")"
bad=$(awk '$1 == "image" && !($3 == 640 && $4 == 480 && $5 == "bgr8" && $6 == 1920 && $7 == 921600 && $8 == "camera")' "$work/lis.out" | head -3)
[ -z "$bad" ] || fail "image fields: $bad"
grep -qE '^camera_info 640 480 plumb_bob fx 554\.000 fy 554\.000 cx 320\.000 cy 240\.000 k1 -0\.0500' "$work/lis.out" ||
  fail "camera_info: $(grep camera_info "$work/lis.out")"
echo "ok: $got frames, stamps = timestamps file, 640x480 bgr8, bytes as decoded, camera_info from the calibration"
# The detector got the camera model and used the cone fit.
summary=$(grep '^ball_detector: processed' "$work/det.out") || fail "no detector summary"
read -r processed uncal fits fallbacks infos <<<"$(echo "$summary" |
  sed -E 's/.*processed ([0-9]+) frames \(([0-9]+) uncalibrated\).*cone fits ([0-9]+), cone fit fallbacks ([0-9]+), camera_info received ([0-9]+).*/\1 \2 \3 \4 \5/')"
[ "$infos" -ge 1 ] || fail "ball_detector saw no camera_info"
[ "$processed" -ge $((n - 1)) ] || fail "ball_detector processed $processed of $n frames"
[ "$fits" -ge 10 ] || fail "ball_detector made $fits cone fits"
[ "$uncal" -le 2 ] || fail "ball_detector: $uncal frames without the camera model"
echo "ok: ball_detector processed $processed frames, $uncal uncalibrated, $fits cone fits, $fallbacks fallbacks"

# 2. A corrupt file: startup error.
head -c 20000 /dev/urandom >"$work/corrupt.avi"
rc=0
drive "$work/corrupt.avi" >"$work/c.out" 2>"$work/c.err" || rc=$?
[ "$rc" -eq 2 ] || fail "corrupt video: exit $rc"
grep -q "camera_driver: startup error: video: OpenCV (FFmpeg) cannot open $work/corrupt.avi (corrupt or unsupported format)" "$work/c.err" ||
  fail "corrupt video message: $(grep -v '^\[' "$work/c.err" | tail -3)"
echo "ok: corrupt video -> $(grep 'startup error' "$work/c.err")"

# 3. Fewer timestamps than frames: startup error naming both counts.
grep -v '^#' "$work/stamps.txt" | head -n $((n - 4)) >"$work/short.txt"
rc=0
drive "$work/clip.avi" --set video.timestamps="$work/short.txt" >"$work/s.out" 2>"$work/s.err" || rc=$?
[ "$rc" -eq 2 ] || fail "short timestamps: exit $rc"
grep -q "startup error: video: timestamps file $work/short.txt has $((n - 4)) timestamps but $work/clip.avi has $n frames" "$work/s.err" ||
  fail "short timestamps message: $(tail -3 "$work/s.err")"
echo "ok: short timestamps -> $(grep 'startup error' "$work/s.err")"

# 4. A truncated file: the frames it still has, then an error line, an error on /diagnostics and exit 1.
size=$(stat -c %s "$work/clip.avi")
head -c $((size / 2)) "$work/clip.avi" >"$work/cut.avi"
"$bin/msl_test_image_listener" "${common[@]}" --set timeout_s=30 --set idle_timeout_s=3 \
  >"$work/lis2.out" 2>"$work/lis2.err" &
lis_pid=$!
wait_for_line "$work/lis2.err" "running" 10 || fail "listener did not start"
rc=0
drive "$work/cut.avi" --set video.timestamps="$work/stamps.txt" --set wait_for_subscribers=1 \
  --set wait_timeout_s=20 >"$work/t.out" 2>"$work/t.err" || rc=$?
wait "$lis_pid" || true
lis_pid=
cat "$work/t.out"
[ "$rc" -eq 1 ] || fail "truncated video: exit $rc"
line=$(grep -E "ERROR.*video: $work/cut.avi ended after [0-9]+ frames but $work/stamps.txt lists $n timestamps \(truncated or corrupt video\)" "$work/t.err") ||
  fail "truncated video log: $(grep -v '^\[mjpeg' "$work/t.err" | tail -3)"
played=$(echo "$line" | sed -E 's/.*ended after ([0-9]+) frames.*/\1/')
{ [ "$played" -gt 0 ] && [ "$played" -lt "$n" ]; } || fail "truncated video played $played frames"
grep -q "published $played frames, dropped 0, read errors 1" "$work/t.out" || fail "truncated summary"
got=$(grep -c '^image ' "$work/lis2.out" || true)
[ "$got" -eq "$played" ] || fail "listener received $got of the $played frames before the cut"
grep -qE "^diagnostics .*camera_driver level 2 video: .*ended after $played frames" "$work/lis2.out" ||
  fail "no error on /diagnostics: $(grep '^diagnostics' "$work/lis2.out")"
echo "ok: truncated video -> $played frames, then: ${line#*] }"
# 5. No calibration, so no camera_info: the detector runs uncalibrated and counts every frame as such.
"$bin/msl_ball_detector" --config "$config/ball_detector.yaml" "${common[@]}" >"$work/det2.out" 2>"$work/det2.err" &
det_pid=$!
wait_for_line "$work/det2.err" "running" 10 || fail "ball_detector did not start"
drive "$work/clip.avi" --set 'calibration_file=""' --set wait_for_subscribers=1 --set wait_timeout_s=20 \
  >"$work/u.out" 2>"$work/u.err" || fail "driver without calibration: $(tail -3 "$work/u.err")"
grep -q "no calibration: /camera/camera_info not published" "$work/u.err" || fail "driver published camera_info"
sleep 0.5
kill -INT "$det_pid"
wait "$det_pid" || fail "ball_detector exit $? after SIGINT"
det_pid=
summary=$(grep '^ball_detector: processed' "$work/det2.out") || fail "no detector summary"
echo "$summary" | grep -qE "processed ([0-9]+) frames \(\1 uncalibrated\).*cone fits 0, .*camera_info received 0" ||
  fail "uncalibrated run: $summary"
echo "ok: without camera_info -> $summary"
echo "PASS: camera_driver video source"
