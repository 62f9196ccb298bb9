#!/usr/bin/env bash
# CycloneDDS (C, idlc types) subscribes to msl_probe_pub's 640x480 frames by ROS 2 name and type: every frame it
# counts has the right size, encoding, step and bytes; at least 140 of 150 arrive (best effort across vendors).
source "$(dirname "$0")/lib.sh"
bin=$1 domain=$2
work=$(mktemp -d)
trap 'cleanup_pids ${peer_pid:-}; rm -rf "$work"' EXIT
"$bin/msl_cyclone_peer" "$domain" --images 140 --timeout 20 >"$work/peer.out" 2>&1 &
peer_pid=$!
"$bin/msl_probe_pub" --set node.domain_id="$domain" --set duration_s=5 --set node.transport=udp \
  >"$work/pub.out" 2>"$work/pub.err" || fail "publisher: $(cat "$work/pub.err")"
rc=0
wait "$peer_pid" || rc=$?
peer_pid=
cat "$work/pub.out" "$work/peer.out"
[ "$rc" -eq 0 ] || fail "cyclone peer exit $rc"
echo "PASS: CycloneDDS reads our images"
