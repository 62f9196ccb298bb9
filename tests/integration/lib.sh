# Helpers shared by the integration scripts. BIN is the build tree's bin folder (first argument of each script).
set -euo pipefail
# Same sanitizer settings as scripts/test.sh when ctest runs alone (see there for why).
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:halt_on_error=1:new_delete_type_mismatch=0}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/lsan.supp:print_suppressions=0}

fail() { echo "FAIL: $*" >&2; exit 1; }

source "$(dirname "${BASH_SOURCE[0]}")/flight_table.sh"

# Waits until FILE contains PATTERN (grep -E) or TIMEOUT seconds pass.
wait_for_line() {
  local file=$1 pattern=$2 timeout=${3:-10}
  local end=$((SECONDS + timeout))
  until grep -qE "$pattern" "$file" 2>/dev/null; do
    ((SECONDS < end)) || return 1
    sleep 0.05
  done
}

# Prints what msl-launch recorded of each process that did not stop on SIGINT (its threads, and stacks when
# gdb is installed), as named in the launch output LOG: a hang then shows where it is.
stuck_reports() {
  local log=$1 file
  for file in $(sed -n 's/.*did not stop on SIGINT; .*(threads\( and stacks\)\{0,1\} in \(.*\))$/\2/p' "$log"); do
    echo "----- $file, from its report:"
    sed -n '/msl-launch: .* did not stop on SIGINT/,$p' "$file" | head -400
  done
}

# Kills what is left of the given PIDs (on failure paths).
cleanup_pids() {
  for pid in "$@"; do kill -9 "$pid" 2>/dev/null || true; done
}
