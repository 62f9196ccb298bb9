#!/usr/bin/env bash
# soak.sh for half a minute (warm-up 5 s): it exits 0, samples every process of the deployment each second
# (RSS, its private and shared parts) and judges and tracks every kick.
# usage: soak_smoke.sh BIN DOMAIN_ID
set -euo pipefail
BIN=$1 DOMAIN=$2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
WARMUP_S=5 "$(dirname "$0")/soak.sh" "$BIN" 0.5 "$out" "$DOMAIN" | tee "$out/report.txt" || fail "soak.sh failed"
for name in msl_camera_driv msl_ball_detect msl_nav_fuser msl_trajectory_ msl_recorder msl_robot_sim; do
  n=$(grep -c ",$name," "$out/samples.csv" || true)
  ((n >= 10)) || fail "$n samples of $name in 30 s (one every 1-2 s)"
done
# Private (RssAnon) and shared memory are sampled too: a leak shows in the first.
bad=$(awk -F, 'NR > 1 && !($7 > 0 && $7 <= $4 && $8 ~ /^[0-9]+$/) { print; if (++n == 3) exit }' "$out/samples.csv")
[ -z "$bad" ] || fail "samples without private and shared memory: $bad"
read -r judged kicks <<<"$(sed -nE 's/^flights judged: ([0-9]+) of ([0-9]+) kicks.*/\1 \2/p' "$out/report.txt")"
((${kicks:-0} >= 6 && ${judged:-0} == kicks)) || fail "${judged:-no} flights judged of ${kicks:-no} kicks"
tracked=$(awk '/^  [0-9]+ +[0-9]+\/[0-9]+/ { split($2, a, "/"); t += a[1] } END { print t + 0 }' "$out/report.txt")
((tracked == kicks)) || fail "$tracked of $kicks flights tracked"
echo "PASS: soak.sh ran, sampled every process and tracked every kick"
