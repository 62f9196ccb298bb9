#!/usr/bin/env bash
# Sensor faults in the sim deployment (data/fault_series.yaml: a lob across the view every 4.5 s, in the image
# from kick to landing), one per flight, 0.3 s after its kick, injected by robot_sim and the camera driver
# (`faults`):
#   flight 1  the IMU stalls for 0.5 s              flight 4  frames out of order for 0.5 s
#   flight 2  wheel (joint) stamps 2 s ahead, 0.1 s  flight 5  0.3 s of frames held, then a burst at 120 fps
#   flight 3  every frame twice for 0.5 s           flight 6  a drop to 10 fps for 0.5 s
# Asserts: no /ball/tracks message is stamped inside the IMU stall (the estimator publishes no track from a
# pose it does not have) and it counts the frames without a pose; after each fault ends the ball's track is
# updated within 5 frames (a measurement of an ml/ekf track); each flight is tracked to the end with the e2e
# limit (last frame <= 0.05 m) and no false track; every injected fault is counted where it happens, and the
# frames the camera withheld are counted as missed by the detector. Prints the frames to recovery per fault.
# usage: sensor_faults.sh BIN SOURCE_DIR DOMAIN_ID
source "$(dirname "$0")/../lib.sh"
BIN=$1 SRC=$2 DOMAIN=$3
TMP=$(mktemp -d)
trap 'cleanup_pids ${launch_pid:-}; [ -n "${KEEP:-}" ] || rm -rf "$TMP"' EXIT
sim=$SRC/config/deployments/sim.yaml
scenario_var=../../tests/integration/faults/data/fault_series
margin_s=8 flights=6
# kind start_s duration_s [value], one per flight (kicks at 0.3 + 4.5 k s)
faults=("imu_stall 0.6 0.5" "joint_time_jump 5.1 0.1 2.0" "duplicate 9.6 0.5" "reorder 14.1 0.5"
        "burst 18.6 0.3 120" "rate 23.1 0.5 10")
robot_faults="[${faults[0]}, ${faults[1]}]"
camera_faults="[${faults[2]}, ${faults[3]}, ${faults[4]}, ${faults[5]}]"

rec=$TMP/run.mcap log=$TMP/run.log
timeout 120 "$BIN/msl-launch" "$sim" --set SCENARIO=$scenario_var --set domain_id="$DOMAIN" \
  --set START_MARGIN_S=$margin_s --set RECORDING="$rec" --set ROBOT_FAULTS="$robot_faults" \
  --set CAMERA_FAULTS="$camera_faults" --no-color >"$log" 2>&1 &
launch_pid=$!
wait "$launch_pid" || { tail -40 "$log"; fail "the deployment with faults failed"; }
launch_pid=

# What each fault did where it happened.
grep -E "robot_sim: faults|camera_driver: faults|ball_detector: processed|trajectory_estimator\].*frames .* processed" "$log" |
  sed -E 's/^\[[a-z_]+\] +//'
read -r imu_withheld joints_shifted <<<"$(sed -nE 's/.*robot_sim: faults: ([0-9]+) imu samples withheld, ([0-9]+) joint stamps shifted.*/\1 \2/p' "$log")"
read -r duplicated reordered burst withheld <<<"$(sed -nE 's/.*camera_driver: faults: ([0-9]+) frames duplicated, ([0-9]+) reordered, ([0-9]+) held for a burst, ([0-9]+) withheld.*/\1 \2 \3 \4/p' "$log")"
# 0.5 s of a 200 Hz IMU, 0.1 s of 100 Hz joints, 15 frames x 2 (duplicate), every second of 15 (reorder),
# 9 frames (burst), 10 of 15 (rate).
((${imu_withheld:-0} >= 99 && ${joints_shifted:-0} >= 9)) || fail "robot_sim did not inject its faults: $(grep 'robot_sim' "$log" | tail -3)"
((${duplicated:-0} >= 14 && ${reordered:-0} >= 7 && ${burst:-0} >= 8 && ${withheld:-0} >= 9)) ||
  fail "camera_driver did not inject its faults: $(grep 'camera_driver' "$log" | tail -3)"
missed=$(sed -nE 's/.*ball_detector: processed.*frames missed ([0-9]+).*/\1/p' "$log")
((${missed:-0} >= withheld)) || fail "ball_detector counted ${missed:-none} frames missed; the camera withheld $withheld"
no_pose=$(sed -nE 's/.*trajectory_estimator\].*frames [0-9]+ processed, ([0-9]+) without pose.*/\1/p' "$log")
((${no_pose:-0} >= 10)) || fail "trajectory_estimator counted ${no_pose:-no} frames without pose in a 0.5 s IMU stall"

# Scenario time zero (robot_sim's, the same for the camera) to place the windows on the image stamps.
t0=$(sed -nE 's/.*robot_sim\].*time zero ([0-9]+) ns.*/\1/p' "$log" | head -1)
[ -n "$t0" ] || fail "no time zero in the log"
"$BIN/msl-export" "$rec" --topic /ball/tracks --csv "$TMP/tracks.csv" >/dev/null || fail "msl-export failed on $rec"

# Inside the stall (after the last pose's 20 ms of extrapolation, before the first pose after it): no track.
read -r _ s d <<<"${faults[0]}"
inside=$(awk -F, -v a="$(awk -v t="$t0" -v s="$s" 'BEGIN { printf "%.0f", t + (s + 0.05) * 1e9 }')" \
  -v b="$(awk -v t="$t0" -v s="$s" -v d="$d" 'BEGIN { printf "%.0f", t + (s + d - 0.01) * 1e9 }')" \
  '!/^#/ && $1 + 0 >= a + 0 && $1 + 0 <= b + 0' "$TMP/tracks.csv" | wc -l)
((inside == 0)) || fail "$inside track rows stamped inside the IMU stall (poses the estimator does not have)"
echo "ok: no track stamped inside the 0.5 s IMU stall; $no_pose frames counted without pose"

for ((f = 1; f <= flights; ++f)); do
  read -r kind s d _ <<<"${faults[f - 1]}"
  # Frames from the end of the fault to the first new measurement of an ml/ekf track (1 = the first frame).
  frames=$(sort -t, -k1,1n "$TMP/tracks.csv" | awk -F, -v end="$(awk -v t="$t0" -v s="$s" -v d="$d" 'BEGIN { printf "%.0f", t + (s + d) * 1e9 }')" '
    /^#/ { next }
    { fresh = !($2 in count) || $4 + 0 > count[$2]; count[$2] = $4 + 0 }
    $1 + 0 >= end + 0 && fresh && ($3 == "ml" || $3 == "ekf") { printf "%d", ($1 - end) / 33333333 + 1; exit }')
  row=$(flight_row "$log" "$f")
  [ -n "$row" ] || fail "no row for flight $f: $(grep sim_report "$log" | tail -8)"
  track=$(flight_col "$row" track) elast=$(flight_col "$row" elast) false_tracks=$(flight_col "$row" false)
  echo "RESULT flight $f ($kind ${s}s +${d}s): track ${track} updated ${frames:-never} frame(s) after the fault, error on the last frame $elast m, false $false_tracks"
  [ -n "$frames" ] && ((frames <= 5)) || fail "flight $f ($kind): no track update within 5 frames of the fault's end"
  [[ "$track" =~ ^[0-9]+$ ]] || fail "flight $f ($kind): no track"
  awk -v c="$elast" -v x="$false_tracks" 'BEGIN { exit !(c <= 0.05 && x == 0) }' ||
    fail "flight $f ($kind): misses the limits"
done
echo "PASS: every sensor fault counted, no track from a missing pose, each flight recovered within 5 frames"
