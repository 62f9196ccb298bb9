#!/usr/bin/env bash
# kill -9 of each component in turn, in the middle of the second of six flights of the sim deployment
# (data/kick_series.yaml, a kick every 4.5 s; the next one 4 s after the kill): the launcher respawns it and removes the shared-memory segments
# it left; every flight after it is tracked with the usual accuracy: a track within 5 frames of the first
# detection, no false track, landing error <= 0.15 m at 20 frames and <= 0.05 m on the last frame (the e2e
# limits) and at 10 frames <= 2 x CRLB or, where the run without a kill (first) already misses that, <= 1.5 x
# its error; the recording holds every topic (a killed recorder's file is readable up to its last flush and
# the respawned one writes the next file); no zombie segment is left in /dev/shm. Prints the time from the
# kill to the image stamp of the first track started after it.
# usage: kill_components.sh BIN SOURCE_DIR DOMAIN_ID
source "$(dirname "$0")/../lib.sh"
source "$(dirname "$0")/../flight_table.sh"
BIN=$1 SRC=$2 DOMAIN=$3
TMP=$(mktemp -d)
trap 'cleanup_pids ${launch_pid:-}; [ -n "${KEEP:-}" ] || rm -rf "$TMP"' EXIT
sim=$SRC/config/deployments/sim.yaml
scenario=$SRC/tests/integration/faults/data/kick_series.yaml
# sim.yaml reads config/scenarios/<SCENARIO>.yaml: this one lives with the test.
scenario_var=../../tests/integration/faults/data/kick_series
# The camera prerenders the 18 s scenario (about 5 s under load) before its first frame.
margin_s=8 kill_at_s=5.3 first_judged=3 flights=6
crlb=$("$BIN/msl_landing_crlb" "$scenario" --frames 10 | awk '$1 == "crlb_landing_sigma_m" { print $2, $3 }')

# Zombie segments: "_el" lock files nobody holds (what the launcher removes).
zombies() {
  for f in /dev/shm/fastrtps_*_el; do
    [ -e "$f" ] || continue
    flock -n "$f" true 2>/dev/null && echo "$f"
  done | sort
}
zombies >"$TMP/zombies_before"

for victim in none ${VICTIMS:-camera_driver ball_detector nav_fuser trajectory_estimator recorder}; do
  rec=$TMP/$victim.mcap
  launched_ns=$(date +%s%N)
  timeout 90 "$BIN/msl-launch" "$sim" --set SCENARIO=$scenario_var --set domain_id="$DOMAIN" \
    --set START_MARGIN_S=$margin_s --set RECORDING="$rec" --no-color >"$TMP/$victim.log" 2>&1 &
  launch_pid=$!
  kill_ns=$((launched_ns + (margin_s * 1000 + ${kill_at_s%.*} * 1000 + ${kill_at_s#*.} * 100) * 1000000))
  if [ "$victim" = none ]; then
    wait "$launch_pid" || { tail -30 "$TMP/none.log"; fail "the run without a kill failed"; }
    launch_pid=
    for ((f = 1; f <= flights; ++f)); do
      row=$(flight_row "$TMP/none.log" "$f")
      baseline_e10[f]=$(flight_col "$row" e10)
      echo "no kill: flight $f track $(flight_col "$row" track) after $(flight_col "$row" frames) frames, errors ${baseline_e10[f]} / $(flight_col "$row" e20) / $(flight_col "$row" elast) m"
    done
    continue
  fi
  while (($(date +%s%N) < kill_ns)); do sleep 0.02; done
  pid=$(pgrep -f "/msl_$victim .*node.domain_id=$DOMAIN" | awk 'NR == 1')
  [ -n "$pid" ] || fail "$victim: no process to kill: $(tail -5 "$TMP/$victim.log")"
  kill_ns=$(date +%s%N)
  kill -9 "$pid"
  wait "$launch_pid" || { tail -30 "$TMP/$victim.log"; fail "$victim: the deployment failed after the kill"; }
  launch_pid=
  log=$TMP/$victim.log
  grep -q "$victim: killed by SIGKILL after .* s; respawn 1 of 3" "$log" ||
    fail "$victim: no respawn after the kill: $(grep -F "$victim" "$log" | tail -5)"
  removed=$(sed -n "s/.*$victim: removed \([0-9]*\) shared-memory segments\{0,1\} it left.*/\1/p" "$log")

  # Every flight after the one the kill hit, judged as e2e judges flight 1.
  for ((f = first_judged; f <= flights; ++f)); do
    row=$(flight_row "$log" "$f")
    [ -n "$row" ] || fail "$victim: no row for flight $f: $(grep sim_report "$log" | tail -8)"
    track=$(flight_col "$row" track) frames=$(flight_col "$row" frames)
    e10=$(flight_col "$row" e10) e20=$(flight_col "$row" e20) elast=$(flight_col "$row" elast)
    false_tracks=$(flight_col "$row" false)
    limit10=$(awk -v k="$f" -v b="${baseline_e10[f]}" '$1 == k { l = 2 * $2; if (b + 0 > l) l = 1.5 * b; printf "%.4f", l }' <<<"$crlb")
    echo "$victim killed: flight $f track $track after $frames frames, errors $e10 / $e20 / $elast m (limit @10f $limit10), false $false_tracks"
    if ! [[ "$track" =~ ^[0-9]+$ ]]; then
      grep -E "msl-launch\].*$victim|ball_detector: processed|trajectory_estimator\] .*frames|camera_driver: published" "$log" >&2 || true
      fail "$victim: flight $f has no track"
    fi
    awk -v n="$frames" -v a="$e10" -v la="$limit10" -v b="$e20" -v c="$elast" -v x="$false_tracks" \
      'BEGIN { exit !(n <= 5 && a <= la && b <= 0.15 && c <= 0.05 && x == 0) }' ||
      fail "$victim: flight $f misses the limits"
  done

  # The recording: every file readable; a killed recorder's file ends unclosed and the next one is closed.
  files=("$rec")
  [ "$victim" = recorder ] && files+=("${rec%.mcap}_1.mcap")
  : >"$TMP/tracks.csv"
  for file in "${files[@]}"; do
    "$BIN/msl-export" "$file" --list >"$TMP/list" 2>&1 || fail "$victim: msl-export cannot read $file: $(cat "$TMP/list")"
    for topic in /ball/tracks /odom /robot/imu /ball/candidates; do
      n=$(awk -v t="$topic" '$1 == t { print $NF }' "$TMP/list")
      ((${n:-0} > 0)) || fail "$victim: $file has no $topic: $(cat "$TMP/list")"
    done
    "$BIN/msl-export" "$file" --topic /ball/tracks --csv "$TMP/part.csv" >/dev/null 2>&1 || fail "$victim: no tracks csv"
    grep -v '^#' "$TMP/part.csv" >>"$TMP/tracks.csv" || true
  done
  if [ "$victim" = recorder ]; then
    "$BIN/msl-export" "$rec" --list | grep -q "status: not closed" || fail "recorder: the killed file should be unclosed"
    "$BIN/msl-export" "${files[1]}" --list | grep -q "status: not closed" && fail "recorder: the respawned file is not closed"
  fi
  # The first track started after the kill (the track of the flight it hit may go on a frame or two on
  # the poses already fused, or coast).
  first_track_ns=$(sort -t, -k1,1n "$TMP/tracks.csv" | awk -F, -v k="$kill_ns" '
    $1 <= k { seen[$2] = 1; next }
    !found && $3 != "lost" && !($2 in seen) { print $1; found = 1 }')
  [ -n "$first_track_ns" ] || fail "$victim: no track after the kill"
  echo "RESULT $victim: kill -9 -> first new track $(( (first_track_ns - kill_ns) / 1000000 )) ms (image stamp; the next kick is 4 s after the kill), shared-memory segments removed ${removed:-0}"
done

zombies >"$TMP/zombies_after"
left=$(comm -13 "$TMP/zombies_before" "$TMP/zombies_after")
[ -z "$left" ] || fail "zombie shared-memory segments left: $left"
echo "PASS: each component killed mid-flight was respawned and the flights after it tracked; no zombie segment left"
