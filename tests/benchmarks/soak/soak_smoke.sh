#!/usr/bin/env bash
# soak.sh for half a minute: it exits 0, samples every process of the deployment each second and judges every
# kick (6 in 30 s) with tracked flights in its table.
# usage: soak_smoke.sh BIN DOMAIN_ID
set -euo pipefail
BIN=$1 DOMAIN=$2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
"$(dirname "$0")/soak.sh" "$BIN" 0.5 "$out" "$DOMAIN" | tee "$out/report.txt" || fail "soak.sh failed"
for name in msl_camera_driv msl_ball_detect msl_nav_fuser msl_trajectory_ msl_recorder msl_robot_sim; do
  n=$(grep -c ",$name," "$out/samples.csv" || true)
  ((n >= 20)) || fail "$n samples of $name in 30 s"
done
grep -qE '^flights judged: 6 of 6 kicks' "$out/report.txt" || fail "not every kick judged"
tracked=$(awk '/^  [0-9]+ +[0-9]+\/[0-9]+/ { split($2, a, "/"); t += a[1] } END { print t + 0 }' "$out/report.txt")
((tracked == 6)) || fail "$tracked of 6 flights tracked"
echo "PASS: soak.sh ran, sampled every process and tracked every kick"
