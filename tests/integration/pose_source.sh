#!/usr/bin/env bash
# pose_source odom builds the camera pose as the nav fuser's /tf does (paper eq. 1-2: base, kicker joint,
# mount), so the estimator gives the same tracks from /odom + /robot/joint_states as from /tf on a scenario
# whose kicker turns (moving_lob: 0 -> -20 -> -5 deg while the ball flies). A sim run is recorded once, then
# its candidates are played into the estimator with each pose source.
# usage: pose_source.sh BIN SOURCE_DIR DOMAIN
source "$(dirname "$0")/lib.sh"
bin=$1 src=$2 domain=$3
work=$(mktemp -d)
trap 'cleanup_pids ${est_pid:-} ${rec_pid:-}; rm -rf "$work"' EXIT
rc=0
timeout 120 "$bin/msl-launch" "$src/config/deployments/sim.yaml" --no-color --set SCENARIO=moving_lob \
  --set domain_id="$domain" --set RECORDING="$work/sim.mcap" --set ROBOT_FILE="$work/robot.yaml" \
  --set log_dir="$work/simlog" >"$work/sim.out" 2>&1 || rc=$?
[ "$rc" -eq 0 ] || fail "sim.yaml: exit $rc: $(tail -5 "$work/sim.out")"
# replay NAME TOPICS [estimator --set ...]
replay() {
  local name=$1 topics=$2 d=$((domain + 1))
  shift 2
  "$bin/msl_recorder" --set output="$work/$name.mcap" --set node.domain_id="$d" --set 'topics=[/ball/tracks]' \
    >"$work/rec-$name.out" 2>&1 &
  rec_pid=$!
  "$bin/msl_trajectory_estimator" --config "$src/config/trajectory_estimator.yaml" --set node.domain_id="$d" "$@" \
    >"$work/est-$name.out" 2>&1 &
  est_pid=$!
  wait_for_line "$work/rec-$name.out" "recording to" 10 || fail "$name: recorder did not start"
  "$bin/msl_player" --set input="$work/sim.mcap" --set node.domain_id="$d" --set "topics=$topics" \
    --set wait_for_subscribers=1 >"$work/play-$name.out" 2>&1 || fail "$name: player: $(tail -3 "$work/play-$name.out")"
  sleep 0.5
  kill -INT "$est_pid" && wait "$est_pid" || fail "$name: estimator exit"
  est_pid=
  for i in $(seq 50); do grep -q "recording /ball/tracks" "$work/rec-$name.out" && break; sleep 0.1; done
  sleep 0.3
  kill -INT "$rec_pid" && wait "$rec_pid" || fail "$name: recorder exit"
  rec_pid=
  "$bin/msl-export" "$work/$name.mcap" --topic /ball/tracks --csv "$work/$name.csv" >/dev/null || fail "$name: export"
  grep "tracks .* created" "$work/est-$name.out" | tail -1
}
replay tf "[/ball/candidates, /tf, /camera/camera_info]"
replay odom "[/ball/candidates, /odom, /robot/joint_states, /camera/camera_info]" --set pose_source=odom \
  --set robot="$work/robot.yaml"
# The ball's track (the one with most rows) in each; impact points at every frame both have once the fit has
# 7 measurements, and at the last.
awk -F, '
  /^#/ { next }
  FILENAME == ARGV[1] { f = 1 } FILENAME == ARGV[2] { f = 2 }
  { rows[f, $2]++; x[f, $1] = $12; y[f, $1] = $13; m[f, $1] = $4; id[f, $1] = $2 }
  END {
    for (k in rows) { split(k, p, SUBSEP); if (rows[k] > best[p[1]]) { best[p[1]] = rows[k]; ball[p[1]] = p[2] } }
    for (k in x) {
      split(k, p, SUBSEP)
      if (p[1] != 1 || id[1, p[2]] != ball[1] || !((2, p[2]) in x) || id[2, p[2]] != ball[2]) continue
      common++
      if (m[1, p[2]] < 7) continue
      dx = x[1, p[2]] - x[2, p[2]]; dy = y[1, p[2]] - y[2, p[2]]; e = sqrt(dx * dx + dy * dy)
      n++; if (e > worst) worst = e
    }
    printf "pose_source tf: ball track %d rows, odom: %d rows, %d frames in common; impact points at most %.4f m " \
           "apart over %d frames with >= 7 measurements\n", best[1], best[2], common, worst, n
    exit !(best[1] > 10 && common >= best[1] - 2 && n > 5 && worst <= 0.03)
  }' "$work/tf.csv" "$work/odom.csv" || fail "odom and tf give different tracks"
echo "PASS: pose_source odom = tf"
