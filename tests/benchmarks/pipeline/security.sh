#!/usr/bin/env bash
# DDS Security cost benchmark: the sim deployment without and with security (Enforce), alternating, with
# msl_pipeline_latency listening (in its own enclave when secured) while a sampler reads the CPU time of
# camera_driver + ball_detector from /proc. Prints image latency (stamp -> /camera/image_raw and
# -> /ball/candidates: the median over the runs of each run's p50 and p99) and CPU per frame (all runs) for
# each mode, and their ratios.
#   tests/benchmarks/pipeline/security.sh build/release/bin [SCENARIO] [RUNS] [DOMAIN]
set -euo pipefail
bin=$(cd "$1" && pwd) scenario=${2:-moving_lob} runs=${3:-3} domain=${4:-78}
src=$(cd "$(dirname "$0")/../../.." && pwd)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
unset ROS_SECURITY_ENABLE ROS_SECURITY_KEYSTORE ROS_SECURITY_STRATEGY ROS_SECURITY_ENCLAVE_OVERRIDE
sim=$src/config/deployments/sim.yaml ks=$out/keystore
"$bin/msl-keystore" enclaves "$ks" "$sim" >/dev/null
"$bin/msl-keystore" enclave "$ks" /pipeline_latency --publish rt/diagnostics --publish ros_discovery_info \
  --subscribe rt/camera/image_raw --subscribe rt/ball/candidates --subscribe rt/ball/tracks \
  --subscribe ros_discovery_info >/dev/null
tck=$(getconf CLK_TCK)

# Sums the last utime + stime seen of each camera_driver / ball_detector process until the launcher exits.
sample_cpu() {
  local launcher=$1 file=$2
  declare -A ticks=()
  while kill -0 "$launcher" 2>/dev/null; do
    for pid in $(pgrep -f '/msl_(camera_driver|ball_detector)( |$)' || true); do
      local t
      t=$(awk '{ print $14 + $15 }' "/proc/$pid/stat" 2>/dev/null) || continue
      ticks[$pid]=$t
    done
    sleep 0.2
  done
  local sum=0
  for t in "${ticks[@]}"; do sum=$((sum + t)); done
  echo "$sum" >"$file"
}

for i in $(seq 1 "$runs"); do
  for mode in off on; do
    env=() set=()
    if [ "$mode" = on ]; then
      env=(ROS_SECURITY_ENABLE=true ROS_SECURITY_KEYSTORE="$ks" ROS_SECURITY_STRATEGY=Enforce)
      set=(--set SECURITY=true --set KEYSTORE="$ks")
    fi
    env "${env[@]}" "$bin/msl_pipeline_latency" --set node.domain_id="$domain" >"$out/lat_$mode$i.out" 2>&1 &
    listener=$!
    # Same start margin both ways: authentication needs the time (README, Security).
    timeout 180 "$bin/msl-launch" "$sim" --set SCENARIO="$scenario" --set domain_id="$domain" \
      --set START_MARGIN_S=15 --set RECORDING="$out/run_$mode$i.mcap" "${set[@]}" --no-color \
      >"$out/run_$mode$i.log" 2>&1 &
    launcher=$!
    sample_cpu "$launcher" "$out/cpu_$mode$i"
    wait "$launcher" || { tail -20 "$out/run_$mode$i.log"; kill "$listener"; exit 1; }
    kill -INT "$listener"
    wait "$listener" || true
    frames=$(sed -n 's/.*camera_driver: published \([0-9]*\) frames.*/\1/p' "$out/run_$mode$i.log")
    echo "run $i, security $mode: $frames frames, camera_driver + ball_detector $(cat "$out/cpu_$mode$i") ticks"
    echo "$frames" >"$out/frames_$mode$i"
  done
done

summary() {
  local mode=$1 stage=$2 col=$3
  cat "$out"/lat_"$mode"*.out | grep -F "$stage " | awk -v c="$col" '{ for (i = 1; i <= NF; ++i) if ($i == c) print $(i + 1) }' |
    sort -g | awk '{ v[NR] = $1 } END { print (NR ? v[int((NR + 1) / 2)] : "nan") }'
}
cpu_ms_per_frame() {
  local mode=$1 ticks=0 frames=0
  for f in "$out"/cpu_"$mode"*; do ticks=$((ticks + $(cat "$f"))); done
  for f in "$out"/frames_"$mode"*; do frames=$((frames + $(cat "$f"))); done
  awk -v t="$ticks" -v f="$frames" -v k="$tck" 'BEGIN { printf "%.2f", f ? 1000 * t / k / f : 0 }'
}
printf '\n%-10s %-26s %-26s %s\n' "security" "stamp -> image p50 / p99" "stamp -> candidates p50/p99" \
  "camera_driver + ball_detector CPU"
declare -A v
for mode in off on; do
  v[${mode}_ip50]=$(summary $mode "stamp -> /camera/image_raw" p50)
  v[${mode}_ip99]=$(summary $mode "stamp -> /camera/image_raw" p99)
  v[${mode}_cp50]=$(summary $mode "stamp -> /ball/candidates" p50)
  v[${mode}_cp99]=$(summary $mode "stamp -> /ball/candidates" p99)
  v[${mode}_cpu]=$(cpu_ms_per_frame $mode)
  printf '%-10s %-26s %-26s %s ms per frame\n' "$mode" "${v[${mode}_ip50]} / ${v[${mode}_ip99]} ms" \
    "${v[${mode}_cp50]} / ${v[${mode}_cp99]} ms" "${v[${mode}_cpu]}"
done
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", (b > 0 ? a / b : 0) }'; }
printf '%-10s %-26s %-26s %s\n' "on / off" \
  "$(ratio "${v[on_ip50]}" "${v[off_ip50]}") / $(ratio "${v[on_ip99]}" "${v[off_ip99]}")" \
  "$(ratio "${v[on_cp50]}" "${v[off_cp50]}") / $(ratio "${v[on_cp99]}" "${v[off_cp99]}")" \
  "$(ratio "${v[on_cpu]}" "${v[off_cpu]}")"
