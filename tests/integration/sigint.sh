#!/usr/bin/env bash
# SIGINT: a node exits within 1 s with code 0 and leaves nothing behind in /dev/shm.
# usage: sigint.sh BIN DOMAIN
source "$(dirname "$0")/lib.sh"
bin=$1 domain=$2
work=$(mktemp -d)
trap 'cleanup_pids ${pid:-}; rm -rf "$work"' EXIT
ls /dev/shm | sort >"$work/before"
"$bin/msl_probe_sub" --set node.domain_id="$domain" --set timeout_s=600 >"$work/out" 2>"$work/err" &
pid=$!
wait_for_line "$work/err" "running" 10 || fail "node did not start: $(cat "$work/err")"
sleep 0.5
start=$(date +%s%N)
kill -INT "$pid"
rc=0
wait "$pid" || rc=$?
pid=
elapsed_ms=$((($(date +%s%N) - start) / 1000000))
echo "exit code $rc after ${elapsed_ms} ms"
[ "$rc" -eq 0 ] || fail "exit code $rc after SIGINT"
((elapsed_ms < 1000)) || fail "took ${elapsed_ms} ms to exit"
ls /dev/shm | sort >"$work/after"
# New files that a live process still has open or mapped belong to that process (another DDS program on this
# machine), not to the node that exited.
left=
for f in $(comm -13 "$work/before" "$work/after"); do
  if ! grep -qs "/dev/shm/$f" /proc/[0-9]*/maps && ! ls -l /proc/[0-9]*/fd 2>/dev/null | grep -q "/dev/shm/$f"; then
    left="$left $f"
  fi
done
[ -z "$left" ] || fail "left in /dev/shm:$left"
echo "PASS: SIGINT"
