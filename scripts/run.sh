#!/usr/bin/env bash
# Sets up (packages, release build) and runs the default deployment, ending with a readable result.
# Extra arguments go to msl-launch (e.g. --duration 20s, --set var=value).
set -euo pipefail
cd "$(dirname "$0")/.."
dir=$(scripts/setup.sh release | tail -n 1)
# The simulated robot: renderer, robot_sim, detector, nav_fuser, estimator; sim_report prints the result.
exec "$dir/bin/msl-launch" config/deployments/sim.yaml "$@"
