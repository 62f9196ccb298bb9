#!/usr/bin/env bash
# A clock offset list that does not match the robot list is a configuration error (exit 2) naming the key.
# usage: bad_robot_list.sh TEAM_ESTIMATOR CONFIG
out=$("$1" --config "$2" --set 'clock_offsets_s=[0.0]' --check-params 2>&1)
rc=$?
echo "$out"
[ "$rc" -eq 2 ] || { echo "FAIL: exit code $rc, expected 2"; exit 1; }
grep -q "clock_offsets_s.*1 values for 2 robots" <<<"$out" || { echo "FAIL: the key is not named"; exit 1; }
echo PASS
