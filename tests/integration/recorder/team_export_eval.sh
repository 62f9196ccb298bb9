#!/usr/bin/env bash
# A team recording becomes a team dataset msl-eval runs on. config/deployments/team.yaml runs live (the keeper
# /robot1 and a side robot /robot2, the team estimator) while a second msl_recorder records what each robot's
# recording holds (camera images and camera_info, /tf, /odom, IMU, joints, the simulator's truth) under its
# namespace; msl-export --team-dataset turns that file into a team folder (team.yaml, robot1/, robot2/, the ball
# truth at the top); msl-eval on it runs both pipelines and the team estimator. The fused track's landing error
# on the last frame is within 5 cm of the live team's, and each robot alone finds the ball.
# usage: team_export_eval.sh BIN SOURCE_DIR DOMAIN
source "$(dirname "$0")/common.sh"
bin=$1 src=$2 domain=$3
work=$(mktemp -d)
trap 'cleanup_pids ${rec_pid:-}; rm -rf "$work"' EXIT

topics=
for r in /robot1 /robot2; do
  for t in camera/image_raw camera/camera_info tf odom robot/imu robot/joint_states sim/ball_truth sim/robot_truth; do
    topics+="${topics:+, }$r/$t"
  done
done
"$bin/msl_recorder" --set output="$work/team.mcap" --set node.domain_id="$domain" --set "topics=[$topics]" \
  >"$work/rec.out" 2>"$work/rec.err" &
rec_pid=$!
wait_for_line "$work/rec.err" "recording to" 10 || fail "recorder did not start: $(cat "$work/rec.err")"
timeout 150 "$bin/msl-launch" "$src/config/deployments/team.yaml" --no-color --set domain_id="$domain" \
  --set RECORDING="$work/launch.mcap" --set ROBOT1_FILE="$work/robot1.yaml" --set ROBOT2_FILE="$work/robot2.yaml" \
  --set log_dir="$work/log" >"$work/live.log" 2>&1 || { tail -30 "$work/live.log"; fail "live team run failed"; }
sleep 0.5
stop_recorder "$work/rec.err"
grep '^recorder:' "$work/rec.out"
row() { sed -nE "s/^\[$1\] +//p" "$work/live.log" | awk '!done && $1 == 1 && $2 ~ /^[0-9.]+$/ { print; done = 1 }'; }
live_team=$(row team_report)
[ -n "$live_team" ] || { tail -30 "$work/live.log"; fail "no team_report table in the live run"; }

"$bin/msl-export" "$work/team.mcap" --team-dataset "$work/ds" --robots /robot1,/robot2 \
  --robot "/robot1=$work/robot1.yaml" --robot "/robot2=$work/robot2.yaml" >"$work/export.out" 2>&1 ||
  { cat "$work/export.out"; fail "msl-export --team-dataset failed"; }
grep -E 'team of|rows' "$work/export.out"
for f in team.yaml ball0/data.csv robot1/cam0/data.csv robot1/cam0/sensor.yaml robot1/robot.yaml \
  robot2/cam0/data.csv robot2/imu0/data.csv robot2/joints0/sensor.yaml robot2/robot.yaml; do
  [ -s "$work/ds/$f" ] || fail "exported team dataset lacks $f"
done
[ ! -e "$work/ds/robot2/ball0" ] || fail "the ball truth is in a robot's folder, not once at the top"
# As the live run: the simulated robots know their poses (no localisation covariance).
"$bin/msl-eval" "$work/ds" --config-dir "$src/config" \
  --set trajectory_estimator.observations.localisation_position_sigma_m=0 \
  --set trajectory_estimator.observations.localisation_heading_sigma_rad=0 >"$work/eval.out" 2>&1 ||
  { cat "$work/eval.out"; fail "msl-eval on the exported team dataset failed"; }
cat "$work/eval.out"
offline=$(awk 'index($0, "team (fused)") { sub(/.* frames +/, ""); gsub(/ \/ /, " "); print; exit }' "$work/ds/eval/comparison.txt")
read -r _ _ _ b <<<"$offline"
a=$(flight_col "$live_team" elast)
echo "team landing error on the last frame: live $a m, msl-eval on the export $b m"
for r in robot1 robot2; do
  grep -qE "^1 .*$r alone +[0-9]+ " "$work/ds/eval/comparison.txt" || fail "msl-eval: $r alone found no track"
done
[ "$a" != - ] && [ -n "$b" ] && [ "$b" != - ] || fail "landing error on the last frame missing (live $a, exported $b)"
awk -v a="$a" -v b="$b" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= 0.05) }' ||
  fail "team landing error on the last frame: live $a m vs exported $b m differ by more than 5 cm"
echo "PASS: team recording export to a team dataset and msl-eval"
