#!/usr/bin/env bash
# Sets up (packages, release build) and runs the default deployment, ending with a readable result.
# Extra arguments go to msl-launch (e.g. --duration 20s, --set var=value).
set -euo pipefail
cd "$(dirname "$0")/.."
dir=$(scripts/setup.sh release | tail -n 1)
# Until every component of sim.yaml is built, the default is the two-process demo (real frames over DDS).
deployment=${MSL_DEPLOYMENT:-config/deployments/demo.yaml}
if [ $# -eq 0 ]; then set -- --duration 8s; fi
exec "$dir/bin/msl-launch" "$deployment" "$@"
