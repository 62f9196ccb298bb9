#!/usr/bin/env bash
# DDS Security access control, real processes (our probes, Enforce): a participant with a valid identity but
# no permission for a topic can neither publish nor subscribe it. Its writer (reader) is refused at creation,
# so it exits naming the topic and the permissions, and the permitted side receives nothing from it; the same
# probes with permitted enclaves exchange every frame.
# usage: no_permission.sh BIN DOMAIN_ID
source "$(dirname "$0")/../lib.sh"
BIN=$1 DOMAIN=$2
TMP=$(mktemp -d)
trap 'cleanup_pids ${sub_pid:-} ${pub_pid:-}; [ -n "${KEEP:-}" ] || rm -rf "$TMP"' EXIT
ks=$TMP/keystore topic=rt/probe/data
base=(--publish rt/diagnostics --publish ros_discovery_info --subscribe ros_discovery_info)
"$BIN/msl-keystore" create "$ks" >/dev/null
"$BIN/msl-keystore" enclave "$ks" /probe_writer --publish "$topic" "${base[@]}" >/dev/null
"$BIN/msl-keystore" enclave "$ks" /probe_reader --subscribe "$topic" "${base[@]}" >/dev/null
"$BIN/msl-keystore" enclave "$ks" /probe_other "${base[@]}" >/dev/null  # valid identity, no grant on the topic
export ROS_SECURITY_ENABLE=true ROS_SECURITY_KEYSTORE=$ks ROS_SECURITY_STRATEGY=Enforce
common=(--set node.domain_id="$DOMAIN" --set topic=/probe/data --set reliability=reliable)
sub() {  # ENCLAVE EXPECT TIMEOUT OUT
  "$BIN/msl_probe_sub" "${common[@]}" --set node.enclave="$1" --set expect="$2" --set timeout_s="$3" \
    --set idle_timeout_s=3 >"$4" 2>&1
}
pub() {  # ENCLAVE SECONDS OUT
  "$BIN/msl_probe_pub" "${common[@]}" --set node.enclave="$1" --set duration_s="$2" --set rate_hz=20 \
    --set width=4 --set height=4 >"$3" 2>&1
}
received() { sed -n 's/.*received \([0-9]*\) frames.*/\1/p' "$1"; }

# Both permitted: the reader gets the writer's frames (the control).
sub /probe_reader 60 20 "$TMP/sub_ok" &
sub_pid=$!
pub /probe_writer 6 "$TMP/pub_ok" || fail "permitted writer failed: $(tail -3 "$TMP/pub_ok")"
wait "$sub_pid" || true
sub_pid=
n=$(received "$TMP/sub_ok")
echo "permitted writer -> permitted reader: ${n:-?} frames"
((${n:-0} >= 40)) || fail "the permitted pair exchanged ${n:-no} frames: $(tail -3 "$TMP/sub_ok")"

# A writer without the grant: refused, and nothing reaches the permitted reader.
sub /probe_reader 1 8 "$TMP/sub_1" &
sub_pid=$!
if pub /probe_other 4 "$TMP/pub_denied"; then fail "a writer without permission ran: $(tail -3 "$TMP/pub_denied")"; fi
grep -q "cannot create a DDS writer on $topic: the enclave's permissions" "$TMP/pub_denied" ||
  fail "no permission error naming $topic: $(tail -5 "$TMP/pub_denied")"
wait "$sub_pid" || true
sub_pid=
[ "$(received "$TMP/sub_1")" = 0 ] || fail "the reader got frames from a writer without permission: $(cat "$TMP/sub_1")"

# A reader without the grant: refused while a permitted writer publishes.
pub /probe_writer 6 "$TMP/pub_2" &
pub_pid=$!
if sub /probe_other 1 5 "$TMP/sub_denied"; then fail "a reader without permission ran: $(tail -3 "$TMP/sub_denied")"; fi
grep -q "cannot create a DDS reader on $topic: the enclave's permissions" "$TMP/sub_denied" ||
  fail "no permission error naming $topic: $(tail -5 "$TMP/sub_denied")"
grep -q "received [1-9]" "$TMP/sub_denied" && fail "a reader without permission received frames"
wait "$pub_pid" || true
pub_pid=
echo "PASS: without a grant a valid identity can neither publish nor subscribe $topic"
