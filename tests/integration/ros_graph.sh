#!/usr/bin/env bash
# The ROS 2 graph: while the sim deployment runs under the namespace /robot3, a CycloneDDS reader of
# ros_discovery_info (rmw_dds_common/ParticipantEntitiesInfo, what `ros2 node list/info` read) finds every
# node of ours with its readers and writers, each GID being an endpoint it discovered, of the announcing
# participant; the endpoints are the node's topics (topics.cpp) under the namespace.
# usage: ros_graph.sh BIN SOURCE_DIR DOMAIN_ID
source "$(dirname "$0")/lib.sh"
BIN=$1 SRC=$2 DOMAIN=$3
TMP=$(mktemp -d)
trap 'cleanup_pids ${launch_pid:-}; rm -rf "$TMP"' EXIT
"$BIN/msl-launch" "$SRC/config/deployments/sim.yaml" --set SCENARIO=keeper_lob --set domain_id="$DOMAIN" \
  --set namespace=/robot3 --set START_MARGIN_S=8 --set RECORDING="$TMP/g.mcap" --no-color >"$TMP/launch.log" 2>&1 &
launch_pid=$!
# node: every topic of its writers (w:) and readers (r:); the node must be announced with all of them (a node
# announces itself again at every new endpoint, so an early announcement has fewer).
expected=(
  "camera_driver w:rt/robot3/camera/image_raw w:rt/robot3/camera/camera_info w:rt/robot3/diagnostics"
  "ball_detector r:rt/robot3/camera/image_raw r:rt/robot3/camera/camera_info w:rt/robot3/ball/candidates
   w:rt/robot3/diagnostics"
  "nav_fuser r:rt/robot3/robot/imu r:rt/robot3/robot/joint_states w:rt/robot3/odom w:rt/robot3/tf
   w:rt/robot3/diagnostics"
  "trajectory_estimator r:rt/robot3/ball/candidates r:rt/robot3/camera/camera_info r:rt/robot3/tf
   w:rt/robot3/ball/tracks w:rt/robot3/ball/markers w:rt/robot3/ball/observations w:rt/robot3/diagnostics"
  "robot_sim w:rt/robot3/robot/imu w:rt/robot3/robot/joint_states w:rt/robot3/sim/ball_truth
   w:rt/robot3/sim/robot_truth w:rt/robot3/diagnostics"
  "sim_report r:rt/robot3/ball/tracks r:rt/robot3/ball/candidates r:rt/robot3/sim/ball_truth
   w:rt/robot3/diagnostics"
)
pids=()
for e in "${expected[@]}"; do
  node=${e%% *} topics=(${e#* })
  "$BIN/msl_cyclone_graph" "$DOMAIN" "$node" --namespace /robot3 --timeout 8 --min-endpoints ${#topics[@]} \
    >"$TMP/$node.out" 2>&1 &
  pids+=($!)
done
failed=0
for i in "${!expected[@]}"; do
  e=${expected[$i]} node=${expected[$i]%% *}
  wait "${pids[$i]}" || { cat "$TMP/$node.out"; echo "FAIL: $node not in the graph" >&2; failed=1; continue; }
  head -1 "$TMP/$node.out"
  topics=(${e#* })
  n=$(grep -c "^cyclone_graph:   " "$TMP/$node.out")
  [ "$n" = "${#topics[@]}" ] || { cat "$TMP/$node.out"; echo "FAIL: $node: $n endpoints, expected ${#topics[@]}" >&2; failed=1; }
  for want in "${topics[@]}"; do
    kind=${want%%:*} topic=${want#*:}
    [ "$kind" = w ] && kind=writer || kind=reader
    grep -qx "cyclone_graph:   $kind $topic" "$TMP/$node.out" ||
      { cat "$TMP/$node.out"; echo "FAIL: $node: no $kind on $topic in its graph entry" >&2; failed=1; }
  done
done
wait "$launch_pid" || { tail -20 "$TMP/launch.log"; fail "the deployment failed"; }
launch_pid=
((failed == 0)) || exit 1
echo "PASS: ${#expected[@]} nodes in the ROS 2 graph with their endpoints"
