#!/usr/bin/env bash
# Start order base -> middle -> top, stop order top -> middle -> base (each SIGINT only after its dependents
# exited), exit 0, prefixed output, per-process logs, --status afterwards, no process left.
# usage: order.sh MSL_LAUNCH DOMAIN
source "$(dirname "$0")/common.sh"
launch=$1 domain=$2
cat >"$work/order.yaml" <<YAML
name: order
log_dir: ${work}/logs
processes:
  - name: top
    executable: ${here}/child.sh
    args: [top, "\${WORK}/events"]
    node_options: false
    depends_on: [middle]
  - name: middle
    executable: ${here}/child.sh
    args: [middle, "\${WORK}/events"]
    node_options: false
    depends_on: [{name: base, condition: started}]
  - name: base
    executable: ${here}/child.sh
    args: [base, "\${WORK}/events"]
    node_options: false
YAML
rc=0
"$launch" "$work/order.yaml" --set WORK="$work" --set domain_id="$domain" --duration 2s >"$work/out" 2>"$work/err" || rc=$?
cat "$work/err"
[ "$rc" -eq 0 ] || fail "exit code $rc"
# Start order as the launcher spawned them (with `started` the children then run concurrently, so the order
# of their own first lines is up to the scheduler); each PID is the one the child itself reports.
starts=$(sed -nE 's/.*\] (base|middle|top): started, pid ([0-9]+).*/\1:\2/p' "$work/err" | tr '\n' ' ')
echo "spawned: $starts"
[ "$(echo "$starts" | sed -E 's/:[0-9]+//g')" = "base middle top " ] || fail "start order was: $starts"
for entry in $starts; do
  grep -q "^start ${entry%%:*} ${entry#*:} " "$work/events" || fail "pid of ${entry%%:*} does not match"
done
# Stops are sequential (each SIGINT waits for the dependents' exit), so the children's own lines show the order.
order=$(awk '$1 == "stop" {print $2}' "$work/events" | tr '\n' ' ')
echo "stopped: $order"
[ "$order" = "top middle base " ] || fail "stop order was: $order"
# Each SIGINT came after the dependent's exit: the stop times increase.
stops=$(awk '$1 == "stop" {print $4}' "$work/events" | tr '\n' ' ')
read -r t_top t_middle t_base <<<"$stops"
((t_top < t_middle && t_middle < t_base)) || fail "stop times not increasing: $stops"
echo "stop gaps: top->middle $(((t_middle - t_top) / 1000000)) ms, middle->base $(((t_base - t_middle) / 1000000)) ms"
grep -q "^\[top\] *hello from top" "$work/out" || fail "stdout line not prefixed: $(cat "$work/out")"
grep -q "^\[base\] *base writes to stderr too" "$work/err" || fail "stderr line not prefixed"
grep -q "hello from middle" "$work/logs/middle.log" || fail "no per-process log"
grep -q "middle writes to stderr too" "$work/logs/middle.log" || fail "stderr not in the per-process log"
# A launcher's PID file is gone; --status shows the final table and says it is not running (exit 1).
[ ! -e "$work/logs/msl-launch.pid" ] || fail "pid file left behind"
src=0
"$launch" "$work/order.yaml" --set WORK="$work" --status >"$work/status" || src=$?
cat "$work/status"
[ "$src" -eq 1 ] || fail "--status of a finished deployment: exit $src"
grep -qE "^top +exited" "$work/status" || fail "--status table"
assert_all_gone $(started_pids)
echo "PASS: launcher start/stop order"
