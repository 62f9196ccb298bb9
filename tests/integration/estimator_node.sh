#!/usr/bin/env bash
# msl_trajectory_estimator as a real process fed over DDS by estimator_feed (see there for what is judged).
# usage: estimator_node.sh BIN DOMAIN CONFIG
source "$(dirname "$0")/lib.sh"
bin=$1 domain=$2 config=$3
work=$(mktemp -d)
trap 'cleanup_pids ${est_pid:-} ${peer_pid:-}; rm -rf "$work"' EXIT
"$bin/msl_trajectory_estimator" --config "$config" --set node.domain_id="$domain" >"$work/est.out" 2>"$work/est.err" &
est_pid=$!
# A CycloneDDS peer, when built, checks the published tracks field by field as a foreign vendor.
peer_pid=
if [ -x "$bin/msl_cyclone_peer" ]; then
  "$bin/msl_cyclone_peer" "$domain" --tracks 10 --timeout 20 >"$work/peer.out" 2>&1 &
  peer_pid=$!
fi
rc=0
"$bin/msl_estimator_feed" --set node.domain_id="$domain" || rc=$?
kill -INT "$est_pid"
est_rc=0
wait "$est_pid" || est_rc=$?
est_pid=
if [ -n "$peer_pid" ]; then
  peer_rc=0
  wait "$peer_pid" || peer_rc=$?
  cat "$work/peer.out"
  [ "$peer_rc" -eq 0 ] || fail "cyclone peer on /ball/tracks exit $peer_rc"
fi
[ "$rc" -eq 0 ] || fail "estimator_feed exit $rc; estimator log: $(tail -5 "$work/est.err")"
[ "$est_rc" -eq 0 ] || fail "estimator exit $est_rc after SIGINT: $(tail -5 "$work/est.err")"
echo "PASS: trajectory_estimator node"
