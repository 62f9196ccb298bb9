#!/usr/bin/env bash
# msl-eval on scenarios written as datasets.
#   eval.sh BIN SOURCE_DIR offline          keeper_lob + distractors: track found, landing error, no false
#                                          tracks; report.html loads in headless Chromium without errors
# (Live vs offline: tests/integration/e2e/sim_scenarios.sh.)
# Exit 77 (ctest SKIP) when chromium is not installed (scripts/setup.sh installs it).
source "$(dirname "$0")/../lib.sh"
BIN=$1
SRC=$2
MODE=$3
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT

json_int() { grep -oE "\"$2\": [0-9]+" "$1" | sed -n '1s/.*: //p'; }  # reads all: no SIGPIPE under pipefail
lt() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a + 0 < b + 0) }'; }

run_eval() {  # SCENARIO [msl-eval args] -> $TMP/SCENARIO/eval, stdout in $TMP/SCENARIO.out
  local name=$1
  shift
  "$BIN/msl_scene_export" "$SRC/config/scenarios/$name.yaml" "$TMP/$name" >/dev/null ||
    fail "$name: msl_scene_export failed"
  "$BIN/msl-eval" "$TMP/$name" --config-dir "$SRC/config" "$@" >"$TMP/$name.out" 2>&1 ||
    { cat "$TMP/$name.out"; fail "$name: msl-eval failed"; }
  cat "$TMP/$name.out"
  for f in tracks.csv metrics.json report.html; do
    [ -s "$TMP/$name/eval/$f" ] || fail "$name: $f missing or empty"
  done
  head -1 "$TMP/$name/eval/tracks.csv" | grep -q '^#timestamp \[ns\],track_id,phase,measurements,p_x \[m\]' ||
    fail "$name: tracks.csv header"
}

check_flight() {  # SCENARIO: track within 10 frames of the first detection, error@last < 0.15 m, no false tracks
  local name=$1 json="$TMP/$1/eval/metrics.json" row
  row=$(flight_row "$TMP/$name.out")
  [ -n "$row" ] || fail "$name: no flight row in the table"
  [ "$(flight_col "$row" track)" != none ] || fail "$name: no track followed the ball"
  local from_det
  from_det=$(json_int "$json" frames_from_first_detection)
  [ -n "$from_det" ] && ((from_det <= 10)) || fail "$name: track $from_det frames after the first detection (> 10)"
  lt "$(flight_col "$row" elast)" 0.15 || fail "$name: landing error at the last frame $(flight_col "$row" elast) m >= 0.15 m"
  [ "$(flight_col "$row" false)" = 0 ] || fail "$name: $(flight_col "$row" false) false tracks during the flight"
  grep -q '"false_tracks": \[\],' "$json" || fail "$name: false tracks over the run: $(grep -o '"false_tracks": \[[^]]*\],' "$json" | tail -1)"
  echo "$name: track $(flight_col "$row" track), $from_det frames from the first detection, error@last $(flight_col "$row" elast) m"
}

check_report() {  # SCENARIO: screenshot non-empty, no console errors, the inline script ran
  local name=$1 html="$TMP/$1/eval/report.html"
  grep -qiE '<link|src=|@import|https?://[a-z0-9]' <(grep -v 'xmlns="http://www.w3.org/2000/svg"' "$html") &&
    fail "$name: report.html references external resources"
  local flags=(--headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking
               --disable-component-update --disable-sync --window-size=1200,1600)
  timeout 120 chromium "${flags[@]}" --user-data-dir="$(mktemp -d -p "$TMP")" --screenshot="$TMP/$name.png" \
    --enable-logging=stderr --v=0 "file://$html" >"$TMP/$name.chrome.out" 2>"$TMP/$name.chrome.err" ||
    { tail -20 "$TMP/$name.chrome.err"; fail "$name: chromium --screenshot failed"; }
  local size
  size=$(stat -c %s "$TMP/$name.png" 2>/dev/null || echo 0)
  # A blank 1200x1600 page compresses to a few kB; the report's plots and tables are far more.
  ((size > 20000)) || fail "$name: screenshot is $size bytes (blank page?)"
  if grep -E 'CONSOLE|Uncaught' "$TMP/$name.chrome.err"; then fail "$name: console messages while loading the report"; fi
  timeout 120 chromium "${flags[@]}" --user-data-dir="$(mktemp -d -p "$TMP")" --dump-dom "file://$html" \
    >"$TMP/$name.dom" 2>/dev/null || fail "$name: chromium --dump-dom failed"
  # top and side views, landing error, timeline, NIS, and the camera pose against the robot truth
  grep -qE 'id="js-status"[^>]*>js: ok, 6 plots<' "$TMP/$name.dom" ||
    fail "$name: script sentinel: $(grep -o 'id="js-status"[^<]*' "$TMP/$name.dom")"
  grep -q '<h2>Track lives</h2>' "$TMP/$name.dom" || fail "$name: no track lives in the report"
  grep -qE 'confirmed aerial' "$TMP/$name.dom" || fail "$name: the ball's track life does not show its confirmation"
  grep -qE 'Camera pose at the image stamps' "$TMP/$name.dom" || fail "$name: no camera pose check in the report"
  echo "$name: report.html renders ($size byte screenshot, no console errors)"
}

case "$MODE" in
  offline)
    command -v chromium >/dev/null || { echo "SKIP: chromium not installed (apt-get install chromium)"; exit 77; }
    # moving_lob: the ball rests before the kick (a static track) while the robot drives and turns.
    for s in keeper_lob distractors moving_lob; do
      run_eval "$s"
      check_flight "$s"
      check_report "$s"
    done
    ;;
  *) fail "mode: offline" ;;
esac
