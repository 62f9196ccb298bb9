#!/usr/bin/env bash
# CPU starvation: two busy processes (one per core, the same priority as ours) for 10 s during flights 2 and 3
# of the six-kick sim run (data/kick_series.yaml). Asserts: no process of the deployment crashes or is
# respawned; queues stay bounded (no process's RSS grows by more than 48 MB while starved: a few 0.9 MB
# images per reader history); every frame the camera published is either processed by the detector or
# counted missed on its /diagnostics (frames_missed), and the camera counts what it could not render in time
# (frames_dropped); tracking resumes: flights 5 and 6 (5 s after the load ends) meet the e2e limits.
# Prints the counters and the RSS of each process before, during and after.
# usage: cpu_starvation.sh BIN SOURCE_DIR DOMAIN_ID
source "$(dirname "$0")/../lib.sh"
BIN=$1 SRC=$2 DOMAIN=$3
TMP=$(mktemp -d)
trap 'cleanup_pids ${launch_pid:-} ${burners:-}; [ -n "${KEEP:-}" ] || rm -rf "$TMP"' EXIT
sim=$SRC/config/deployments/sim.yaml
scenario_var=../../tests/integration/faults/data/kick_series
margin_s=8 load_from_s=4 load_s=10 flights=6 first_judged=5

# name rss_kb of every process of this run.
rss() {
  for pid in $(pgrep -f "node.domain_id=$DOMAIN( |$)"); do
    awk -v p="$pid" '/^Name:/ { n = $2 } /^VmRSS:/ { r = $2 } END { if (n != "") print n, p, r }' \
      "/proc/$pid/status" 2>/dev/null || true
  done
}

launched_ns=$(date +%s%N)
timeout 120 "$BIN/msl-launch" "$sim" --set SCENARIO=$scenario_var --set domain_id="$DOMAIN" \
  --set START_MARGIN_S=$margin_s --set RECORDING="$TMP/run.mcap" --no-color >"$TMP/run.log" 2>&1 &
launch_pid=$!
load_ns=$((launched_ns + (margin_s + load_from_s) * 1000000000))
while (($(date +%s%N) < load_ns - 1000000000)); do sleep 0.1; done
rss >"$TMP/rss_before"
while (($(date +%s%N) < load_ns)); do sleep 0.02; done
burners=
for _ in 1 2; do
  timeout "$load_s" sh -c 'while :; do :; done' &
  burners="$burners $!"
done
echo "loading both cores for $load_s s"
: >"$TMP/rss_during"
for ((i = 0; i < load_s * 2 + 4; ++i)); do
  rss >>"$TMP/rss_during"
  sleep 0.5
done
wait $burners 2>/dev/null || true
burners=
rss >"$TMP/rss_after"
wait "$launch_pid" || { tail -40 "$TMP/run.log"; fail "the deployment failed under CPU load"; }
launch_pid=
log=$TMP/run.log

if grep -E "msl-launch\].*(killed by|exited with code|respawn)" "$log"; then fail "a process crashed or was respawned"; fi
echo "process: RSS before / max while loaded / after [MB]"
awk '
  FILENAME ~ /before/ { b[$1] = $3 } FILENAME ~ /during/ { if ($3 > d[$1]) d[$1] = $3 } FILENAME ~ /after/ { a[$1] = $3 }
  END { bad = 0
    for (n in b) { g = (d[n] - b[n]) / 1024
      printf "  %-26s %7.1f %7.1f %7.1f  (+%.1f)\n", n, b[n] / 1024, d[n] / 1024, a[n] / 1024, g
      if (g > 48) bad = 1 }
    exit bad }' "$TMP/rss_before" "$TMP/rss_during" "$TMP/rss_after" || fail "memory grew under load (more than 48 MB)"

published=$(sed -nE 's/.*camera_driver: published ([0-9]+) frames, dropped ([0-9]+).*/\1/p' "$log")
camera_dropped=$(sed -nE 's/.*camera_driver: published ([0-9]+) frames, dropped ([0-9]+).*/\2/p' "$log")
read -r processed missed <<<"$(sed -nE 's/.*ball_detector: processed ([0-9]+) frames.*frames missed ([0-9]+).*/\1 \2/p' "$log")"
echo "RESULT camera published $published frames, dropped $camera_dropped (rendered late); detector processed $processed, counted $missed missed"
[ -n "$published" ] && [ -n "$processed" ] || fail "no camera or detector summary: $(grep -E 'camera_driver:|ball_detector:' "$log")"
# The detector matched before the first frame (time zero is 8 s after the launch), so each frame of the
# scenario was processed or counted missed by it (a frame the camera dropped is missed downstream too).
awk -v p="$published" -v c="$camera_dropped" -v r="$processed" -v m="$missed" \
  'BEGIN { d = p + c - r - m; exit !(d >= -1 && d <= 1) }' ||
  fail "frames unaccounted for: published $published + dropped $camera_dropped vs processed $processed + missed $missed"

for ((f = 1; f <= flights; ++f)); do
  row=$(flight_row "$log" "$f")
  [ -n "$row" ] || fail "no row for flight $f: $(grep sim_report "$log" | tail -8)"
  track=$(flight_col "$row" track) frames=$(flight_col "$row" frames)
  e20=$(flight_col "$row" e20) elast=$(flight_col "$row" elast) false_tracks=$(flight_col "$row" false)
  when="after the load"
  ((f < first_judged)) && when="before or under the load (not judged)"
  echo "RESULT $when: flight $f track $track after $frames frames, errors $e20 / $elast m (20 frames / last), false $false_tracks"
  ((f < first_judged)) && continue
  [[ "$track" =~ ^[0-9]+$ ]] || fail "flight $f: no track after the load"
  awk -v n="$frames" -v b="$e20" -v c="$elast" -v x="$false_tracks" \
    'BEGIN { exit !(n <= 5 && b <= 0.15 && c <= 0.05 && x == 0) }' || fail "flight $f misses the limits"
done
echo "PASS: 10 s of CPU starvation: no crash, bounded memory, every frame accounted for, tracking resumed"
