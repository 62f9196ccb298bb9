#!/usr/bin/env bash
# Runs verify.mjs (see there) after installing the test-only npm packages when tests/node_modules is missing.
# usage: run.sh TESTS_DIR FILE.mcap [verify.mjs options]
# Needs node (>= 18) and npm on PATH.
set -euo pipefail
tests=$1
shift
missing() {
  local p
  for p in @mcap/core @foxglove/rosmsg2-serialization @foxglove/wasm-zstd @foxglove/wasm-lz4 js-yaml; do
    [ -d "$tests/node_modules/$p" ] || return 0
  done
  return 1
}
if missing; then
  command -v npm >/dev/null || { echo "run.sh: npm is not installed" >&2; exit 1; }
  # Serialised: parallel tests must not run two installs into one folder.
  (
    flock 9
    if missing; then
      (cd "$tests" && npm ci --no-audit --no-fund --loglevel=error) >&2
    fi
  ) 9>"${TMPDIR:-/tmp}/msl-tests-npm-install.lock"
fi
exec node "$tests/mcap_verify/verify.mjs" "$@"
