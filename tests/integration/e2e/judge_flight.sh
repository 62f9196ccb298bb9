#!/usr/bin/env bash
# Judges the flights of a sim_report output (raw, or inside an msl-launch log) against issue 8's thresholds
# (flight 1, or flights 1..N with flights=N in limits.txt: several balls in flight at once):
#   - a track within 5 frames of the ball's first detection after the kick
#   - landing error at 10 frames after the kick <= 2 x the CRLB landing sigma (msl_landing_crlb, from the true
#     trajectory, camera poses and the detector's pixel noise)
#   - landing error <= 0.15 m at 20 frames and <= 0.05 m on the last frame before impact
#   - no confirmed track other than the ball's during the flight (so one track id for the whole flight: a
#     track that broke, at an occlusion or a bounce, would leave the next one counted here)
# Scenarios may set other limits in limits.txt beside this file.
# usage: judge_flight.sh BIN SCENARIO_YAML REPORT_FILE [LABEL]   exit 0 pass, 1 fail (reasons on stderr)
set -euo pipefail
source "$(dirname "$0")/../flight_table.sh"
bin=$1 scenario=$2 report=$3 label=${4:-$(basename "$2" .yaml)}
name=$(basename "$scenario" .yaml)
track_within=5 e10_limit=2xcrlb e20_limit=0.15 elast_limit=0.05 flights=1
while read -r s_name rest; do
  [ "$s_name" = "$name" ] || continue
  for kv in $rest; do
    case ${kv%%=*} in
      track_within) track_within=${kv#*=} ;;
      e10) e10_limit=${kv#*=} ;;
      e20) e20_limit=${kv#*=} ;;
      elast) elast_limit=${kv#*=} ;;
      flights) flights=${kv#*=} ;;
      *) echo "FAIL: $label: limits.txt: unknown key ${kv%%=*}" >&2; exit 1 ;;
    esac
  done
done < <(grep -v '^#' "$(dirname "$0")/limits.txt")
crlbs=$("$bin/msl_landing_crlb" "$scenario" --frames 10)
problems=()
le() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a != "-" && a + 0 <= b + 0) }'; }
for ((k = 1; k <= flights; k++)); do
  at="$label flight $k"
  row=$(flight_row "$report" "$k")
  [ -n "$row" ] || { problems+=("$at: no row in $report"); continue; }
  from_detection=$(sed -E 's/^\[sim_report\] +//' "$report" |
    awk -v k="$k:" '!done && $1 == "flight" && $2 == k && /first detection/ { print $(NF-3); done = 1 }')
  crlb=$(awk -v k="$k" '$1 == "crlb_landing_sigma_m" && $2 == k { print $3 }' <<<"$crlbs")
  track=$(flight_col "$row" track) e10=$(flight_col "$row" e10) e20=$(flight_col "$row" e20)
  elast=$(flight_col "$row" elast) false_tracks=$(flight_col "$row" false)
  bound=$(awk -v s="${crlb:-0}" 'BEGIN { printf "%.4f", 2 * s }')
  [ "$e10_limit" = 2xcrlb ] || bound=$e10_limit
  echo "$at (ball $(flight_col "$row" ball)): track ${track} ${from_detection:-?} frames after the first detection" \
    "(${track_within}); landing error @10f ${e10} m (2 x CRLB with Cd unknown ${bound} m), @20f ${e20} m" \
    "(${e20_limit}), @last ${elast} m (${elast_limit}); false tracks ${false_tracks}"
  [ "$track" != none ] || problems+=("$at: no track followed the ball")
  [[ "${from_detection:-}" =~ ^[0-9]+$ ]] && ((from_detection >= 1 && from_detection <= track_within)) ||
    problems+=("$at: track ${from_detection:-?} frames after the first detection (limit $track_within)")
  [ -n "$crlb" ] || problems+=("$at: msl_landing_crlb gave no bound")
  le "$e10" "$bound" || problems+=("$at: error @10 frames $e10 m > 2 x CRLB $bound m")
  le "$e20" "$e20_limit" || problems+=("$at: error @20 frames $e20 m > $e20_limit m")
  le "$elast" "$elast_limit" || problems+=("$at: error @last frame $elast m > $elast_limit m")
  [ "$false_tracks" = 0 ] || problems+=("$at: $false_tracks false tracks during the flight")
done
((${#problems[@]} == 0)) && exit 0
for p in "${problems[@]}"; do echo "FAIL: $p" >&2; done
exit 1
