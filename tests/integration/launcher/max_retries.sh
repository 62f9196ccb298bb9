#!/usr/bin/env bash
# A process that always crashes, respawn on-failure with max_retries 2: exactly 3 starts with backoff 0.1 s and
# 0.2 s, then a crash loop reported by name, exit code 1, while a healthy bystander is stopped cleanly.
# usage: max_retries.sh MSL_LAUNCH DOMAIN
source "$(dirname "$0")/common.sh"
launch=$1 domain=$2
cat >"$work/crash.yaml" <<YAML
name: crash
log_dir: ${work}/logs
processes:
  - name: crasher
    executable: ${here}/child.sh
    args: [crasher, "${work}/events", crash]
    node_options: false
    required: true
    respawn: {policy: on-failure, max_retries: 2, delay_s: 0.1, backoff: 2}
  - name: bystander
    executable: ${here}/child.sh
    args: [bystander, "${work}/events"]
    node_options: false
YAML
t0=$(now_ms)
rc=0
"$launch" "$work/crash.yaml" --set domain_id="$domain" --duration 20s >"$work/out" 2>"$work/err" || rc=$?
elapsed=$(($(now_ms) - t0))
cat "$work/err"
[ "$rc" -eq 1 ] || fail "exit code $rc, expected 1"
starts=$(grep -c '^start crasher' "$work/events")
[ "$starts" -eq 3 ] || fail "$starts starts, expected 1 + 2 retries"
grep -q "FAILED crasher: crash loop: exit code 3 after .* s, giving up after 2 respawns (max_retries 2)" "$work/err" ||
  fail "crash loop not reported"
grep -q "respawn 1 of 2 in 0.10 s" "$work/err" || fail "first backoff"
grep -q "respawn 2 of 2 in 0.20 s" "$work/err" || fail "second backoff"
grep -q '^stop bystander' "$work/events" || fail "bystander not stopped by SIGINT"
# Start times: the gaps include the backoff (>= 100 ms, >= 200 ms).
read -r s1 s2 s3 <<<"$(awk '$1 == "start" && $2 == "crasher" {print $4}' "$work/events" | tr '\n' ' ')"
gap1=$(((s2 - s1) / 1000000)) gap2=$(((s3 - s2) / 1000000))
echo "3 starts, gaps $gap1 ms and $gap2 ms, launcher exited with $rc after $elapsed ms"
((gap1 >= 100 && gap2 >= 200)) || fail "backoff not respected"
((elapsed < 10000)) || fail "took $elapsed ms"
assert_all_gone $(started_pids)
echo "PASS: max_retries respected"
