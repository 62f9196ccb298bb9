#!/usr/bin/env bash
# The README's first command, scripts/run.sh, as a newcomer runs it (here on the short keeper_lob scenario):
# exit 0, and its last lines are the result: the launcher's verdict, then sim_report's table with a tracked
# flight.
# usage: quickstart_run.sh SOURCE_DIR DOMAIN
source "$(dirname "$0")/lib.sh"
src=$1 domain=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
rc=0
timeout 300 "$src/scripts/run.sh" --set SCENARIO=keeper_lob --set domain_id="$domain" --set log_dir="$work/log" \
  --set RECORDING="$work/run.mcap" --set ROBOT_FILE="$work/robot.yaml" >"$work/out" 2>"$work/err" || rc=$?
tail -6 "$work/out"
[ "$rc" -eq 0 ] || fail "scripts/run.sh: exit $rc: $(tail -3 "$work/err")"
tail -6 "$work/out" | head -1 | grep -qx "== result ==" || fail "the result is not in the last lines"
tail -5 "$work/out" | grep -qx "all 8 processes ended cleanly" || fail "no clean verdict in the result"
row=$(tail -n 2 "$work/out" | head -1)
[[ "$row" =~ ^\ +1\ +0\ +0\.30\ +[0-9]+\  ]] || fail "no tracked flight as the table's row: '$row'"
tail -n 1 "$work/out" | grep -q "^flight 1: first detection" || fail "the last line is not the flight summary"
echo "PASS: scripts/run.sh ends with its result"
