#!/usr/bin/env bash
# The player starts only once its readers have matched it too, not only once it has matched them: a
# best-effort reader whose participant loses the player's writer announcements for 1.5 s (msl_slow_reader)
# still receives every image of the recording (before the fix: 31 of 90). A reader that cannot confirm it (no ros_discovery_info reader, a
# plain DDS program) is waited for confirm_timeout_s, named in a warning, and then played to.
# usage: slow_discovery.sh BIN DOMAIN
source "$(dirname "$0")/common.sh"
bin=$1 domain=$2
work=$(mktemp -d)
trap 'cleanup_pids ${rec_pid:-} ${reader_pid:-}; rm -rf "$work"' EXIT

"$bin/msl_recorder" --set output="$work/a.mcap" --set node.domain_id="$domain" \
  --set 'topics=[/diagnostics, /camera/image_raw, /robot/imu, /robot/joint_states]' >"$work/rec.out" \
  2>"$work/rec.err" &
rec_pid=$!
wait_for_line "$work/rec.err" "recording to" 10 || fail "recorder did not start"
"$bin/msl_rec_test_pub" --set node.domain_id="$domain" --set duration_s=3 --set width=64 --set height=48 \
  >"$work/pub.out" || fail "publisher failed"
sleep 0.5
stop_recorder "$work/rec.err"
images=$(written_in "$work/rec.out" /camera/image_raw)
[ -n "$images" ] && [ "$images" -gt 60 ] || fail "recorded ${images:-no} images"
# The publisher's node announces /diagnostics first, so it is the recording's first channel and the player's
# first writer: the reader's delay holds back the image writer's announcement, whichever side of Fast DDS's
# matching the discovery callback is on.
"$bin/msl-export" "$work/a.mcap" --list >"$work/list.out" || fail "msl-export --list: $(cat "$work/list.out")"

# play GRAPH DELAY_S NAME [PLAYER ARGS]: a slow reader, then the player; sets $received.
play() {
  local graph=$1 delay=$2 name=$3
  shift 3
  "$bin/msl_slow_reader" --set node.domain_id="$domain" --set graph="$graph" --set delay_s="$delay" \
    >"$work/$name.reader" 2>&1 &
  reader_pid=$!
  wait_for_line "$work/$name.reader" "slow_reader: ready" 10 || fail "$name: the slow reader did not start"
  local rc=0
  "$bin/msl_player" --set input="$work/a.mcap" --set node.domain_id="$domain" --set wait_for_subscribers=1 \
    --set 'topics=[/diagnostics, /camera/image_raw]' "$@" >"$work/$name.out" 2>"$work/$name.err" || rc=$?
  [ "$rc" -eq 0 ] || fail "$name: player exit $rc: $(tail -3 "$work/$name.err")"
  rc=0
  wait "$reader_pid" || rc=$?
  reader_pid=
  [ "$rc" -eq 0 ] || fail "$name: slow reader exit $rc: $(cat "$work/$name.reader")"
  grep -q "dropped [1-9]" "$work/$name.reader" || fail "$name: no announcement of the player's writers was lost"
  received=$(awk '$2 == "received" {print $3}' "$work/$name.reader")
  echo "$name: $images images recorded, $(count_in "$work/$name.out" /camera/image_raw) played, $received received"
}

play true 1.5 ros_reader
[ "$received" = "$images" ] || fail "a reader that discovered the player 1.5 s late got $received of $images images"
grep -q "did not confirm" "$work/ros_reader.err" && fail "the ROS reader confirmed, yet: $(cat "$work/ros_reader.err")"

play false 1.0 plain_reader --set confirm_timeout_s=4
grep -q "1 participant.*did not confirm" "$work/plain_reader.err" \
  || fail "no warning for a reader that cannot confirm: $(cat "$work/plain_reader.err")"
[ "$received" = "$images" ] || fail "plain reader: $received of $images images after the confirmation timeout"
echo "PASS: slow discovery"
