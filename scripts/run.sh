#!/usr/bin/env bash
# Sets up (packages, release build) and runs the default deployment, ending with a readable result: the run's
# output as it happens, then the launcher's verdict and sim_report's table as the last lines.
# Extra arguments go to msl-launch (e.g. --duration 20s, --set var=value).
set -euo pipefail
cd "$(dirname "$0")/.."
dir=$(scripts/setup.sh release | tail -n 1)
log=$(mktemp)
trap 'rm -f "$log"' EXIT
# The simulated robot: renderer, robot_sim, detector, nav_fuser, estimator; sim_report judges each kick.
rc=0
"$dir/bin/msl-launch" config/deployments/sim.yaml --no-color "$@" 2>&1 | tee "$log" || rc=${PIPESTATUS[0]}
echo
echo "== result =="
grep -E '^\[msl-launch\] +(all [0-9]+ processes ended cleanly|FAILED|[0-9]+ process)' "$log" | sed -E 's/^\[msl-launch\] +//' || true
# sim_report's lines without the launcher's [sim_report] column (its width: where the first line's text starts).
grep -E '^\[sim_report\]' "$log" | awk 'NR == 1 { match($0, /^\[sim_report\] +/); w = RLENGTH } { print substr($0, w + 1) }' |
  grep . || echo "(no result: sim_report printed nothing)"
exit "$rc"
