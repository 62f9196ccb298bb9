#!/usr/bin/env bash
# Two real processes: a 921,600-byte Image at 30 fps for 5 s; the subscriber must count >= 99% of the 150 frames.
# usage: image_throughput.sh BIN TRANSPORT DOMAIN
source "$(dirname "$0")/lib.sh"
bin=$1 transport=$2 domain=$3
work=$(mktemp -d)
trap 'cleanup_pids ${sub_pid:-}; rm -rf "$work"' EXIT
common=(--set node.transport="$transport" --set node.domain_id="$domain")

"$bin/msl_probe_sub" "${common[@]}" --set expect=150 --set min_fraction=0.99 --set timeout_s=30 \
  --set idle_timeout_s=2 >"$work/sub.out" 2>"$work/sub.err" &
sub_pid=$!
wait_for_line "$work/sub.err" "running" 10 || fail "subscriber did not start: $(cat "$work/sub.err")"
# The publisher waits for the subscription to match before its first frame.
"$bin/msl_probe_pub" "${common[@]}" --set rate_hz=30 --set duration_s=5 --set wait_for_subscribers=1 \
  >"$work/pub.out" 2>"$work/pub.err" || fail "publisher failed: $(cat "$work/pub.err")"
rc=0
wait "$sub_pid" || rc=$?
sub_pid=
cat "$work/pub.out" "$work/sub.out"
[ "$rc" -eq 0 ] || fail "subscriber exit $rc (fewer than 99% of frames over $transport)"
echo "PASS: image throughput over $transport"
