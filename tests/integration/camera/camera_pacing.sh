#!/usr/bin/env bash
# The camera driver paces a source at its own rate: a synthetic camera at 10 fps and at 60 fps (scenarios
# here) is published at 10 and 60 frames per second of wall time (median arrival interval within 15 % of the
# frame period), every frame, none dropped (the scenario starts 2 s after the driver, as sim.yaml gives a
# start margin: frames due while it still starts up would be dropped, as a camera drops them).
# usage: camera_pacing.sh BIN CONFIG_DIR DOMAIN
source "$(dirname "$0")/../lib.sh"
bin=$1 config=$2 domain=$3
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'cleanup_pids ${lis_pid:-}; rm -rf "$work"' EXIT
for fps in 10 60; do
  scenario=$here/data/camera_${fps}fps.yaml
  frames=$(awk -v f="$fps" '$1 == "duration_s:" { printf "%d", $2 * f + 1e-9 }' "$scenario")
  "$bin/msl_test_image_listener" --set node.domain_id="$domain" --set expect="$frames" --set timeout_s=30 \
    --set idle_timeout_s=3 --set print_arrival=true >"$work/lis$fps.out" 2>"$work/lis$fps.err" &
  lis_pid=$!
  wait_for_line "$work/lis$fps.err" "running" 10 || fail "listener did not start"
  "$bin/msl_camera_driver" --config "$config/camera_driver.yaml" --set node.domain_id="$domain" \
    --set synthetic.scenario="$scenario" --set wait_for_subscribers=1 --set exit_at_end=true --set time_zero_delay_s=2 \
    >"$work/drv$fps.out" 2>"$work/drv$fps.err" || fail "$fps fps: driver: $(tail -3 "$work/drv$fps.err")"
  wait "$lis_pid" || true
  lis_pid=
  # arrival <stamp> <reception ns>: intervals between consecutive arrivals.
  stats=$(awk '$1 == "arrival" { if (n++) d[n - 1] = ($3 - prev) / 1e6; prev = $3 }
    END { m = n - 1; for (i = 1; i <= m; i++) for (j = i + 1; j <= m; j++) if (d[j] < d[i]) { t = d[i]; d[i] = d[j]; d[j] = t }
          printf "%d %.2f", n, (m > 0 ? d[int((m + 1) / 2)] : 0) }' "$work/lis$fps.out")
  received=${stats% *} median_ms=${stats#* }
  dropped=$(sed -nE 's/.*dropped ([0-9]+).*/\1/p' "$work/drv$fps.out")
  period_ms=$(awk -v f="$fps" 'BEGIN { printf "%.2f", 1000 / f }')
  echo "$fps fps: $received/$frames frames, median interval ${median_ms} ms (period ${period_ms} ms), dropped $dropped"
  [ "$received" -eq "$frames" ] || fail "$fps fps: received $received of $frames frames"
  [ "$dropped" = 0 ] || fail "$fps fps: the driver dropped $dropped frames"
  awk -v m="$median_ms" -v p="$period_ms" 'BEGIN { d = m - p; if (d < 0) d = -d; exit !(d <= 0.15 * p) }' ||
    fail "$fps fps: frames arrive every $median_ms ms, not every $period_ms ms"
done
echo "PASS: the camera driver paces at the source's rate"
