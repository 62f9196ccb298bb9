#!/usr/bin/env bash
# Nothing lost: camera 640x480 bgr8 at 30 fps, IMU 200 Hz and joints 100 Hz for DURATION seconds into
# msl_recorder; the written counts equal the published counts (recorder's own counters, our reader, and
# @mcap/core's McapIndexedReader with every message decoded from the embedded schema and compared field by
# field). Also reports the recorder's CPU use at this load.
# usage: nothing_lost.sh BIN DOMAIN DURATION_S TESTS_DIR
source "$(dirname "$0")/common.sh"
bin=$1 domain=$2 duration=$3 tests=$4
work=$(mktemp -d)
trap 'cleanup_pids ${rec_pid:-}; rm -rf "$work"' EXIT
"$bin/msl_recorder" --set output="$work/rec.mcap" --set node.domain_id="$domain" \
  --set 'topics=[/camera/image_raw, /robot/imu, /robot/joint_states]' >"$work/rec.out" 2>"$work/rec.err" &
rec_pid=$!
wait_for_line "$work/rec.err" "recording to" 10 || fail "recorder did not start: $(cat "$work/rec.err")"
t0=$(date +%s.%N)
"$bin/msl_rec_test_pub" --set node.domain_id="$domain" --set duration_s="$duration" >"$work/pub.out" \
  || fail "publisher failed: $(cat "$work/pub.out")"
sleep 1
# CPU of the recorder over the run (utime + stime ticks).
read -r -a stat <"/proc/$rec_pid/stat"
t1=$(date +%s.%N)
cpu=$(awk -v u="${stat[13]}" -v s="${stat[14]}" -v hz="$(getconf CLK_TCK)" -v a="$t0" -v b="$t1" \
  'BEGIN {printf "%.1f", 100 * (u + s) / hz / (b - a)}')
stop_recorder "$work/rec.err"
"$bin/msl-export" "$work/rec.mcap" --list >"$work/list.out" || fail "msl-export --list: $(cat "$work/list.out")"
grep -q "status: closed" "$work/list.out" || fail "file not closed: $(cat "$work/list.out")"
expect=()
for topic in /camera/image_raw /robot/imu /robot/joint_states; do
  published=$(count_in "$work/pub.out" "$topic")
  written=$(written_in "$work/rec.out" "$topic")
  in_file=$(count_in "$work/list.out" "$topic")
  echo "$topic: published $published, recorder wrote $written (dropped $(dropped_in "$work/rec.out" "$topic")), file has $in_file"
  [ -n "$published" ] && [ "$published" -gt 0 ] || fail "nothing published on $topic"
  [ "$written" = "$published" ] || fail "$topic: written $written != published $published"
  [ "$in_file" = "$published" ] || fail "$topic: file has $in_file != published $published"
  expect+=(--expect "$topic=$published")
done
bash "$tests/mcap_verify/run.sh" "$tests" "$work/rec.mcap" --mode indexed --rosbag2-metadata --test-topics "${expect[@]}" \
  || fail "independent verification failed"
echo "recorder CPU: ${cpu}% of one core over $(awk -v a="$t0" -v b="$t1" 'BEGIN {printf "%.1f", b - a}') s," \
  "file $(stat -c %s "$work/rec.mcap") bytes"
echo "PASS: recorder nothing lost"
