#!/usr/bin/env bash
# A write error (the file size limit, RLIMIT_FSIZE with SIGXFSZ ignored, so write() fails with EFBIG as on a
# full disk) gives a clear error on stderr and on /diagnostics, and what was written stays readable.
# usage: write_error.sh BIN DOMAIN
source "$(dirname "$0")/common.sh"
bin=$1 domain=$2
work=$(mktemp -d)
trap 'cleanup_pids ${rec_pid:-}; rm -rf "$work"' EXIT
(
  trap '' XFSZ
  ulimit -f 20000 # 1024-byte blocks: about 20 MB
  exec "$bin/msl_recorder" --set output="$work/full.mcap" --set node.domain_id="$domain" \
    --set 'topics=[/camera/image_raw, /robot/imu, /robot/joint_states]' >"$work/rec.out" 2>"$work/rec.err"
) &
rec_pid=$!
wait_for_line "$work/rec.err" "recording to" 10 || fail "recorder did not start"
"$bin/msl_rec_test_pub" --set node.domain_id="$domain" --set duration_s=3 >"$work/pub.out" || fail "publisher failed"
grep -q "recording stopped: write to $work/full.mcap failed: File too large" "$work/rec.err" \
  || fail "no clear error on stderr: $(cat "$work/rec.err")"
grep -q "diagnostics error /recorder: recording stopped: write to .* failed: File too large" "$work/pub.out" \
  || fail "no error on /diagnostics: $(cat "$work/pub.out")"
kill -INT "$rec_pid"
rc=0
wait "$rec_pid" || rc=$?
rec_pid=
[ "$rc" -eq 1 ] || fail "recorder exit $rc after a write error (want 1)"
"$bin/msl-export" "$work/full.mcap" --list >"$work/list.out" || fail "file not readable: $(cat "$work/list.out")"
cat "$work/list.out"
grep -q "status: not closed" "$work/list.out" || fail "unexpected status: $(cat "$work/list.out")"
[ "$(count_in "$work/list.out" /camera/image_raw)" -gt 5 ] || fail "too little was kept"
echo "PASS: recorder write error"
