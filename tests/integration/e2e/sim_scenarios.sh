#!/usr/bin/env bash
# End to end, real processes over real DDS: `msl-launch config/deployments/sim.yaml` for every shipped scenario
# (config/scenarios/*.yaml), flight 1 judged by judge_flight.sh (track within 5 frames of the first detection,
# 2 x CRLB at 10 frames, 0.15 m at 20, 0.05 m at the last frame, no false track). Then the same scenario written
# as a dataset through msl-eval (the deployment's drag model): the offline and live paths agree (same track
# found, frames to track within 2, landing errors within 5 cm, same false-track count).
# usage: sim_scenarios.sh BIN SOURCE_DIR DOMAIN_ID
source "$(dirname "$0")/../lib.sh"
BIN=$1 SRC=$2 DOMAIN=$3
HERE=$(cd "$(dirname "$0")" && pwd)
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT

failed=0
scenarios=()
for f in "$SRC"/config/scenarios/*.yaml; do scenarios+=("$(basename "$f" .yaml)"); done
((${#scenarios[@]} >= 3)) || fail "expected the shipped scenarios, found ${#scenarios[@]}"
for s in "${scenarios[@]}"; do
  yaml=$SRC/config/scenarios/$s.yaml
  if ! timeout 120 "$BIN/msl-launch" "$SRC/config/deployments/sim.yaml" --set SCENARIO="$s" \
    --set domain_id="$DOMAIN" --set RECORDING="$TMP/$s.mcap" --no-color >"$TMP/$s.live" 2>&1; then
    tail -30 "$TMP/$s.live"
    echo "FAIL: $s: msl-launch failed" >&2
    failed=1
    continue
  fi
  "$HERE/judge_flight.sh" "$BIN" "$yaml" "$TMP/$s.live" "$s live" || failed=1

  "$BIN/msl_scene_export" "$yaml" "$TMP/$s.ds" >/dev/null || fail "$s: msl_scene_export failed"
  "$BIN/msl-eval" "$TMP/$s.ds" --config-dir "$SRC/config" \
    >"$TMP/$s.offline" 2>&1 || { cat "$TMP/$s.offline"; fail "$s: msl-eval failed"; }
  live=$(flight_row "$TMP/$s.live") offline=$(flight_row "$TMP/$s.offline")
  echo "$s live:    $live"
  echo "$s offline: $offline"
  [ -n "$offline" ] && [ "$(flight_col "$offline" track)" != none ] || { echo "FAIL: $s: offline found no track" >&2; failed=1; continue; }
  [ -n "$live" ] && [ "$(flight_col "$live" track)" != none ] || { failed=1; continue; }
  df=$(($(flight_col "$live" frames) - $(flight_col "$offline" frames)))
  ((df >= -2 && df <= 2)) || { echo "FAIL: $s: frames to track differ by $df" >&2; failed=1; }
  for c in e10 e20 elast; do
    a=$(flight_col "$offline" $c) b=$(flight_col "$live" $c)
    awk -v a="$a" -v b="$b" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(a != "-" && b != "-" && d <= 0.05) }' ||
      { echo "FAIL: $s: $c offline $a m vs live $b m differ by more than 5 cm" >&2; failed=1; }
  done
  [ "$(flight_col "$live" false)" = "$(flight_col "$offline" false)" ] ||
    { echo "FAIL: $s: false tracks live $(flight_col "$live" false) vs offline $(flight_col "$offline" false)" >&2; failed=1; }
done
((failed == 0)) || exit 1
echo "PASS: ${scenarios[*]}: live thresholds met, live and offline agree"
