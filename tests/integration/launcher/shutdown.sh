#!/usr/bin/env bash
# SIGINT to msl-launch with children that ignore signals: `deaf` (trap '' INT) gets SIGTERM after its 1 s
# stop_timeout_s, `stubborn` (trap '' INT TERM) SIGKILL after 0.5 + 0.5 s, `polite` (which deaf depends on) gets
# SIGINT only after deaf is gone. Exit code 1 naming both; what deaf's threads were doing is in its log (and its
# stacks, when gdb is installed); no process or process group left.
# usage: shutdown.sh MSL_LAUNCH DOMAIN
source "$(dirname "$0")/common.sh"
launch=$1 domain=$2
cat >"$work/shutdown.yaml" <<YAML
name: shutdown
log_dir: ${work}/logs
processes:
  - name: polite
    executable: ${here}/child.sh
    args: [polite, "${work}/events"]
    node_options: false
  - name: deaf
    executable: ${here}/child.sh
    args: [deaf, "${work}/events", ignore-int]
    node_options: false
    depends_on: [polite]
    stop_timeout_s: 1
    kill_timeout_s: 2
  - name: stubborn
    executable: ${here}/child.sh
    args: [stubborn, "${work}/events", ignore-all]
    node_options: false
    stop_timeout_s: 0.5
    kill_timeout_s: 0.5
YAML
"$launch" "$work/shutdown.yaml" --set domain_id="$domain" >"$work/out" 2>"$work/err" &
launcher_pid=$!
until [ "$(grep -c '^start' "$work/events" 2>/dev/null)" = 3 ]; do sleep 0.02; done
sleep 0.3  # let the traps be installed
pids=$(started_pids)
t0=$(now_ms)
kill -INT "$launcher_pid"
rc=0
wait "$launcher_pid" || rc=$?
launcher_pid=
elapsed=$(($(now_ms) - t0))
cat "$work/err"
echo "launcher exit code $rc after $elapsed ms"
[ "$rc" -eq 1 ] || fail "exit code $rc, expected 1 (unclean stops)"
# SIGTERM goes once gdb has the stacks (a few tenths of a second): SIGINT was ignored a little longer than
# stop_timeout_s; gdb's CPU can make the loop's next SIGKILL a little late too.
grep -q "FAILED deaf: ignored SIGINT for 1\.[0-9] s; ended by SIGTERM" "$work/err" || fail "deaf not named"
grep -q "FAILED stubborn: ignored SIGINT for [0-9.]* s and SIGTERM for 0\.[5-9] s; ended by SIGKILL" "$work/err" ||
  fail "stubborn not named"
grep -q "FAILED polite" "$work/err" && fail "polite stopped cleanly but was reported"
# Reverse order: polite's SIGINT only after deaf's SIGTERM ended it.
seq=$(grep -oE "(deaf|polite|stubborn): (sending SIGINT|still running .* sending SIG[A-Z]+)" "$work/err" |
  sed -E 's/still running .* sending /-> /; s/sending //' | tr '\n' ',')
echo "signals: $seq"
case $seq in
  *"deaf: SIGINT"*"deaf: -> SIGTERM"*"polite: SIGINT"*) ;;
  *) fail "polite signalled before deaf was gone: $seq" ;;
esac
grep -q '^stop polite' "$work/events" || fail "polite did not get its SIGINT"
# What deaf was doing when it ignored SIGINT: its threads (bash, looping over sleep), and with gdb its stacks.
deaf_pid=$(awk '$1 == "start" && $2 == "deaf" {print $3}' "$work/events")
grep -q "deaf: did not stop on SIGINT; [0-9]* threads\? in [0-9]* process.*(threads\( and stacks\)\? in $work/logs/deaf.log)" \
  "$work/err" || fail "no report of deaf's threads in the launcher's output"
sed -n '/msl-launch: deaf did not stop on SIGINT/,$p' "$work/logs/deaf.log"
grep -q "^  pid $deaf_pid tid $deaf_pid (bash) [RS] " "$work/logs/deaf.log" || fail "deaf's report does not list its thread"
if command -v gdb >/dev/null; then
  grep -q "^  stacks of pid $deaf_pid (gdb):" "$work/logs/deaf.log" && grep -q "^    #0 " "$work/logs/deaf.log" ||
    fail "gdb is installed but deaf's report has no stack"
fi
grep -q "polite did not stop" "$work/err" && fail "polite stopped on SIGINT but was reported"
((elapsed >= 1000 && elapsed < 4000)) || fail "shutdown took $elapsed ms (expected ~1-1.5 s)"
assert_all_gone $pids
echo "PASS: shutdown SIGINT -> SIGTERM -> SIGKILL in $elapsed ms"
