#!/usr/bin/env bash
# kill -9 of a respawn: on-failure process: a new process (new PID) within 1 s, visible in --status; a clean
# stop afterwards exits 0; nothing left running.
# usage: respawn.sh MSL_LAUNCH DOMAIN
source "$(dirname "$0")/common.sh"
launch=$1 domain=$2
cat >"$work/respawn.yaml" <<YAML
name: respawn
log_dir: ${work}/logs
processes:
  - name: victim
    executable: ${here}/child.sh
    args: [victim, "${work}/events"]
    node_options: false
    respawn: {policy: on-failure, max_retries: 3}   # default delay_s 0.5
YAML
"$launch" "$work/respawn.yaml" --set domain_id="$domain" >"$work/out" 2>"$work/err" &
launcher_pid=$!
wait_for_line "$work/events" "^start victim" 10 || fail "victim did not start: $(cat "$work/err")"
pid1=$(awk '$1 == "start" {print $3}' "$work/events" | head -1)
kill -9 "$pid1"
t0=$(now_ms)
until [ "$(grep -c '^start victim' "$work/events")" -ge 2 ]; do
  (($(now_ms) - t0 < 3000)) || fail "no respawn within 3 s: $(cat "$work/err")"
  sleep 0.01
done
t1=$(now_ms)
pid2=$(awk '$1 == "start" {print $3}' "$work/events" | tail -1)
latency=$((t1 - t0))
echo "kill -9 $pid1 -> new pid $pid2 after $latency ms"
((latency < 1000)) || fail "respawn took $latency ms"
[ "$pid2" != "$pid1" ] || fail "same pid"
kill -0 "$pid2" || fail "respawned process not running"
kill -0 "$pid1" 2>/dev/null && fail "killed process still there"
sleep 0.6  # the status file is rewritten every 0.5 s
"$launch" "$work/respawn.yaml" --status >"$work/status" || fail "--status of a running deployment failed"
cat "$work/status"
grep -qE "^victim +running +$pid2 +[0-9.]+s +1 " "$work/status" || fail "--status does not show pid $pid2 with 1 restart"
grep -q "victim: killed by SIGKILL after .* s; respawn 1 of 3 in 0.50 s" "$work/err" || fail "respawn not reported"
kill -INT "$launcher_pid"
rc=0
wait "$launcher_pid" || rc=$?
launcher_pid=
tail -n 8 "$work/err"
[ "$rc" -eq 0 ] || fail "exit code $rc after a respawn and a clean stop"
assert_all_gone $(started_pids)
echo "PASS: respawn after kill -9 in $latency ms"
