#!/usr/bin/env bash
# config/deployments/demo.yaml over real DDS: the camera (msl_probe_pub, 30 fps) starts only after the counter's
# /diagnostics heartbeat said OK; frames flow on the deployment's namespace and domain; --duration stops both
# cleanly (exit 0) and nothing is left. Then config/deployments/example.yaml, run the same way.
# usage: demo.sh MSL_LAUNCH DOMAIN DEPLOYMENTS_DIR
source "$(dirname "$0")/common.sh"
launch=$1 domain=$2 deployments=$3
t0=$(now_ms)
rc=0
"$launch" "$deployments/demo.yaml" --set domain_id="$domain" --set log_dir="$work/logs" --duration 6s \
  >"$work/out" 2>"$work/err" || rc=$?
elapsed=$(($(now_ms) - t0))
cat "$work/err" "$work/out"
[ "$rc" -eq 0 ] || fail "exit code $rc"
line_of() { grep -n "$1" "$work/err" | head -1 | cut -d: -f1; }
healthy=$(line_of "counter: healthy")
camera=$(line_of "camera: started")
[ -n "$healthy" ] && [ -n "$camera" ] && ((healthy < camera)) || fail "camera started before the counter was healthy"
grep -q "rt/demo/camera/image_raw" "$work/err" || fail "namespace /demo not passed"
grep -q "node.domain_id=$domain" "$work/logs/counter.log" || fail "domain not passed"
frames=$(sed -nE 's/^\[counter\] *probe_sub: received ([0-9]+).*/\1/p' "$work/out")
echo "counter received ${frames:-0} frames; whole run $elapsed ms"
[ -n "$frames" ] && ((frames >= 60)) || fail "too few frames: ${frames:-none}"
pids=$(sed -nE 's/.*(counter|camera): started, pid ([0-9]+).*/\2/p' "$work/err")
assert_all_gone $pids
echo "ok demo.yaml"

# config/deployments/example.yaml (every key of the schema) runs too: the setup step completes, the counter
# gets healthy, the camera follows, and the counter counts its frames until --duration stops them.
rc=0
"$launch" "$deployments/example.yaml" --set DOMAIN="$domain" --set LOG_DIR="$work/example-logs" --duration 6s \
  --no-color >"$work/example.out" 2>&1 || rc=$?
tail -6 "$work/example.out"
[ "$rc" -eq 0 ] || fail "example.yaml: exit code $rc"
grep -q "setup: finished (exit code 0" "$work/example.out" || fail "example.yaml: the setup step did not complete"
grep -q "\[setup\] *preparing" "$work/example.out" || fail "example.yaml: no output of the setup step"
frames=$(sed -nE 's/^\[counter\] *probe_sub: received ([0-9]+).*/\1/p' "$work/example.out")
[ -n "$frames" ] && ((frames >= 60)) || fail "example.yaml: too few frames: ${frames:-none}"
[ -s "$work/example-logs/counter.log" ] || fail "example.yaml: no counter log in its log_dir"
echo "ok example.yaml: setup completed, the counter received $frames frames"
echo "PASS: demo and example deployments"
