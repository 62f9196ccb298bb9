#!/usr/bin/env bash
# Sets up (packages, sanitizer build) and runs the whole test suite. Idempotent; quick when nothing changed.
set -euo pipefail
cd "$(dirname "$0")/.."
dir=$(scripts/setup.sh test | tail -n 1)
# new_delete_type_mismatch: libfastrtps 2.9 itself deletes its StatisticsWriterImpl through the wrong type.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:halt_on_error=1:new_delete_type_mismatch=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/tests/lsan.supp:print_suppressions=0}
ctest --test-dir "$dir" --output-on-failure -j"$(nproc)" "$@"
