#!/usr/bin/env bash
# DDS Security end to end, real processes: msl-keystore makes the enclaves of sim.yaml, and the sim deployment
# runs with security Enforce. It tracks the ball within the e2e limits (judge_flight.sh) as the unsecured run
# before it does, while participants without security are on the same domain: our recorder (subscribes to
# what only our nodes publish), our player (replays the unsecured run's /robot/imu, /robot/joint_states and
# /ball/candidates) and the CycloneDDS peer (reads images, tracks and /odom, publishes /robot/imu and
# /robot/joint_states). They receive nothing, and what they publish never reaches our nodes: the nav fuser
# receives no more than robot_sim published (best effort: at least 95 %), the estimator exactly the detector's
# candidates.
# usage: secured_sim.sh BIN SOURCE_DIR DOMAIN_ID
source "$(dirname "$0")/../lib.sh"
BIN=$1 SRC=$2 DOMAIN=$3
TMP=$(mktemp -d)
trap 'cleanup_pids ${rec_pid:-} ${play_pid:-} ${peer_pid:-}; [ -n "${KEEP:-}" ] || rm -rf "$TMP"' EXIT
unset ROS_SECURITY_ENABLE ROS_SECURITY_KEYSTORE ROS_SECURITY_STRATEGY ROS_SECURITY_ENCLAVE_OVERRIDE
sim=$SRC/config/deployments/sim.yaml scenario=keeper_lob
judge=$SRC/tests/integration/e2e/judge_flight.sh

# The same run without security: the reference, and the recording the outsider replays.
timeout 120 "$BIN/msl-launch" "$sim" --set SCENARIO=$scenario --set domain_id="$DOMAIN" \
  --set RECORDING="$TMP/open.mcap" --no-color >"$TMP/open.log" 2>&1 ||
  { tail -20 "$TMP/open.log"; stuck_reports "$TMP/open.log"; fail "unsecured run failed"; }
"$judge" "$BIN" "$SRC/config/scenarios/$scenario.yaml" "$TMP/open.log" "unsecured" || fail "the unsecured run misses the limits"

"$BIN/msl-keystore" enclaves "$TMP/keystore" "$sim" >"$TMP/keystore.out" 2>&1 || { cat "$TMP/keystore.out"; fail "msl-keystore failed"; }
grep -q "8 enclaves" "$TMP/keystore.out" || { cat "$TMP/keystore.out"; fail "expected 8 enclaves for sim.yaml"; }

# The outsiders, started first so they are there from the first frame.
# The recorder listens to what only our nodes publish; the player injects what our nodes read.
"$BIN/msl_recorder" --set node.domain_id="$DOMAIN" --set output="$TMP/outsider.mcap" \
  --set topics="[/ball/tracks, /ball/markers, /odom, /tf, /camera/camera_info, /sim/ball_truth]" \
  >"$TMP/rec.out" 2>"$TMP/rec.err" &
rec_pid=$!
"$BIN/msl_player" --set node.domain_id="$DOMAIN" --set input="$TMP/open.mcap" --set loop=true \
  --set topics="[/robot/imu, /robot/joint_states, /ball/candidates]" >"$TMP/play.out" 2>&1 &
play_pid=$!
"$BIN/msl_cyclone_peer" "$DOMAIN" --images 1 --tracks 1 --odom 1 --publish-robot 35 --timeout 35 \
  >"$TMP/peer.out" 2>&1 &
peer_pid=$!
sleep 1

# Authentication adds up to a second per handshake that a busy participant misses (it is retried at the next
# announcement): the last of 8 participants matched 5.3 s after launch in 1 of 3 runs. A handshake Fast DDS
# loses for good costs node.handshake_timeout_s (6 s) before the node re-creates its participant, and about a
# second more: the scenario starts 15 s after launch.
timeout 120 "$BIN/msl-launch" "$sim" --set SCENARIO=$scenario --set domain_id="$DOMAIN" --set SECURITY=true \
  --set START_MARGIN_S=15 \
  --set KEYSTORE="$TMP/keystore" --set RECORDING="$TMP/secured.mcap" --no-color >"$TMP/secured.log" 2>&1 ||
  { tail -30 "$TMP/secured.log"; stuck_reports "$TMP/secured.log"; fail "secured run failed"; }
"$judge" "$BIN" "$SRC/config/scenarios/$scenario.yaml" "$TMP/secured.log" "secured" || fail "the secured run misses the limits"

kill -INT "$play_pid" "$rec_pid"
wait "$play_pid" || true
wait "$rec_pid" || fail "the outsider recorder failed: $(tail -3 "$TMP/rec.err")"
play_pid= rec_pid=
wait "$peer_pid" || true
peer_pid=
cat "$TMP/peer.out"

# Nothing of ours reached the outsiders.
grep -q "images 0/1 .*tracks 0/1 .*odom 0/1" "$TMP/peer.out" || fail "the CycloneDDS peer received our data: $(cat "$TMP/peer.out")"
peer_imu=$(sed -n 's/.*published imu \([0-9]*\).*/\1/p' "$TMP/peer.out")
((${peer_imu:-0} > 1000)) || fail "the CycloneDDS peer published only ${peer_imu:-no} imu samples"
"$BIN/msl-export" "$TMP/outsider.mcap" --list >"$TMP/outsider.list" 2>&1 || true
outsider=$(awk '$1 ~ /^\// && $NF ~ /^[0-9]+$/ { n += $NF } END { print n + 0 }' "$TMP/outsider.list")
[ "$outsider" = 0 ] || { cat "$TMP/outsider.list"; fail "the unsecured recorder got $outsider messages"; }

# Nothing of theirs reached our nodes.
line() { grep -E "^\[$1\]" "$TMP/secured.log" | sed -E "s/^\[$1\] +//"; }
published_imu=$(line robot_sim | sed -n 's/.*published \([0-9]*\) joint states, \([0-9]*\) imu samples.*/\2/p')
published_joints=$(line robot_sim | sed -n 's/.*published \([0-9]*\) joint states.*/\1/p')
received_imu=$(line nav_fuser | sed -n 's/.*received \([0-9]*\) imu samples, \([0-9]*\) joint states.*/\1/p')
received_joints=$(line nav_fuser | sed -n 's/.*received \([0-9]*\) imu samples, \([0-9]*\) joint states.*/\2/p')
detected=$(line ball_detector | sed -n 's/.*frames (.*), \([0-9]*\) candidates,.*/\1/p')
estimated=$(line trajectory_estimator | sed -n 's/.*candidates \([0-9]*\);.*/\1/p')
echo "robot_sim published $published_imu imu / $published_joints joint states; nav_fuser received $received_imu / $received_joints"
echo "ball_detector published $detected candidates; trajectory_estimator received $estimated"
# One injected sample would make the count exceed what robot_sim published. Best effort loses some under the
# outsiders' flood (546 of 563 IMU samples in 1 run of 8); 95 % shows the stream did flow.
within() { awk -v r="$1" -v p="$2" 'BEGIN { exit !(r != "" && p != "" && r <= p && r >= 0.95 * p) }'; }
within "$received_imu" "$published_imu" || fail "nav_fuser imu: received ${received_imu:-?} of ${published_imu:-?} published"
within "$received_joints" "$published_joints" ||
  fail "nav_fuser joints: received ${received_joints:-?} of ${published_joints:-?} published"
[ -n "$detected" ] && [ "$detected" = "$estimated" ] || fail "estimator candidates: received ${estimated:-?} != detected ${detected:-?}"
echo "PASS: secured sim deployment tracks as the unsecured one; outsiders got 0 messages, injected nothing (peer sent $peer_imu imu)"
