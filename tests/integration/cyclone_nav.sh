#!/usr/bin/env bash
# CycloneDDS publishes /robot/joint_states (100 Hz) and /robot/imu (200 Hz) by ROS 2 name and type into our
# msl_nav_fuser, and reads back its /odom: at least 200 messages with frames, unit quaternion and finite
# covariance checked.
source "$(dirname "$0")/lib.sh"
bin=$1 domain=$2 config=$3
work=$(mktemp -d)
trap 'cleanup_pids ${nav_pid:-}; rm -rf "$work"' EXIT
"$bin/msl_nav_fuser" --config "$config" --set node.domain_id="$domain" >"$work/nav.out" 2>"$work/nav.err" &
nav_pid=$!
wait_for_line "$work/nav.err" "." 10 || true
rc=0
"$bin/msl_cyclone_peer" "$domain" --publish-robot 4 --odom 200 --timeout 15 || rc=$?
kill -INT "$nav_pid"
nav_rc=0
wait "$nav_pid" || nav_rc=$?
nav_pid=
[ "$rc" -eq 0 ] || fail "cyclone peer exit $rc; nav_fuser log: $(tail -5 "$work/nav.err")"
[ "$nav_rc" -eq 0 ] || fail "nav_fuser exit $nav_rc after SIGINT"
echo "PASS: CycloneDDS feeds nav_fuser and reads /odom"
