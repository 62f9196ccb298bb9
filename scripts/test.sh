#!/usr/bin/env bash
# Sets up (packages, sanitizer and optimised builds) and runs the whole test suite. Idempotent; quick when nothing changed.
set -euo pipefail
cd "$(dirname "$0")/.."
dir=$(scripts/setup.sh test | tail -n 1)
release=$(scripts/setup.sh release | tail -n 1)
# new_delete_type_mismatch: libfastrtps 2.9 itself deletes its StatisticsWriterImpl through the wrong type.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:halt_on_error=1:new_delete_type_mismatch=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/tests/lsan.supp:print_suppressions=0}
# Under the sanitizers, everything but the real-time tests; those (label realtime) against the optimised build,
# where the synthetic camera keeps 30 fps. Both always run; the exit code is non-zero if either failed.
rc=0
ctest --test-dir "$dir" --output-on-failure -j"$(nproc)" -LE 'realtime|fuzz' "$@" || rc=1
ctest --test-dir "$release" --output-on-failure -L realtime "$@" || rc=1
# Each fuzz target for FUZZ_SECONDS (the build's cache, 20 s) from its seed corpus, one per core; a crash fails
# the run.
ctest --test-dir "$dir" --output-on-failure -j"$(nproc)" -L fuzz "$@" || rc=1
exit $rc
