#!/usr/bin/env bash
# Compressed recordings: msl_recorder with compression=zstd and compression=lz4 records the test publisher's
# camera (30 fps 640x480), IMU (200 Hz) and joints (100 Hz); every message is in the file (recorder counters,
# our reader via msl-export --list) and @mcap/core reads both files, indexed and streaming, decompressing the
# chunks itself (@foxglove/wasm-zstd, @foxglove/wasm-lz4) and comparing every decoded field with what was
# published. An uncompressed recording of the same load gives the size the ratio is printed against.
# usage: compressed.sh BIN DOMAIN TESTS_DIR [DURATION_S]
source "$(dirname "$0")/common.sh"
bin=$1 domain=$2 tests=$3 duration=${4:-3}
work=$(mktemp -d)
trap 'cleanup_pids ${rec_pid:-}; rm -rf "$work"' EXIT
topics=(/camera/image_raw /robot/imu /robot/joint_states)

for compression in none zstd lz4; do
  out="$work/$compression.mcap"
  "$bin/msl_recorder" --set output="$out" --set node.domain_id="$domain" --set compression="$compression" \
    --set 'topics=[/camera/image_raw, /robot/imu, /robot/joint_states]' >"$work/rec.out" 2>"$work/rec.err" &
  rec_pid=$!
  wait_for_line "$work/rec.err" "recording to" 10 || fail "$compression: recorder did not start: $(cat "$work/rec.err")"
  "$bin/msl_rec_test_pub" --set node.domain_id="$domain" --set duration_s="$duration" >"$work/pub.out" \
    || fail "$compression: publisher failed: $(cat "$work/pub.out")"
  sleep 1
  stop_recorder "$work/rec.err" "$compression"
  "$bin/msl-export" "$out" --list >"$work/list.out" || fail "$compression: msl-export --list: $(cat "$work/list.out")"
  grep -q "status: closed" "$work/list.out" || fail "$compression: file not closed: $(cat "$work/list.out")"
  expect=()
  for topic in "${topics[@]}"; do
    published=$(count_in "$work/pub.out" "$topic")
    written=$(written_in "$work/rec.out" "$topic")
    in_file=$(count_in "$work/list.out" "$topic")
    echo "$compression: $topic published $published, written $written, our reader $in_file"
    [ -n "$published" ] && [ "$published" -gt 0 ] || fail "$compression: nothing published on $topic"
    [ "$written" = "$published" ] || fail "$compression: $topic written $written != published $published"
    [ "$in_file" = "$published" ] || fail "$compression: $topic our reader $in_file != published $published"
    expect+=(--expect "$topic=$published")
  done
  for mode in indexed stream; do
    bash "$tests/mcap_verify/run.sh" "$tests" "$out" --mode "$mode" --test-topics --compression "$compression" \
      "${expect[@]}" >"$work/verify.out" 2>&1 || { cat "$work/verify.out"; fail "$compression: @mcap/core $mode failed"; }
    echo "$compression: @mcap/core $mode: $(grep -E '^verify: (chunks|OK)' "$work/verify.out" | tr '\n' ' ')"
  done
  size=$(stat -c %s "$out")
  echo "$compression: file $size bytes"
  eval "size_$compression=$size"
done
# shellcheck disable=SC2154
for c in zstd lz4; do
  s=$(eval echo "\$size_$c")
  echo "$c: $(awk -v a="$s" -v b="$size_none" 'BEGIN {printf "%.3f", a / b}') of the uncompressed size"
  [ "$s" -lt "$size_none" ] || fail "$c file ($s bytes) not smaller than the uncompressed one ($size_none)"
done
echo "PASS: recorder compressed"
