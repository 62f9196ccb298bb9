#!/usr/bin/env bash
# End to end, real processes over real DDS: `msl-launch config/deployments/sim.yaml` for every shipped scenario
# (config/scenarios/*.yaml), its flights judged by judge_flight.sh (track within 5 frames of the first
# detection, 2 x CRLB at 10 frames, 0.15 m at 20, 0.05 m at the last frame, no false track). Then the same
# scenario written as a dataset through msl-eval (the deployment's drag model): the offline and live paths agree
# on every flight (same ball, a track found, frames to track within 2, landing errors within 5 cm, same
# false-track count). Each recording decodes with Foxglove's parser as written, carries rosbag2's metadata
# record (checked with js-yaml) and keeps every ball's truth.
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
  # The recording keeps every ball's truth apart (BallState.ball_id): msl-export writes ball0, ball1, ...
  balls=$(awk '/^other_balls:/ { o = 1; next } o && /^[^ #]/ { o = 0 } o && /^  - / { n++ } END { print n + 1 }' "$yaml")
  "$BIN/msl-export" "$TMP/$s.mcap" --dataset "$TMP/$s.rec" --data-only >"$TMP/$s.export" 2>&1 ||
    { cat "$TMP/$s.export"; echo "FAIL: $s: msl-export failed" >&2; failed=1; }
  for ((b = 0; b < balls; b++)); do
    rows=$(awk '$1 == "msl-export:" && $2 == "ball'$b'" { print $3 }' "$TMP/$s.export")
    ((${rows:-0} >= 100)) || { echo "FAIL: $s: the recording has ${rows:-no} rows of ball$b truth" >&2; failed=1; }
  done
  [ ! -e "$TMP/$s.rec/ball$balls" ] || { echo "FAIL: $s: the recording has truth of ball$balls" >&2; failed=1; }
  # Foxglove's own parser (@foxglove/rosmsg) decodes every message of every recorded topic as written.
  if bash "$SRC/tests/mcap_verify/run.sh" "$SRC/tests" "$TMP/$s.mcap" --mode indexed --rosbag2-metadata \
    >"$TMP/$s.verify" 2>&1; then
    topics=$(grep -c '^verify: /' "$TMP/$s.verify")
    ((topics >= 10)) || { cat "$TMP/$s.verify"; echo "FAIL: $s: the recording decodes only $topics topics" >&2; failed=1; }
  else
    tail -5 "$TMP/$s.verify"
    echo "FAIL: $s: the recording does not decode with @foxglove/rosmsg as written" >&2
    failed=1
  fi

  "$BIN/msl_scene_export" "$yaml" "$TMP/$s.ds" >/dev/null || fail "$s: msl_scene_export failed"
  "$BIN/msl-eval" "$TMP/$s.ds" --config-dir "$SRC/config" \
    >"$TMP/$s.offline" 2>&1 || { cat "$TMP/$s.offline"; fail "$s: msl-eval failed"; }
  n_offline=$(sed -E 's/^\[sim_report\] +//' "$TMP/$s.offline" | awk '$1 ~ /^[0-9]+$/ && $2 ~ /^[0-9]+$/' | wc -l)
  ((n_offline >= 1)) || { echo "FAIL: $s: offline found no flight" >&2; failed=1; continue; }
  for ((k = 1; k <= n_offline; k++)); do
    live=$(flight_row "$TMP/$s.live" "$k") offline=$(flight_row "$TMP/$s.offline" "$k")
    echo "$s flight $k live:    $live"
    echo "$s flight $k offline: $offline"
    [ -n "$offline" ] && [ "$(flight_col "$offline" track)" != none ] || { echo "FAIL: $s: flight $k: offline found no track" >&2; failed=1; continue; }
    [ -n "$live" ] && [ "$(flight_col "$live" track)" != none ] || { echo "FAIL: $s: flight $k: live found no track" >&2; failed=1; continue; }
    [ "$(flight_col "$live" ball)" = "$(flight_col "$offline" ball)" ] ||
      { echo "FAIL: $s: flight $k is ball $(flight_col "$live" ball) live, $(flight_col "$offline" ball) offline" >&2; failed=1; }
    df=$(($(flight_col "$live" frames) - $(flight_col "$offline" frames)))
    ((df >= -2 && df <= 2)) || { echo "FAIL: $s: flight $k: frames to track differ by $df" >&2; failed=1; }
    for c in e10 e20 elast; do
      a=$(flight_col "$offline" $c) b=$(flight_col "$live" $c)
      awk -v a="$a" -v b="$b" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(a != "-" && b != "-" && d <= 0.05) }' ||
        { echo "FAIL: $s: flight $k: $c offline $a m vs live $b m differ by more than 5 cm" >&2; failed=1; }
    done
    [ "$(flight_col "$live" false)" = "$(flight_col "$offline" false)" ] ||
      { echo "FAIL: $s: flight $k: false tracks live $(flight_col "$live" false) vs offline $(flight_col "$offline" false)" >&2; failed=1; }
  done
done
((failed == 0)) || exit 1
echo "PASS: ${scenarios[*]}: live thresholds met, live and offline agree"
