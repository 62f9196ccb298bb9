#!/usr/bin/env bash
# A recording becomes a dataset msl-eval runs on. The sim deployment (keeper_lob) runs live while a second
# msl_recorder records what a robot recording holds (camera images and camera_info, /tf, /odom, IMU, joints)
# plus the simulator's ground truth; msl-export --dataset turns that file into a dataset folder (sensor.yaml
# files and robot.yaml from the recorded topics and the robot description sim.yaml wrote, --robot); msl-eval on
# it finds the ball's track, and its landing error at the last frame is within 5 cm of the live run's
# (msl_sim_report's table).
# usage: export_eval.sh BIN SOURCE_DIR DOMAIN
source "$(dirname "$0")/common.sh"
bin=$1 src=$2 domain=$3
work=$(mktemp -d)
trap 'cleanup_pids ${rec_pid:-}; rm -rf "$work"' EXIT

topics='topics=[/camera/image_raw, /camera/camera_info, /tf, /odom, /robot/imu, /robot/joint_states, /sim/ball_truth, /sim/robot_truth]'
"$bin/msl_recorder" --set output="$work/robot.mcap" --set node.domain_id="$domain" --set "$topics" \
  >"$work/rec.out" 2>"$work/rec.err" &
rec_pid=$!
wait_for_line "$work/rec.err" "recording to" 10 || fail "recorder did not start: $(cat "$work/rec.err")"
timeout 150 "$bin/msl-launch" "$src/config/deployments/sim.yaml" --set SCENARIO=keeper_lob \
  --set domain_id="$domain" --set RECORDING="$work/launch.mcap" --set ROBOT_FILE="$work/robot.yaml" --no-color \
  >"$work/live.log" 2>&1 ||
  { tail -30 "$work/live.log"; fail "live run failed"; }
sleep 0.5
stop_recorder "$work/rec.err"
grep '^recorder:' "$work/rec.out"
live=$(flight_row "$work/live.log")
[ -n "$live" ] || { tail -30 "$work/live.log"; fail "no sim_report table in the live run"; }

# The robot that was recorded: what no topic carries (wheels, encoders, gyro noise) from its description.
"$bin/msl-export" "$work/robot.mcap" --dataset "$work/ds" --robot "$work/robot.yaml" >"$work/export.out" 2>&1 ||
  { cat "$work/export.out"; fail "msl-export --dataset failed"; }
cat "$work/export.out"
for f in cam0/data.csv cam0/sensor.yaml imu0/data.csv imu0/sensor.yaml joints0/data.csv joints0/sensor.yaml \
  robot.yaml ball0/data.csv; do
  [ -s "$work/ds/$f" ] || fail "exported dataset lacks $f"
done
# Same estimator settings as sim.yaml (drag-aware model).
"$bin/msl-eval" "$work/ds" --config-dir "$src/config" \
  >"$work/eval.out" 2>&1 || { cat "$work/eval.out"; fail "msl-eval on the exported dataset failed"; }
cat "$work/eval.out"
offline=$(flight_row "$work/eval.out")
[ -n "$offline" ] || fail "msl-eval printed no flight row"
echo "live:            $live"
echo "exported, eval:  $offline"
[ "$(flight_col "$live" track)" != none ] || fail "the live run found no track"
[ "$(flight_col "$offline" track)" != none ] || fail "msl-eval on the exported dataset found no track"
a=$(flight_col "$live" elast) b=$(flight_col "$offline" elast)
[ "$a" != - ] && [ "$b" != - ] || fail "landing error at the last frame missing (live $a, exported $b)"
echo "landing error at the last frame: live $a m, msl-eval on the export $b m"
awk -v a="$a" -v b="$b" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= 0.05) }' ||
  fail "landing error at the last frame: live $a m vs exported $b m differ by more than 5 cm"
echo "PASS: recorder export to dataset and msl-eval"
