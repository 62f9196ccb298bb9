# Container networking without a Docker engine: one network namespace per component, each with a veth whose
# other end is a port of one Linux bridge. The bridge lives in its own namespace too, so the host's namespace
# gets no link, address or route at all. Addresses: 10.77.<DOMAIN>.0/24, used only inside these namespaces.
# Sourced by netns_e2e.sh and netns_fault.sh (usage there). Needs root and iproute2 (`ip netns`).
set -euo pipefail

SKIP=77
ROLES_RE="cam|sim|det|nav|est|rec|rep|ref"
# fail: stop now (setup broke). problem: note a failed check, go on measuring; finish_checks reports them all.
fail() { echo "FAIL: $*" >&2; exit 1; }
PROBLEMS=()
problem() { PROBLEMS+=("$*"); }
# check CONDITION-COMMAND... -- MESSAGE
check() {
  local args=()
  while [ "$1" != -- ]; do args+=("$1"); shift; done
  shift
  "${args[@]}" || problem "$*"
}
# finish_checks NAME PASS_MESSAGE: one FAIL line per problem (exit 1), else the PASS line.
finish_checks() {
  if ((${#PROBLEMS[@]})); then
    local p
    for p in "${PROBLEMS[@]}"; do echo "FAIL: $1: $p"; done
    exit 1
  fi
  echo "PASS: $1: ${*:2}"
}
# ge A B / le_float A B: numeric comparisons that are false (not an error) on empty or "-" values.
ge() { [[ "${1:-}" =~ ^[0-9]+$ && "${2:-}" =~ ^[0-9]+$ ]] && [ "$1" -ge "$2" ]; }
le_float() { awk -v a="${1:-}" -v b="${2:-}" 'BEGIN {exit !(a ~ /^[0-9.]+$/ && a + 0 <= b + 0)}'; }

# Exits 77 (ctest: skipped) when this machine cannot run namespace tests.
require_netns() {
  if [ "$(id -u)" -ne 0 ]; then echo "SKIP: needs root (ip netns)"; exit "$SKIP"; fi
  if ! command -v ip >/dev/null 2>&1; then echo "SKIP: iproute2 'ip' not found"; exit "$SKIP"; fi
  local probe="mslprobe$$"
  if ! ip netns add "$probe" 2>/dev/null; then echo "SKIP: 'ip netns add' does not work here"; exit "$SKIP"; fi
  ip netns del "$probe"
}

# netns_init DOMAIN: names of everything this run creates (distinct per domain, so tests may run side by side).
netns_init() {
  NS_DOMAIN=$1
  NS_PREFIX="msl${NS_DOMAIN}"          # namespaces msl40-br, msl40-cam, ...
  NS_SUBNET="10.77.${NS_DOMAIN}"
  NS_BRIDGE_NS="${NS_PREFIX}-br"
  NS_LIST=()
  NS_PIDS=()
  # Leftovers of an earlier run of this same test that was killed with SIGKILL (ours by name; nothing else).
  local n
  for n in $(ip netns list | awk '{print $1}' | grep -E "^${NS_PREFIX}-" || true); do
    echo "netns: removing leftover namespace $n"
    netns_kill_inside "$n"
    ip netns del "$n" 2>/dev/null || true
  done
}

# Kills (by pid) whatever still runs inside namespace NS: only processes this test started can be there.
netns_kill_inside() {
  local pids
  pids=$(ip netns pids "$1" 2>/dev/null || true)
  [ -n "$pids" ] && kill -9 $pids 2>/dev/null || true
}

netns_bridge() {
  ip netns add "$NS_BRIDGE_NS"
  NS_LIST+=("$NS_BRIDGE_NS")
  ip -n "$NS_BRIDGE_NS" link set lo up
  # No IGMP snooping: with no querier on the segment, plain flooding of multicast is what a switch does.
  ip -n "$NS_BRIDGE_NS" link add br0 type bridge mcast_snooping 0 stp_state 0
  ip -n "$NS_BRIDGE_NS" link set br0 up
}

# netns_add ROLE INDEX [VIA_NS]: namespace $NS_PREFIX-ROLE with eth0 = 10.77.D.(10+INDEX)/24, its peer "v-ROLE" a
# port of br0 (with VIA_NS: its peer "rel0" in VIA_NS, up and on no bridge, for a relay to carry on); lo up;
# multicast route (Fast DDS discovery: 239.255.0.1) on eth0.
netns_add() {
  local role=$1 index=$2 via=${3:-} ns="${NS_PREFIX}-$1"
  ip netns add "$ns"
  NS_LIST+=("$ns")
  if [ -n "$via" ]; then
    ip -n "$via" link add rel0 type veth peer name eth0 netns "$ns"
    ip -n "$via" link set rel0 up
  else
    ip -n "$NS_BRIDGE_NS" link add "v-$role" type veth peer name eth0 netns "$ns"
    ip -n "$NS_BRIDGE_NS" link set "v-$role" master br0 up
  fi
  ip -n "$ns" link set lo up
  ip -n "$ns" link set eth0 multicast on up
  ip -n "$ns" addr add "${NS_SUBNET}.$((10 + index))/24" dev eth0
  ip -n "$ns" route add 224.0.0.0/4 dev eth0
  [ -z "$via" ] || return 0
  # A static forwarding entry: when the cable is pulled (port down) the bridge keeps knowing where this MAC is
  # and drops frames for it, instead of forgetting it and flooding every other port with the images sent to it.
  local mac
  mac=$(ip -n "$ns" -o link show eth0 | awk '{for (i = 1; i < NF; i++) if ($i == "link/ether") print $(i + 1)}')
  bridge -n "$NS_BRIDGE_NS" fdb replace "$mac" dev "v-$role" master static
}

# netns_bytes ROLE: "rx_bytes tx_bytes" of eth0 in ROLE's namespace.
netns_bytes() {
  ip netns exec "${NS_PREFIX}-$1" sh -c 'echo $(cat /sys/class/net/eth0/statistics/rx_bytes) $(cat /sys/class/net/eth0/statistics/tx_bytes)'
}

# The bridge-side end of ROLE's cable: `netns_link ROLE down|up` pulls / plugs it (eth0 inside keeps its address
# and routes, it only loses carrier, as with a real cable).
netns_link() { ip -n "$NS_BRIDGE_NS" link set "v-$1" "$2"; }

# netns_run ROLE OUT ERR CMD...: CMD in ROLE's namespace, in the background; its pid in NS_PIDS and $!.
# `ip netns exec` execs CMD, so the pid is the component's own.
netns_run() {
  local role=$1 out=$2 err=$3
  shift 3
  ip netns exec "${NS_PREFIX}-$role" "$@" >"$out" 2>"$err" &
  NS_PIDS+=($!)
}

# SIGINT then wait up to TIMEOUT s; SIGKILL after. Returns the exit code (137 when killed).
stop_pid() {
  local pid=$1 timeout=${2:-5} end rc=0
  kill -INT "$pid" 2>/dev/null || true
  end=$((SECONDS + timeout))
  while kill -0 "$pid" 2>/dev/null && ((SECONDS < end)); do sleep 0.05; done
  kill -0 "$pid" 2>/dev/null && { echo "netns: pid $pid ignored SIGINT for ${timeout} s, SIGKILL" >&2; kill -9 "$pid" 2>/dev/null || true; }
  wait "$pid" 2>/dev/null || rc=$?
  return "$rc"
}

# wait_pid PID TIMEOUT: waits for PID to end by itself; 124 on timeout (PID left running).
wait_pid() {
  local pid=$1 end=$((SECONDS + $2)) rc=0
  while kill -0 "$pid" 2>/dev/null; do ((SECONDS < end)) || return 124; sleep 0.1; done
  wait "$pid" 2>/dev/null || rc=$?
  return "$rc"
}

# Trap handler: every process, then every namespace (the veths and the bridge go with them), then checks.
netns_cleanup() {
  local rc=$? pid n left
  trap - EXIT INT TERM
  # Only children not reaped yet (`jobs -p`): a pid already waited for may belong to someone else by now.
  local live
  live=$(jobs -p)
  for pid in "${NS_PIDS[@]:-}"; do
    [ -n "$pid" ] && grep -qx "$pid" <<<"$live" && kill -9 "$pid" 2>/dev/null || true
  done
  for pid in $live; do wait "$pid" 2>/dev/null || true; done
  for n in "${NS_LIST[@]:-}"; do
    [ -n "$n" ] || continue
    netns_kill_inside "$n"
    ip netns del "$n" 2>/dev/null || true
  done
  left=$(ip netns list | awk '{print $1}' | grep -E "^${NS_PREFIX:-none}-" || true)
  if [ -n "$left" ]; then
    echo "FAIL: namespaces left behind: $left" >&2
    rc=1
  fi
  if ip -o link show | grep -qE ": v-($ROLES_RE)[@:]"; then
    echo "FAIL: links left in the host namespace" >&2
    rc=1
  fi
  [ -n "${WORK:-}" ] && [ -z "${KEEP_WORK:-}" ] && rm -rf "$WORK"
  [ -n "${KEEP_WORK:-}" ] && echo "netns: outputs kept in $WORK"
  exit "$rc"
}

source "$(dirname "${BASH_SOURCE[0]}")/../integration/flight_table.sh"
# report_field FILE FLIGHT COLUMN: one cell of sim_report's table (flight_table.sh).
report_field() { flight_col "$(flight_row "$1" "$2")" "$3"; }

# pipeline_start BIN CONFIG_DIR SCENARIO_YAML MARGIN_S: the bridge, seven namespaces and the whole pipeline of
# config/deployments/sim.yaml, one component per namespace, every one on UDP only (no shared memory between
# "containers"), plus msl_recorder recording every topic to $WORK/rec.mcap. Sets PID_<ROLE> and TIME_ZERO_NS
# (launch time + MARGIN_S: the scenario time zero shared by camera_driver and robot_sim).
pipeline_start() {
  local bin=$1 cfg=$2 scenario=$3 margin=$4 i=0 role
  netns_bridge
  for role in cam sim det nav est rec rep; do
    i=$((i + 1))
    netns_add "$role" "$i"
  done
  local common=(--set node.transport=udp --set node.domain_id="$NS_DOMAIN")
  local launch_ns
  launch_ns=$(date +%s%N)
  TIME_ZERO_NS=$((launch_ns + ${margin%.*} * 1000000000))
  # Consumers first, producers last (as msl-launch does); all of them match during the margin.
  netns_run rep "$WORK/rep.out" "$WORK/rep.err" "$bin/msl_sim_report" "${common[@]}" \
    --set scenario_path="$scenario" --set time_zero_ns="$launch_ns" --set time_zero_delay_s="$margin"
  PID_REP=$!
  netns_run rec "$WORK/rec.out" "$WORK/rec.err" "$bin/msl_recorder" --config "$cfg/recorder.yaml" "${common[@]}" \
    --set output="$WORK/rec.mcap"
  PID_REC=$!
  netns_run est "$WORK/est.out" "$WORK/est.err" "$bin/msl_trajectory_estimator" \
    --config "$cfg/trajectory_estimator.yaml" "${common[@]}"
  PID_EST=$!
  "$bin/msl_scene_export" "$scenario" --robot-description "$WORK/robot.yaml" || return 1
  netns_run nav "$WORK/nav.out" "$WORK/nav.err" "$bin/msl_nav_fuser" --config "$cfg/nav_fuser.yaml" "${common[@]}" \
    --set robot="$WORK/robot.yaml"
  PID_NAV=$!
  netns_run det "$WORK/det.out" "$WORK/det.err" "$bin/msl_ball_detector" --config "$cfg/ball_detector.yaml" \
    "${common[@]}"
  PID_DET=$!
  netns_run sim "$WORK/sim.out" "$WORK/sim.err" "$bin/msl_robot_sim" --config "$cfg/robot_sim.yaml" "${common[@]}" \
    --set scenario_path="$scenario" --set time_zero_ns="$launch_ns" --set time_zero_delay_s="$margin"
  PID_SIM=$!
  netns_run cam "$WORK/cam.out" "$WORK/cam.err" "$bin/msl_camera_driver" --config "$cfg/camera_driver.yaml" \
    "${common[@]}" --set source=synthetic --set synthetic.scenario="$scenario" --set exit_at_end=true \
    --set time_zero_ns="$launch_ns" --set time_zero_delay_s="$margin"
  PID_CAM=$!
}

# pipeline_finish TIMEOUT_S: waits for the camera to reach the end of the scenario, then stops the rest in the
# order msl-launch does (consumers get a moment to drain first). Fails when a component exits non-zero.
pipeline_finish() {
  local rc=0
  wait_pid "$PID_CAM" "$1" || rc=$?
  [ "$rc" -eq 0 ] || fail "camera_driver exit $rc (124 = did not finish in $1 s): $(tail -3 "$WORK/cam.err")"
  sleep 1
  local role pid
  for role in SIM NAV DET EST REC REP; do
    pid=PID_$role
    rc=0
    stop_pid "${!pid}" 8 || rc=$?
    [ "$rc" -eq 0 ] || problem "${role,,} exit code $rc after SIGINT (139 = SIGSEGV) $(tail -2 "$WORK/${role,,}.err" | tr '\n' ' ')"
  done
}

# Prints the component outputs that hold counts, and each namespace's traffic, for the log.
pipeline_summary() {
  local role line=""
  for role in cam sim det nav est rec rep; do
    line+=" $role $(netns_bytes "$role" | awk '{printf "rx %.1f tx %.1f", $1 / 1e6, $2 / 1e6}');"
  done
  echo "netns traffic [MB]:$line"
  cat "$WORK/cam.out" "$WORK/sim.out"
  grep -h "frames .* processed" "$WORK/est.err" | sed 's/^.*\] //' || true
  grep -h "^recorder: /" "$WORK/rec.out" || true
  cat "$WORK/rep.out"
}

# count_in FILE TOPIC: the number after TOPIC in "TOPIC TYPE N" (msl-export --list) lines.
count_in() { awk -v t="$2" '$1 == t {print $NF; exit}' "$1"; }
