#!/usr/bin/env bash
# Every node exits within 1 s of SIGINT, with exit code 0 (or by the SIGINT itself), whatever it is doing:
#   starting  - SIGINT 30 ms after exec (parameters, participant creation; the camera prerendering its scenario)
#   waiting   - up and matched to nobody: waiting for images, camera_info, poses, data, subscribers, time zero
#   busy      - mid-flight in a running sim deployment (frames, fits and recording under way)
# usage: shutdown_states.sh BIN SOURCE_DIR DOMAIN
source "$(dirname "$0")/lib.sh"
bin=$1 src=$2 domain=$3
cfg=$src/config
work=$(mktemp -d)
trap 'cleanup_pids ${pid:-} ${launch_pid:-}; rm -rf "$work"' EXIT
scenario=$cfg/scenarios/moving_lob.yaml
"$bin/msl_scene_export" "$scenario" --robot-description "$work/robot.yaml"
# Something to play: a recording of the recorder's own /diagnostics.
"$bin/msl_recorder" --set output="$work/rec0.mcap" --set node.domain_id="$domain" --set 'topics=[/diagnostics]' \
  >/dev/null 2>&1 &
pid=$!
sleep 2.5
kill -INT $pid
wait $pid || fail "recorder for the player's input"
pid=
ms() { echo $(($(date +%s%N) / 1000000)); }
failures=0
# one NAME STATE DELAY_S COMMAND...: starts COMMAND, SIGINT after DELAY_S, checks exit code and time.
one() {
  local name=$1 state=$2 delay=$3
  shift 3
  # Default SIGINT handling, as msl-launch gives its children (a script's background job would ignore it).
  env --default-signal=INT "$@" --set node.domain_id="$domain" >"$work/$name.$state.out" 2>&1 &
  pid=$!
  sleep "$delay"
  local t0 rc=0
  t0=$(ms)
  kill -INT "$pid" 2>/dev/null || true
  wait "$pid" || rc=$?
  pid=
  local took=$(($(ms) - t0))
  local verdict=ok
  # 130 = ended by the SIGINT itself (before main installed anything: what a shell's ^C does, and clean for
  # msl-launch); anything else but 0 is a failure.
  if { [ "$rc" -ne 0 ] && [ "$rc" -ne 130 ]; } || ((took > 1000)); then verdict=FAIL failures=$((failures + 1)); fi
  printf '%-22s %-9s exit %-3s after %4d ms  %s\n' "$name" "$state" "$rc" "$took" "$verdict"
  [ "$verdict" = ok ] || tail -3 "$work/$name.$state.out"
}
nodes() {  # STATE DELAY_S
  one camera_driver "$1" "$2" "$bin/msl_camera_driver" --config "$cfg/camera_driver.yaml" \
    --set synthetic.scenario="$scenario" --set wait_for_subscribers=1 --set wait_timeout_s=60
  one ball_detector "$1" "$2" "$bin/msl_ball_detector" --config "$cfg/ball_detector.yaml"
  one nav_fuser "$1" "$2" "$bin/msl_nav_fuser" --config "$cfg/nav_fuser.yaml" --set robot="$work/robot.yaml"
  one trajectory_estimator "$1" "$2" "$bin/msl_trajectory_estimator" --config "$cfg/trajectory_estimator.yaml"
  one recorder "$1" "$2" "$bin/msl_recorder" --config "$cfg/recorder.yaml" --set output="$work/rec-$1.mcap"
  one robot_sim "$1" "$2" "$bin/msl_robot_sim" --config "$cfg/robot_sim.yaml" --set scenario_path="$scenario" \
    --set time_zero_delay_s=60
  one player "$1" "$2" "$bin/msl_player" --config "$cfg/player.yaml" --set input="$work/rec0.mcap" \
    --set wait_for_subscribers=1 --set match_timeout_s=60
  one sim_report "$1" "$2" "$bin/msl_sim_report"
}
echo "node                   state"
nodes starting 0.03
nodes waiting 2.0

# Busy: the sim deployment mid-flight (moving_lob kicks 0.5 s after a 3 s start margin: SIGINT 0.6 s after the kick).
env --default-signal=INT "$bin/msl-launch" "$cfg/deployments/sim.yaml" --no-color --set domain_id="$domain" --set START_MARGIN_S=3 \
  --set RECORDING="$work/busy.mcap" --set ROBOT_FILE="$work/busy-robot.yaml" --set log_dir="$work/log" \
  >"$work/launch.out" 2>&1 &
launch_pid=$!
sleep 4.4
declare -A pids=()
while read -r name state p rest; do
  case $name in camera_driver | ball_detector | nav_fuser | trajectory_estimator | recorder | robot_sim | sim_report)
    [[ "$p" =~ ^[0-9]+$ ]] && pids[$name]=$p ;;
  esac
done < <("$bin/msl-launch" "$cfg/deployments/sim.yaml" --status --set log_dir="$work/log" 2>/dev/null || true)
((${#pids[@]} == 7)) || fail "busy: expected 7 running nodes, got ${#pids[@]}: $(tail -5 "$work/launch.out")"
t0=$(ms)
for name in "${!pids[@]}"; do kill -INT "${pids[$name]}"; done
declare -A gone=()
while ((${#gone[@]} < ${#pids[@]})) && (($(ms) - t0 < 5000)); do
  for name in "${!pids[@]}"; do
    [ -n "${gone[$name]:-}" ] || kill -0 "${pids[$name]}" 2>/dev/null || gone[$name]=$(($(ms) - t0))
  done
  sleep 0.01
done
wait "$launch_pid" || true
launch_pid=
for name in "${!pids[@]}"; do
  took=${gone[$name]:-9999}
  # The launcher saw each exit: "finished (exit code 0 ...)" unless it was stopping it already.
  line=$(grep -E "\[msl-launch\] +(WARN: |FAILED )?$name: " "$work/launch.out" | grep -E "exit code|killed" | head -1 || true)
  verdict=ok
  if ((took > 1000)) || ! grep -q "exit code 0" <<<"$line"; then verdict=FAIL failures=$((failures + 1)); fi
  printf '%-22s %-9s %-40s after %4d ms  %s\n' "$name" busy "${line##*: }" "$took" "$verdict"
done
((failures == 0)) || fail "$failures node/state combinations did not exit cleanly within 1 s of SIGINT"
echo "PASS: every node exits within 1 s of SIGINT in every start-up state"
