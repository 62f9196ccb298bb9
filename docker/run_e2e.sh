#!/usr/bin/env bash
# End-to-end scenario under `docker compose`: builds the image (docker/Dockerfile), runs docker/compose.yaml
# (each component in its own container on one bridge network, UDP), waits for camera_driver to reach the end of
# the scenario, stops the rest (SIGINT), then judges sim_report's table and the recording like
# tests/container/netns_e2e.sh: a track found, landing error at the last frame before impact <= 0.15 m, no
# false track, images received across containers.
# usage: docker/run_e2e.sh [SCENARIO] [DOMAIN]     (defaults keeper_lob 0)
# exit 0 PASS, 1 FAIL, 77 skipped (no docker CLI, no compose plugin, or no engine reachable).
# Env: MSL_IMAGE (default msl-perception:latest), START_MARGIN_S (10), MAX_ERROR_M (0.15), KEEP_WORK=1.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
SCENARIO=${1:-keeper_lob}
MSL_DOMAIN_ID=${2:-0}
max_error_m=${MAX_ERROR_M:-0.15}
skip() { echo "SKIP: $*"; exit 77; }
command -v docker >/dev/null 2>&1 || skip "no docker CLI on this machine"
docker compose version >/dev/null 2>&1 || skip "the docker compose plugin (Compose v2) is not installed"
docker info >/dev/null 2>&1 || skip "no Docker engine reachable ($(docker info 2>&1 | grep -m1 -iE 'cannot connect|error' || echo 'docker info failed'))"
[ -f "$here/../config/scenarios/$SCENARIO.yaml" ] || { echo "FAIL: no scenario config/scenarios/$SCENARIO.yaml"; exit 1; }

for k in rmem_max wmem_max; do
  v=$(cat /proc/sys/net/core/$k 2>/dev/null || echo 0)
  [ "$v" -ge 4194304 ] || echo "WARNING: net.core.$k = $v < 4194304: UDP image throughput may suffer" \
    "(sudo sysctl -w net.core.$k=4194304)"
done

WORK=$(mktemp -d /tmp/msl_docker_e2e.XXXXXX)
chmod 0777 "$WORK"   # the containers run as user msl (uid 10001) and the recorder writes here
export SCENARIO MSL_DOMAIN_ID MSL_OUT=$WORK START_MARGIN_S=${START_MARGIN_S:-10}
# Interpolated by every compose command (also `down`), so set before the first one; reset just before `up`.
export TIME_ZERO_NS=$(date +%s%N)
project="msl-e2e-$$"
compose() { docker compose -f "$here/compose.yaml" -p "$project" "$@"; }
cleanup() {
  local rc=$?
  trap - EXIT INT TERM
  compose down --volumes --remove-orphans --timeout 5 >/dev/null 2>&1 || true
  if [ -n "${KEEP_WORK:-}" ]; then echo "outputs kept in $WORK"; else rm -rf "$WORK"; fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM
fail() { echo "FAIL: $*"; exit 1; }

echo "docker_e2e: building the image"
compose build sim_report >"$WORK/build.log" 2>&1 || { tail -30 "$WORK/build.log"; fail "image build failed"; }
export TIME_ZERO_NS=$(date +%s%N)
compose up --no-build --detach >"$WORK/up.log" 2>&1 || { cat "$WORK/up.log"; fail "compose up failed"; }
cam=$(compose ps --all --quiet camera_driver)
[ -n "$cam" ] || fail "no camera_driver container"
# The camera ends at the end of the scenario: margin + duration (a few s); bounded by `timeout`.
rc=$(timeout 120 docker wait "$cam") || fail "camera_driver did not finish within 120 s"
[ "$rc" = 0 ] || { compose logs --no-color camera_driver | tail -20; fail "camera_driver exit $rc"; }
sleep 1
compose stop --timeout 10 >/dev/null 2>&1 || true
for s in sim_report recorder trajectory_estimator nav_fuser ball_detector robot_sim; do
  compose logs --no-color --no-log-prefix "$s" >"$WORK/$s.log" 2>&1 || true
  code=$(docker inspect -f '{{.State.ExitCode}}' "$(compose ps --all --quiet "$s")")
  [ "$code" = 0 ] || { tail -5 "$WORK/$s.log"; fail "$s exit code $code after SIGINT"; }
done
compose logs --no-color --no-log-prefix camera_driver >"$WORK/camera_driver.log" 2>&1 || true
cat "$WORK/camera_driver.log" "$WORK/robot_sim.log" | grep -E "published" || true
grep -E "^recorder: /" "$WORK/recorder.log" || true
grep -A5 "^sim_report:" "$WORK/sim_report.log" || true

compose run --rm --no-deps recorder msl-export /out/rec.mcap --list >"$WORK/list.out" 2>&1 \
  || { cat "$WORK/list.out"; fail "msl-export --list"; }
grep -q "status: closed" "$WORK/list.out" || fail "recording not closed: $(cat "$WORK/list.out")"
published=$(awk '$1 == "camera_driver:" {print $3}' "$WORK/camera_driver.log")
images=$(awk '$1 == "/camera/image_raw" {print $NF}' "$WORK/list.out")
tracks=$(awk '$1 == "sim_report:" {print $2}' "$WORK/sim_report.log")
# Flight 1 row: "1 kick track frames (x, y) e10 e20 elast false".
row=$(awk '$1 == 1 && $2 ~ /^[0-9.]+$/ {gsub(/[(),]/, " "); print; exit}' "$WORK/sim_report.log")
read -r _ _ track frames _ _ e10 e20 elast false_tracks <<<"${row:-}" || true
echo "docker_e2e: camera published ${published:-?} frames; recorder got ${images:-?} images; sim_report" \
  "${tracks:-?} track messages; flight 1 track ${track:-?} after ${frames:-?} frames, landing error @10f ${e10:-?}" \
  "@20f ${e20:-?} @last ${elast:-?} m (limit $max_error_m), false tracks ${false_tracks:-?}"
[ -n "${published:-}" ] && [ "$published" -gt 0 ] || fail "camera published nothing"
[ "${images:-0}" -ge $((published * 98 / 100)) ] || fail "recorder got ${images:-0} of $published images across containers"
[ "${tracks:-0}" -ge $((published * 98 / 100)) ] || fail "sim_report got ${tracks:-0} track messages for $published frames"
[ -n "${track:-}" ] && [ "$track" != none ] || fail "no track followed the flight"
[ "${false_tracks:-x}" = 0 ] || fail "${false_tracks:-?} false tracks"
awk -v e="${elast:-}" -v m="$max_error_m" 'BEGIN {exit !(e ~ /^[0-9.]+$/ && e + 0 <= m + 0)}' \
  || fail "landing error at the last frame before impact ${elast:-?} m > $max_error_m m"
echo "PASS: docker_e2e: $SCENARIO in 7 containers over UDP, landing error $elast m <= $max_error_m m, track $track"
