# Shared by the launcher integration scripts: sources tests/integration/lib.sh, makes a work folder removed on
# exit (killing what a failed test left running) and writes deployments there.
source "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
work=$(mktemp -d)
launcher_pid=
cleanup() {
  [ -n "$launcher_pid" ] && kill -9 "$launcher_pid" 2>/dev/null || true
  if [ -f "$work/events" ]; then
    for pid in $(awk '{print $3}' "$work/events"); do kill -9 -- -"$pid" "$pid" 2>/dev/null || true; done
  fi
  rm -rf "$work"
}
trap cleanup EXIT

# PIDs of every process a test started (from the events file).
started_pids() { awk '$1 == "start" {print $3}' "$work/events"; }

# Fails when any of the given PIDs, or a process in its group, still exists.
assert_all_gone() {
  for pid in "$@"; do
    if kill -0 "$pid" 2>/dev/null; then fail "pid $pid still running"; fi
    if kill -0 -- -"$pid" 2>/dev/null; then fail "process group $pid still has members"; fi
  done
  echo "checked with kill -0: none of $# pids (nor their groups) is left: $*"
}

now_ms() { echo $(($(date +%s%N) / 1000000)); }
