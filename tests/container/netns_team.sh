#!/usr/bin/env bash
# The team across network namespaces: each robot's pipeline (robot_sim, camera_driver, nav_fuser,
# ball_detector, trajectory_estimator and a sim_report of its own track) in a namespace of its own, under
# /robot1 (keeper_lob) and /robot2 (keeper_lob_side), and the team estimator with the team's sim_report in a
# third; UDP only. Robot 2's cable runs through msl_netns_relay (a lossy, slow link: 10 % of the frames
# dropped, 20 ms delay, both ways), robot 1's and the team's plug into one bridge. PASS needs: each robot's
# track, the team's track within issue 16's limits as on one host (integration.deployment_team: tracked
# within 5 frames, 0.05 / 0.02 / 0.02 m at 10 / 20 frames / last), the relay having dropped frames both ways,
# and every process ending cleanly. Then again with robot 2's cable pulled mid-flight (0.6 s, the kick is at
# 0.3 s and the ball lands at 1.4 s): the team track goes on from robot 1 alone, no second track (no false
# track), landing error on the last frame within 0.02 m.
# usage: netns_team.sh BIN_DIR DOMAIN      (root; exit 77 = skipped when not root or without `ip netns`)
source "$(dirname "$0")/netns_lib.sh"
[ $# -eq 2 ] || { echo "usage: $0 BIN_DIR DOMAIN" >&2; exit 2; }
bin=$(cd "$1" && pwd) domain=$2
cfg=$(cd "$(dirname "$0")/../../config" && pwd)
loss_percent=${LOSS_PERCENT:-10} delay_ms=${DELAY_MS:-20} margin=6
ROLES_RE="$ROLES_RE|r1|r2|team|lnk"
require_netns
WORK=$(mktemp -d /tmp/msl_netns_team.XXXXXX)
netns_init "$domain"
trap netns_cleanup EXIT
trap 'exit 130' INT TERM

netns_bridge
netns_add r1 1
netns_add team 3
# Robot 2: eth0 -- [rel0 relay rel1] -- bridge. The relay's namespace has no address: it only copies frames.
lnk="${NS_PREFIX}-lnk"
ip netns add "$lnk"
NS_LIST+=("$lnk")
netns_add r2 2 "$lnk"
ip -n "$NS_BRIDGE_NS" link add v-lnk type veth peer name rel1 netns "$lnk"
ip -n "$NS_BRIDGE_NS" link set v-lnk master br0 up
ip -n "$lnk" link set rel1 up
# run_team CUT_AT_S ("" = no cut): the whole team, judged as said above.
run_team() {
  local cut_at=$1 label="lossy link" i rc
  [ -n "$cut_at" ] && label="robot 2 cut at ${cut_at} s"
  ip -n "$lnk" link set rel0 up
  netns_run lnk "$WORK/relay.out" "$WORK/relay.err" "$bin/msl_netns_relay" rel0 rel1 --loss "$loss_percent" \
    --delay-ms "$delay_ms" --seed "$domain"
  local pid_relay=$!
  local end=$((SECONDS + 5))
  until grep -q "netns_relay: rel0 <-> rel1" "$WORK/relay.out" 2>/dev/null; do
    ((SECONDS < end)) || fail "the relay did not start: $(cat "$WORK/relay.err")"
    sleep 0.05
  done
  common=(--set node.transport=udp --set node.domain_id="$NS_DOMAIN")
  launch_ns=$(date +%s%N)
  time_zero=(--set time_zero_ns="$launch_ns" --set time_zero_delay_s="$margin")
  # Consumers first, producers last (as msl-launch does); all of them match during the margin.
  netns_run team "$WORK/team_rep.out" "$WORK/team_rep.err" "$bin/msl_sim_report" "${common[@]}" \
    --set tracks_topic=/team/ball/tracks --set truth_topic=/robot1/sim/ball_truth --set frame_period_s=0.0333333333
  pids=($!)
  netns_run team "$WORK/team.out" "$WORK/team.err" "$bin/msl_team_estimator" --config "$cfg/team_estimator.yaml" \
    "${common[@]}" --set "robots=[/robot1, /robot2]"
  pids+=($!)
  cams=()
  for r in 1 2; do
    role=r$r ns=/robot$r
    scenario=$cfg/scenarios/keeper_lob.yaml
    [ "$r" = 2 ] && scenario=$cfg/scenarios/keeper_lob_side.yaml
    robot=(--set node.namespace="$ns")
    "$bin/msl_scene_export" "$scenario" --robot-description "$WORK/robot$r.yaml" >/dev/null || fail "robot $r description"
    netns_run "$role" "$WORK/rep$r.out" "$WORK/rep$r.err" "$bin/msl_sim_report" "${common[@]}" "${robot[@]}" \
      --set scenario_path="$scenario" "${time_zero[@]}"
    pids+=($!)
    netns_run "$role" "$WORK/est$r.out" "$WORK/est$r.err" "$bin/msl_trajectory_estimator" \
      --config "$cfg/trajectory_estimator.yaml" "${common[@]}" "${robot[@]}" \
      --set observations.localisation_position_sigma_m=0 --set observations.localisation_heading_sigma_rad=0
    pids+=($!)
    netns_run "$role" "$WORK/nav$r.out" "$WORK/nav$r.err" "$bin/msl_nav_fuser" --config "$cfg/nav_fuser.yaml" \
      "${common[@]}" "${robot[@]}" --set robot="$WORK/robot$r.yaml"
    pids+=($!)
    netns_run "$role" "$WORK/det$r.out" "$WORK/det$r.err" "$bin/msl_ball_detector" \
      --config "$cfg/ball_detector.yaml" "${common[@]}" "${robot[@]}"
    pids+=($!)
    netns_run "$role" "$WORK/sim$r.out" "$WORK/sim$r.err" "$bin/msl_robot_sim" --config "$cfg/robot_sim.yaml" \
      "${common[@]}" "${robot[@]}" --set scenario_path="$scenario" "${time_zero[@]}"
    pids+=($!)
    netns_run "$role" "$WORK/cam$r.out" "$WORK/cam$r.err" "$bin/msl_camera_driver" \
      --config "$cfg/camera_driver.yaml" "${common[@]}" "${robot[@]}" --set source=synthetic \
      --set synthetic.scenario="$scenario" --set exit_at_end=true "${time_zero[@]}"
    cams+=($!)
  done

  if [ -n "$cut_at" ]; then
    sleep "$(awk -v z="$launch_ns" -v m="$margin" -v c="$cut_at" -v n="$(date +%s%N)" \
      'BEGIN { d = (z + (m + c) * 1e9 - n) / 1e9; printf "%.3f", (d > 0 ? d : 0) }')"
    ip -n "$lnk" link set rel0 down  # robot 2's cable, pulled at the relay
    echo "netns_team: robot 2's link cut"
  fi
  # keeper_lob: 6 s margin + 2.5 s of scenario.
  for c in "${cams[@]}"; do
    rc=0
    wait_pid "$c" 40 || rc=$?
    [ "$rc" -eq 0 ] || problem "$label: a camera_driver exit $rc (124 = did not finish in 40 s)"
  done
  sleep 1
  # Stop in reverse start order: producers first, the reports last.
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do
    rc=0
    stop_pid "${pids[$i]}" 8 || rc=$?
    [ "$rc" -eq 0 ] || problem "$label: pid ${pids[$i]} exit code $rc after SIGINT (139 = SIGSEGV)"
  done
  rc=0
  stop_pid "$pid_relay" 5 || rc=$?
  [ "$rc" -eq 0 ] || problem "$label: relay exit code $rc"
  echo "== $label"
  cat "$WORK/relay.out"
  cat "$WORK/rep1.out" "$WORK/rep2.out" "$WORK/team_rep.out"
  local summary
  summary=$(grep -h "frames .* in, " "$WORK/team.err" | sed 's/^.*\] //' || true)
  echo "$summary"
  if [ -n "$cut_at" ]; then
    check grep -q "robots lost [1-9]" <<<"$summary" -- "$label: the team estimator did not drop robot 2"
  fi

  read -r a_fwd a_drop b_fwd b_drop < <(sed -nE \
    's/.*rel0->rel1 forwarded ([0-9]+) dropped ([0-9]+), rel1->rel0 forwarded ([0-9]+) dropped ([0-9]+).*/\1 \2 \3 \4/p' "$WORK/relay.out")
  check ge "${a_drop:-0}" 1 -- "$label: the relay dropped no frame from robot 2"
  check ge "${b_drop:-0}" 1 -- "$label: the relay dropped no frame towards robot 2"
  check ge "${a_fwd:-0}" 100 -- "$label: the relay forwarded only ${a_fwd:-0} frames from robot 2"
  for f in rep1 rep2; do
    check [ "$(report_field "$WORK/$f.out" 1 track)" != none ] -- "$label: $f: no track followed the ball"
  done
  team_row=$(flight_row "$WORK/team_rep.out" 1)
  check [ -n "$team_row" ] -- "$label: the team's report has no flight row"
  check [ "$(flight_col "$team_row" track)" != none ] -- "$label: no team track followed the ball"
  frames=$(flight_col "$team_row" frames)
  check [ "${frames:-99}" -le 5 ] -- "$label: the team tracked the ball ${frames:-?} frames after the kick (limit 5)"
  check le_float "$(flight_col "$team_row" e10)" 0.05 -- "$label: team error 10 frames after the kick > 0.05 m"
  check le_float "$(flight_col "$team_row" e20)" 0.02 -- "$label: team error 20 frames after the kick > 0.02 m"
  check le_float "$(flight_col "$team_row" elast)" 0.02 -- "$label: team error on the last frame > 0.02 m"
  check [ "$(flight_col "$team_row" false)" = 0 ] -- "$label: a second team track during the flight"
}

run_team ""
run_team 0.6
finish_checks netns_team "the team tracked the ball across namespaces, robot 2 behind a ${loss_percent} % /" \
  "${delay_ms} ms link, and on from robot 1 alone when robot 2's link was cut"
