#!/usr/bin/env bash
# Soak (a benchmark, not a test): the sim deployment on a scenario that kicks every 4.5 s for MINUTES (the six
# kicks of tests/integration/faults/data/kick_series.yaml, repeated), while a sampler records RSS, CPU time and
# open file descriptors of every process once a second. Prints per process the RSS growth per hour after the
# warm-up (least squares over the samples), of all of it and of its private part (RssAnon, where a leak shows:
# the rest is mapped files and the shared-memory segments of Fast DDS, whose pages a reader maps as it first
# reads from them), the CPU share and the fd range; the frames dropped or missed; and the
# landing errors of every kick (sim_report's flight table) by tenth of the run, to show they do not drift.
#   tests/benchmarks/soak/soak.sh build/release/bin [MINUTES=10] [OUT_DIR] [DOMAIN=58]
# (ctest -R soak_smoke runs it for half a minute.)
# OUT_DIR keeps samples.csv (t_s,name,pid,rss_kb,cpu_ticks,fds,anon_kb,shmem_kb), flights.txt, launch.log and the recording.
set -euo pipefail
BIN=$(cd "$1" && pwd)
MINUTES=${2:-10}
SRC=$(cd "$(dirname "$0")/../../.." && pwd)
OUT=${3:-$(mktemp -d /tmp/msl-soak.XXXXXX)}
DOMAIN=${4:-58}
WARMUP_S=${WARMUP_S:-120}
mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd)
source "$SRC/tests/integration/flight_table.sh"

# The scenario: kick_series' header with its robot description made absolute, and kicks every 4.5 s.
base=$SRC/tests/integration/faults/data/kick_series.yaml
duration_s=$(awk -v m="$MINUTES" 'BEGIN { printf "%d", m * 60 + 3 }')
scenario=$OUT/soak_kicks.yaml
{
  sed -n '/^kicks:/q; p' "$base" |
    sed -E "s|^duration_s: .*|duration_s: $duration_s|; s|^robot_description: (.*)|robot_description: $SRC/tests/integration/faults/data/\1|; s|^name: .*|name: soak_kicks|"
  echo "kicks:"
  awk -v d="$duration_s" '
    /^  - \{time_s:/ { match($0, /time_s: [0-9.]+/); t[n] = substr($0, RSTART + 8, RLENGTH - 8) + 0; rest[n++] = substr($0, RSTART + RLENGTH) }
    END { period = 27.0
      for (r = 0; ; ++r) for (i = 0; i < n; ++i) { tt = t[i] + r * period; if (tt > d - 3) exit; printf "  - {time_s: %.1f%s\n", tt, rest[i] } }' "$base"
  sed -n '/^robot:/,$p' "$base"
} >"$scenario"
kicks=$(grep -c '^  - {time_s:' "$scenario")
scenario_var=$(realpath --relative-to="$SRC/config/scenarios" "${scenario%.yaml}")
echo "soak: $MINUTES min, $kicks kicks, domain $DOMAIN, output $OUT"

"$BIN/msl-launch" "$SRC/config/deployments/sim.yaml" --set SCENARIO="$scenario_var" --set domain_id="$DOMAIN" \
  --set START_MARGIN_S=8 --set RECORDING="$OUT/soak.mcap" --no-color >"$OUT/launch.log" 2>&1 &
launch_pid=$!
trap 'kill -INT $launch_pid 2>/dev/null || true' INT TERM
start=$(date +%s)
echo "t_s,name,pid,rss_kb,cpu_ticks,fds,anon_kb,shmem_kb" >"$OUT/samples.csv"
while kill -0 "$launch_pid" 2>/dev/null; do
  t=$(($(date +%s) - start))
  for pid in $(pgrep -f "node.domain_id=$DOMAIN( |$)" || true); do
    [ -r "/proc/$pid/stat" ] || continue
    name=$(awk '/^Name:/ { print $2 }' "/proc/$pid/status" 2>/dev/null) || continue
    read -r rss anon shmem < <(awk '/^VmRSS:/ { r = $2 } /^RssAnon:/ { a = $2 } /^RssShmem:/ { s = $2 }
      END { print r, a, s }' "/proc/$pid/status" 2>/dev/null) || continue
    # utime + stime: fields 14 and 15, after the ")" that ends the command name.
    ticks=$(sed -E 's/^.*\) //' "/proc/$pid/stat" 2>/dev/null | awk '{ print $12 + $13 }') || continue
    # A process that ends between these reads fails find: under pipefail that must skip it, not end the soak.
    fds=$(find "/proc/$pid/fd" -mindepth 1 -maxdepth 1 2>/dev/null | wc -l) || continue
    [ -n "$name" ] && [ -n "$rss" ] && echo "$t,$name,$pid,$rss,$ticks,$fds,$anon,$shmem" >>"$OUT/samples.csv"
  done
  sleep 1
done
wait "$launch_pid" && status=0 || status=$?
elapsed=$(($(date +%s) - start))
echo "soak: the deployment ended with status $status after $elapsed s"

echo
echo "process (pid): RSS after warm-up -> end [MB], growth [MB/h] (least squares from ${WARMUP_S} s); the same of its"
echo "private part (RssAnon); shared memory at the end [MB]; CPU [% of a core]; fds min-max"
hz=$(getconf CLK_TCK)
awk -F, -v w="$WARMUP_S" -v hz="$hz" 'NR > 1 {
    k = $2 " (" $3 ")"
    if (!(k in first_t)) { first_t[k] = $1; first_c[k] = $5; fmin[k] = $6 }
    last_t[k] = $1; last_c[k] = $5; last_r[k] = $4; last_a[k] = $7; last_s[k] = $8
    if ($6 < fmin[k]) fmin[k] = $6; if ($6 > fmax[k]) fmax[k] = $6
    if ($1 >= w) {
      n[k]++; sx[k] += $1; sxx[k] += $1 * $1; sy[k] += $4; sxy[k] += $1 * $4; sa[k] += $7; sxa[k] += $1 * $7
      if (!(k in warm_r)) { warm_r[k] = $4; warm_a[k] = $7 }
    }
  }
  function slope(k, sy_, sxy_) {
    return (n[k] > 2) ? (n[k] * sxy_ - sx[k] * sy_) / (n[k] * sxx[k] - sx[k] * sx[k]) * 3600 / 1024 : 0
  }
  END { for (k in first_t) {
      span = last_t[k] - first_t[k]
      cpu = span > 0 ? 100 * (last_c[k] - first_c[k]) / hz / span : 0
      printf "  %-26s %6.1f -> %6.1f %+7.2f   private %6.1f -> %6.1f %+7.2f   shared %6.1f   %5.1f   %d-%d\n", k,
             warm_r[k] / 1024, last_r[k] / 1024, slope(k, sy[k], sxy[k]), warm_a[k] / 1024, last_a[k] / 1024,
             slope(k, sa[k], sxa[k]), last_s[k] / 1024, cpu, fmin[k], fmax[k] } }' "$OUT/samples.csv" | sort

echo
grep -E "camera_driver: published|ball_detector: processed|trajectory_estimator\].*frames .* processed|recorder\].*(wrote|messages)" \
  "$OUT/launch.log" | sed -E 's/^\[[a-z_]+\] +//' || true

# The flight table, then its errors by tenth of the run (kick order = time order).
sed -E 's/^\[sim_report\] +//' "$OUT/launch.log" | awk '$1 ~ /^[0-9]+$/ && $2 ~ /^[0-9.]+$/' >"$OUT/flights.txt" || true
flights=$(wc -l <"$OUT/flights.txt")
echo
echo "flights judged: $flights of $kicks kicks; landing error by tenth of the run (mean / max [m], tracked/flights):"
for ((f = 1; f <= flights; ++f)); do
  row=$(flight_row "$OUT/flights.txt" "$f")
  echo "$f $(flight_col "$row" track) $(flight_col "$row" e20) $(flight_col "$row" elast) $(flight_col "$row" false)"
done | awk -v n="$flights" '
  { b = int(($1 - 1) * 10 / n); total[b]++; if ($2 ~ /^[0-9]+$/) { tracked[b]++; s20[b] += $3; m20[b] = $3 > m20[b] ? $3 : m20[b]; sl[b] += $4; ml[b] = $4 > ml[b] ? $4 : ml[b] } fa[b] += $5 }
  END { printf "  %-6s %-14s %-20s %-20s %s\n", "tenth", "tracked", "error @20 frames", "error last frame", "false tracks"
    for (b = 0; b < 10; ++b) if (total[b]) printf "  %-6d %3d/%-10d %.3f / %-12.3f %.3f / %-12.3f %d\n", b + 1, tracked[b], total[b],
      tracked[b] ? s20[b] / tracked[b] : 0, m20[b], tracked[b] ? sl[b] / tracked[b] : 0, ml[b], fa[b] }'
exit "$status"
