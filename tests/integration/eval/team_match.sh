#!/usr/bin/env bash
# Six lobs of one ball seen by two robots (kick_series and kick_series_side, one team folder), shipped defaults:
# the team estimator learns the ball's Cd from each finished flight, so from the second flight on every fused
# landing error is within issue 16's limits (0.15 m after 5 frames, 0.05 m after 10, 0.02 m on the last
# frame) with each robot's 5 cm / 0.005 rad localisation error modelled; with the learning off (a fresh
# prior per flight) the 5- and 10-frame errors of those flights are larger on average.
# usage: team_match.sh BIN SOURCE_DIR
source "$(dirname "$0")/../lib.sh"
BIN=$1 SRC=$2
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
data=$SRC/tests/integration/faults/data
"$BIN/msl_scene_export" --team "$TMP/team" "$data/kick_series.yaml" "$data/kick_series_side.yaml" >"$TMP/export.log" 2>&1 ||
  { cat "$TMP/export.log"; fail "msl_scene_export --team failed"; }
"$BIN/msl-eval" "$TMP/team" --out "$TMP/learned" >"$TMP/learned.log" 2>&1 ||
  { cat "$TMP/learned.log"; fail "msl-eval on the team folder failed"; }
"$BIN/msl-eval" "$TMP/team" --out "$TMP/fresh" --set team_estimator.physics.learn_drag_coefficient=false \
  >"$TMP/fresh.log" 2>&1 || { cat "$TMP/fresh.log"; fail "msl-eval with the learning off failed"; }
# comparison.txt's fused rows: flight e5 e10 e20 elast
fused() { awk 'index($0, "team (fused)") { f = $1; sub(/.* frames +/, ""); gsub(/ \/ /, " "); print f, $0 }' "$1"; }
fused "$TMP/learned/comparison.txt" >"$TMP/learned.rows"
fused "$TMP/fresh/comparison.txt" >"$TMP/fresh.rows"
echo "fused landing errors at 5 / 10 / 20 frames / last [m], learned Cd | fresh prior per flight:"
paste -d' ' "$TMP/learned.rows" "$TMP/fresh.rows" | awk '{ printf "  flight %s: %s / %s / %s / %s | %s / %s / %s / %s\n", $1, $2, $3, $4, $5, $7, $8, $9, $10 }'
[ "$(wc -l <"$TMP/learned.rows")" = 6 ] || { cat "$TMP/learned.log"; fail "not 6 fused flights"; }
awk 'NR >= 2 {
       if (!($2 <= 0.15 && $3 <= 0.05 && $5 <= 0.02)) { printf "FAIL: flight %s: %s / %s / %s m beyond 0.15 / 0.05 / 0.02\n", $1, $2, $3, $5; bad = 1 }
     } END { exit bad }' "$TMP/learned.rows" || fail "a learned flight beyond issue 16's limits"
paste -d' ' "$TMP/learned.rows" "$TMP/fresh.rows" | awk 'NR >= 2 { l5 += $2; l10 += $3; f5 += $7; f10 += $8; n++ }
  END { printf "flights 2-6, mean at 5 / 10 frames: learned %.3f / %.3f m, fresh %.3f / %.3f m\n", l5 / n, l10 / n, f5 / n, f10 / n
        exit !(l5 < f5 && l10 < f10) }' || fail "learning the Cd did not lower the early errors"
echo "PASS"
