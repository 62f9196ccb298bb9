#!/usr/bin/env bash
# config/deployments/replay.yaml on a recording of sim.yaml made with the camera images (the documented
# `--set RECORD_EXCLUDE=`), given the robot description sim.yaml wrote: it ends by itself at the end of the
# recording, and the /ball/tracks it recomputes are the live run's (the same frames, ids and phases; impact
# points within 1 cm at every frame).
# usage: replay.sh BIN SOURCE_DIR DOMAIN
source "$(dirname "$0")/../lib.sh"
bin=$1 src=$2 domain=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
rc=0
timeout 120 "$bin/msl-launch" "$src/config/deployments/sim.yaml" --no-color --set SCENARIO=keeper_lob \
  --set domain_id="$domain" --set RECORD_EXCLUDE= --set RECORDING="$work/sim.mcap" \
  --set ROBOT_FILE="$work/robot.yaml" --set log_dir="$work/simlog" >"$work/sim.out" 2>&1 || rc=$?
[ "$rc" -eq 0 ] || fail "sim.yaml: exit $rc: $(tail -5 "$work/sim.out")"
grep -q "recorder: /camera/image_raw received [1-9]" "$work/sim.out" || fail "sim.yaml recorded no images"
rc=0
timeout 120 "$bin/msl-launch" "$src/config/deployments/replay.yaml" --no-color --set domain_id="$((domain + 1))" \
  --set RECORDING="$work/sim.mcap" --set ROBOT="$work/robot.yaml" --set REPLAY_RECORDING="$work/replay.mcap" \
  --set log_dir="$work/replaylog" >"$work/replay.out" 2>&1 || rc=$?
tail -9 "$work/replay.out"
[ "$rc" -eq 0 ] || fail "replay.yaml: exit $rc"
grep -q "required process player ended (exit code 0)" "$work/replay.out" || fail "the replay did not end with the recording"
"$bin/msl-export" "$work/sim.mcap" --topic /ball/tracks --csv "$work/live.csv" >/dev/null || fail "export live"
"$bin/msl-export" "$work/replay.mcap" --topic /ball/tracks --csv "$work/replay.csv" >/dev/null || fail "export replay"
# Track ids count from each estimator's start time: tracks are compared by their order of appearance.
awk -F, '
  /^#/ { next }
  FILENAME == ARGV[1] {
    if (!($2 in live_id)) live_id[$2] = ++live_ids
    k = $1 "," live_id[$2]
    live[k] = $3 " " $4; lx[k] = $12; ly[k] = $13; n_live++; next
  }
  {
    n_replay++
    if (!($2 in replay_id)) replay_id[$2] = ++replay_ids
    k = $1 "," replay_id[$2]
    if (!(k in live)) { missing++; next }
    if (live[k] != $3 " " $4) { phase++ }
    dx = lx[k] - $12; dy = ly[k] - $13; e = sqrt(dx * dx + dy * dy); if (e > worst) worst = e
    common++
  }
  END {
    printf "replay.yaml: %d track rows live, %d replayed, %d at the same frame and track, %d with another phase or " \
           "count, impact points at most %.4f m apart\n", n_live, n_replay, common, phase, worst
    exit !(n_live > 10 && common == n_live && n_replay == n_live && phase == 0 && worst <= 0.01)
  }' "$work/live.csv" "$work/replay.csv" || fail "the replayed tracks are not the live ones"
echo "PASS: replay.yaml"
