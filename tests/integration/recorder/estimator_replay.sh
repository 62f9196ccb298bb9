#!/usr/bin/env bash
# Replaying a recording through the estimator reproduces the live tracks. Live (domain D): estimator_feed ->
# msl_trajectory_estimator, the recorder records /ball/candidates, /tf, /camera/camera_info and /ball/tracks.
# Replay (domain D+1): msl_player plays the three inputs at recorded timing into a fresh estimator, a second
# recorder records its /ball/tracks. Both track CSVs (msl-export) are identical from the first live track
# message the recorder caught on.
# usage: estimator_replay.sh BIN DOMAIN ESTIMATOR_CONFIG
source "$(dirname "$0")/common.sh"
bin=$1 domain=$2 config=$3
replay_domain=$((domain + 1))
work=$(mktemp -d)
trap 'cleanup_pids ${rec_pid:-} ${est_pid:-} ${feed_pid:-}; rm -rf "$work"' EXIT
stop() { # pid: SIGINT and wait
  kill -INT "$1"
  wait "$1"
}

"$bin/msl_recorder" --set output="$work/live.mcap" --set node.domain_id="$domain" \
  --set 'topics=[/ball/candidates, /tf, /camera/camera_info, /ball/tracks]' >"$work/rec.out" 2>"$work/rec.err" &
rec_pid=$!
wait_for_line "$work/rec.err" "recording to" 10 || fail "recorder did not start"
# The estimator first, and the recorder on its /ball/tracks before anything flies (under load its discovery
# can take longer than a lob); then the feed, which waits until both read each of its topics.
"$bin/msl_trajectory_estimator" --config "$config" --set node.domain_id="$domain" >"$work/est.out" 2>"$work/est.err" &
est_pid=$!
wait_for_line "$work/rec.err" "recording /ball/tracks " 30 || fail "recorder did not subscribe to /ball/tracks"
"$bin/msl_estimator_feed" --set node.domain_id="$domain" --set subscribers=2 >"$work/feed.out" 2>&1 &
feed_pid=$!
wait "$feed_pid" || fail "live run failed: $(cat "$work/feed.out")"
feed_pid=
sleep 0.5
stop "$est_pid" || fail "estimator exit after SIGINT"
est_pid=
stop "$rec_pid" || fail "recorder exit after SIGINT"
rec_pid=
cat "$work/feed.out"

"$bin/msl_recorder" --set output="$work/replay.mcap" --set node.domain_id="$replay_domain" \
  --set 'topics=[/ball/tracks]' >"$work/rec2.out" 2>"$work/rec2.err" &
rec_pid=$!
"$bin/msl_trajectory_estimator" --config "$config" --set node.domain_id="$replay_domain" \
  >"$work/est2.out" 2>"$work/est2.err" &
est_pid=$!
wait_for_line "$work/rec2.err" "recording to" 10 || fail "recorder did not start"
"$bin/msl_player" --set input="$work/live.mcap" --set node.domain_id="$replay_domain" \
  --set 'topics=[/ball/candidates, /tf, /camera/camera_info]' --set wait_for_subscribers=1 \
  >"$work/play.out" 2>"$work/play.err" || fail "player failed: $(cat "$work/play.err")"
for i in $(seq 50); do grep -q "recording /ball/tracks" "$work/rec2.err" && break; sleep 0.1; done
sleep 0.5
stop "$est_pid" || fail "replay estimator exit after SIGINT"
est_pid=
stop "$rec_pid" || fail "replay recorder exit after SIGINT"
rec_pid=
cat "$work/play.out"

"$bin/msl-export" "$work/live.mcap" --topic /ball/tracks --csv "$work/live.csv" || fail "export of the live tracks"
"$bin/msl-export" "$work/replay.mcap" --topic /ball/tracks --csv "$work/replay.csv" || fail "export of the replay"
first=$(awk -F, 'NR == 2 {print $1}' "$work/live.csv")
[ -n "$first" ] || fail "no live track was recorded"
awk -F, -v f="$first" 'NR == 1 || $1 >= f' "$work/replay.csv" >"$work/replay_from.csv"
live_rows=$(($(wc -l <"$work/live.csv") - 1))
replay_rows=$(($(wc -l <"$work/replay_from.csv") - 1))
echo "live track rows $live_rows, replayed track rows $replay_rows (from stamp $first)"
confirmed=$(awk -F, '$3 == "ekf" || $3 == "ml"' "$work/live.csv" | wc -l)
[ "$confirmed" -gt 0 ] || fail "the live run confirmed no track"
# Track ids count from each estimator's start time: renumbered in order of appearance before the comparison.
renumber() { awk -F, -v OFS=, 'NR == 1 { print; next } { if (!($2 in id)) id[$2] = ++n; $2 = id[$2]; print }' "$1"; }
renumber "$work/live.csv" >"$work/live_n.csv"
renumber "$work/replay_from.csv" >"$work/replay_n.csv"
diff "$work/live_n.csv" "$work/replay_n.csv" >"$work/diff.out" || fail "replayed tracks differ: $(head -20 "$work/diff.out")"
echo "PASS: recorder estimator replay ($confirmed ml/ekf rows identical)"
