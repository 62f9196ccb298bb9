#!/usr/bin/env bash
# msl-eval with the shipped defaults (no --set) on footage from an independent simulator
# (../shared/datasets, DATASET.md layout with ball0 truth), judged against issue 12's acceptance:
#   keeper_lob_s101: track within 6 frames of the kick, landing error <= 0.15 m at 10 frames, <= 0.03 m at 20,
#                    <= 0.02 m on the last frame, one track id for the flight, no false confirmed track
#   high_lob_s101:   track within 8 frames, <= 0.30 m at 20 frames, <= 0.10 m on the last frame, no false
#                    confirmed track, Cd on the ball's track within 0.05 of the true 0.35
#   both:            the range from the candidates' radius within 1 % of the truth, the bearing within 1 mrad
#                    (medians over the ball in flight)
# usage: foreign.sh BIN SOURCE_DIR
source "$(dirname "$0")/../lib.sh"
source "$(dirname "$0")/../flight_table.sh"
BIN=$1 SRC=$2
DATA=$(cd "$SRC/.." && pwd)/shared/datasets
[ -d "$DATA/keeper_lob_s101" ] && [ -d "$DATA/high_lob_s101" ] || fail "no foreign datasets in $DATA"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
failed=0
le() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a != "-" && a + 0 <= b + 0) }'; }
judge() {  # name frames e10 e20 elast cd
  local name=$1 frames=$2 l10=$3 l20=$4 llast=$5 cd=$6
  "$BIN/msl-eval" "$DATA/$name" --out "$TMP/$name" >"$TMP/$name.log" 2>&1 || { cat "$TMP/$name.log"; fail "$name: msl-eval failed"; }
  local row track
  row=$(flight_row "$TMP/$name.log")
  [ -n "$row" ] || { cat "$TMP/$name.log"; fail "$name: no flight row"; }
  track=$(flight_col "$row" track)
  local f e10 e20 elast ft
  f=$(flight_col "$row" frames) e10=$(flight_col "$row" e10) e20=$(flight_col "$row" e20)
  elast=$(flight_col "$row" elast) ft=$(flight_col "$row" false)
  # The ball's drag coefficient: its track's last row of the first flight segment.
  local cd_est
  cd_est=$(awk -F, -v id="$track" '$2 == id && $18 == 0 { c = $20 } END { print c }' "$TMP/$name/tracks.csv")
  local ball_tracks
  ball_tracks=$(grep -o '"ball": true' "$TMP/$name/metrics.json" | wc -l)
  echo "$name: track $track after $f frames ($frames); landing error @10f $e10 m ($l10), @20f $e20 m ($l20)," \
    "@last $elast m ($llast); false tracks $ft; ball tracks $ball_tracks; Cd ${cd_est:-?}"
  [ "$track" != none ] || { echo "FAIL: $name: no track" >&2; failed=1; return; }
  ((f >= 1 && f <= frames)) || { echo "FAIL: $name: track after $f frames > $frames" >&2; failed=1; }
  [ "$l10" = - ] || le "$e10" "$l10" || { echo "FAIL: $name: @10 $e10 > $l10" >&2; failed=1; }
  le "$e20" "$l20" || { echo "FAIL: $name: @20 $e20 > $l20" >&2; failed=1; }
  le "$elast" "$llast" || { echo "FAIL: $name: @last $elast > $llast" >&2; failed=1; }
  [ "$ft" = 0 ] || { echo "FAIL: $name: $ft false tracks" >&2; failed=1; }
  [ "$ball_tracks" = 1 ] || { echo "FAIL: $name: $ball_tracks track ids on the ball" >&2; failed=1; }
  # The measurements themselves: the range from the radius and the bearing of the ball in flight.
  local range bearing
  range=$(sed -nE 's/.*in flight: range from the radius ([-+0-9.]+) % \(median.*/\1/p' "$TMP/$name.log")
  bearing=$(sed -nE 's/.*in flight: .*bearing ([0-9.]+) mrad \(median\).*/\1/p' "$TMP/$name.log")
  echo "$name: range from the radius ${range:-?} % (median), bearing ${bearing:-?} mrad (median)"
  awk -v r="${range:-99}" -v b="${bearing:-99}" 'BEGIN { if (r < 0) r = -r; exit !(r <= 1.0 && b <= 1.0) }' ||
    { echo "FAIL: $name: range ${range:-?} % or bearing ${bearing:-?} mrad beyond 1 % / 1 mrad" >&2; failed=1; }
  if [ "$cd" != - ]; then
    awk -v a="${cd_est:-9}" -v b="$cd" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= 0.05) }' ||
      { echo "FAIL: $name: Cd ${cd_est:-?} not within 0.05 of $cd" >&2; failed=1; }
  fi
}
judge keeper_lob_s101 6 0.15 0.03 0.02 -
judge high_lob_s101 8 - 0.30 0.10 0.35
# The landing bound of each dataset's flight (Cd unknown with the estimator's prior; the true Cd from
# truth/scenario.yaml), and the errors as its multiples. The bound's own landing point must be the truth's.
for spec in keeper_lob_s101:0.25:-10.18:-0.38 high_lob_s101:0.35:6.09:2.01; do
  IFS=: read -r name cd tx ty <<<"$spec"
  row=$(flight_row "$TMP/$name.log")
  for n in 10 20; do
    out=$("$BIN/msl_landing_crlb" "$DATA/$name" --frames $n --cd "$cd") || fail "$name: msl_landing_crlb failed"
    sigma=$(awk '$1 == "crlb_landing_sigma_m" { print $3 }' <<<"$out")
    lx=$(grep -o 'landing ([^)]*)' <<<"$out" | tr -d '(),' | awk '{ print $2 }')
    ly=$(grep -o 'landing ([^)]*)' <<<"$out" | tr -d '(),' | awk '{ print $3 }')
    awk -v a="$lx" -v b="$ly" -v x="$tx" -v y="$ty" 'BEGIN { d = (a - x) ^ 2 + (b - y) ^ 2; exit !(a != "" && d <= 0.05 ^ 2) }' ||
      { echo "FAIL: $name: bound's landing ($lx, $ly) is not the true ($tx, $ty)" >&2; failed=1; }
    e=$(flight_col "$row" "e$n")
    echo "$name: CRLB (Cd unknown) at $n frames $sigma m; error $e m = $(awk -v e="$e" -v s="$sigma" 'BEGIN { printf "%.2f", e / s }') x the bound"
  done
done
# The paper's drag-free model on the same high lob, for comparison: the shipped drag model must beat it.
"$BIN/msl-eval" "$DATA/high_lob_s101" --out "$TMP/ballistic" --set trajectory_estimator.motion_model=ballistic \
  >"$TMP/ballistic.log" 2>&1 || fail "ballistic msl-eval failed"
b_row=$(flight_row "$TMP/ballistic.log") d_row=$(flight_row "$TMP/high_lob_s101.log")
b_last=$(flight_col "$b_row" elast) d_last=$(flight_col "$d_row" elast)
echo "high_lob_s101 drag-free (paper eq. 7): $b_row"
awk -v b="$b_last" -v d="$d_last" 'BEGIN { exit !(b == "-" || (d != "-" && 3 * d <= b)) }' ||
  { echo "FAIL: drag model @last $d_last m not 3x better than drag-free $b_last m" >&2; failed=1; }
((failed == 0)) || exit 1
echo "PASS: foreign datasets meet issue 12's acceptance with the shipped defaults"
