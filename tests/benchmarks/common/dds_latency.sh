#!/usr/bin/env bash
# One-host DDS latency between two real processes (stamp at publish -> receipt, same clock), p50/p99.
# usage: dds_latency.sh BIN [TRANSPORT]   (not a test: it prints figures and judges nothing)
set -euo pipefail
bin=${1:?usage: dds_latency.sh BIN [TRANSPORT]} transport=${2:-default}
run() {
  local label=$1 bytes=$2 rate=$3 seconds=$4 domain=$5
  local sub_out
  sub_out=$(mktemp)
  "$bin/msl_probe_sub" --set node.transport="$transport" --set node.domain_id="$domain" --set timeout_s=60 \
    --set idle_timeout_s=2 --set skip_first_s=1 >"$sub_out" 2>/dev/null &
  local sub=$!
  "$bin/msl_probe_pub" --set node.transport="$transport" --set node.domain_id="$domain" --set rate_hz="$rate" \
    --set duration_s="$seconds" --set payload_bytes="$bytes" >/dev/null 2>&1
  wait "$sub" || true
  printf '%-34s %s\n' "$label ($transport):" "$(sed 's/^probe_sub: //' "$sub_out")"
  rm -f "$sub_out"
}
run "small message (0-byte Image, 100 Hz)" 0 100 10 91
run "921,600-byte image (30 Hz)" -1 30 10 92
