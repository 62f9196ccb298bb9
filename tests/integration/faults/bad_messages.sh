#!/usr/bin/env bash
# Malformed messages on each node's input topics over real DDS (bad_messages.cpp says what is sent and judged):
# ball_detector, nav_fuser (namespace /nav) and trajectory_estimator as real processes with their shipped
# configs; each must count every bad message, process the valid ones after them, and exit 0 on SIGINT.
# usage: bad_messages.sh BIN SOURCE_DIR DOMAIN_ID
source "$(dirname "$0")/../lib.sh"
BIN=$1 SRC=$2 DOMAIN=$3
work=$(mktemp -d)
pids=()
trap 'cleanup_pids "${pids[@]}"; rm -rf "$work"' EXIT
common=(--set node.domain_id="$DOMAIN")
"$BIN/msl_ball_detector" --config "$SRC/config/ball_detector.yaml" "${common[@]}" \
  --set topics.candidates=/detector/candidates >"$work/ball_detector.out" 2>&1 &
pids+=($!)
"$BIN/msl_nav_fuser" --config "$SRC/config/nav_fuser.yaml" "${common[@]}" --set node.namespace=/nav \
  >"$work/nav_fuser.out" 2>&1 &
pids+=($!)
"$BIN/msl_trajectory_estimator" --config "$SRC/config/trajectory_estimator.yaml" "${common[@]}" \
  >"$work/trajectory_estimator.out" 2>&1 &
pids+=($!)
rc=0
"$BIN/msl_bad_messages" "${common[@]}" || rc=$?
names=(ball_detector nav_fuser trajectory_estimator)
for i in 0 1 2; do
  kill -INT "${pids[i]}" 2>/dev/null || fail "${names[i]} is gone: $(tail -5 "$work/${names[i]}.out")"
done
for i in 0 1 2; do
  code=0
  wait "${pids[i]}" || code=$?
  [ "$code" -eq 0 ] || fail "${names[i]} exited with $code: $(tail -5 "$work/${names[i]}.out")"
done
pids=()
[ "$rc" -eq 0 ] || fail "a bad message was not counted or the valid ones after it were not processed (above)"
echo "PASS: every node counted each kind of bad message and went on with the valid ones"
