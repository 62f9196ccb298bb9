# Helpers of the recorder integration tests (on top of tests/integration/lib.sh).
source "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"

# count FILE TOPIC: the number after "TOPIC " in lines like "published TOPIC N" or "TOPIC TYPE N".
count_in() { awk -v t="$2" '{for (i = 1; i < NF; i++) if ($i == t) {print $NF; exit}}' "$1"; }
# written count of a topic in the recorder's exit summary.
written_in() { awk -v t="$2" '$1 == "recorder:" && $2 == t {print $6; exit}' "$1"; }
dropped_in() { awk -v t="$2" '$1 == "recorder:" && $2 == t {print $8; exit}' "$1"; }
# stop_recorder ERR_FILE [WHAT]: SIGINT to the recorder in $rec_pid, which must exit 0 (clears rec_pid).
stop_recorder() {
  kill -INT "$rec_pid"
  local rc=0
  wait "$rec_pid" || rc=$?
  rec_pid=
  [ "$rc" -eq 0 ] || fail "${2:+$2: }recorder exit $rc: $(tail -5 "$1")"
}
