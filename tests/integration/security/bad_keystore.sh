#!/usr/bin/env bash
# Bad security input is a start-up error naming the file, before any DDS: a node under Enforce without its
# enclave exits 2 (a configuration error: never respawned) naming the keystore and the enclave; Permissive warns
# and runs unsecured; a key that does not match its certificate and a permissions file edited after signing
# name the file; msl-launch --dry-run of a secured deployment reports the missing enclave with the node's name.
# OpenSSL's command line tools verify the keystore's certificate chain and S/MIME signatures.
# usage: bad_keystore.sh BIN SOURCE_DIR
source "$(dirname "$0")/../lib.sh"
BIN=$1 SRC=$2
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
ks=$TMP/keystore
"$BIN/msl-keystore" enclave "$ks" /camera_driver --publish rt/camera/image_raw >/dev/null || fail "msl-keystore enclave failed"
"$BIN/msl-keystore" enclave "$ks" /ball_detector --subscribe rt/camera/image_raw >/dev/null || fail "msl-keystore enclave failed"
"$BIN/msl-keystore" check "$ks" /camera_driver | grep -q "is usable" || fail "a fresh enclave is not usable"
# OpenSSL's own tools accept what msl-keystore wrote: the certificate chain and the S/MIME signatures.
e=$ks/enclaves/camera_driver
openssl verify -CAfile "$e/identity_ca.cert.pem" "$e/cert.pem" | grep -q ": OK" || fail "openssl verify rejects cert.pem"
for doc in permissions governance; do
  openssl smime -verify -text -in "$e/$doc.p7s" -CAfile "$e/permissions_ca.cert.pem" -out "$TMP/$doc.xml" 2>"$TMP/smime.err" ||
    fail "openssl smime -verify rejects $doc.p7s: $(cat "$TMP/smime.err")"
done
tr -d "\r" <"$TMP/permissions.xml" | cmp -s - "$e/permissions.xml" || fail "the signed permissions differ from permissions.xml"  # S/MIME text is CRLF
grep -q "<subject_name>CN=/camera_driver</subject_name>" "$TMP/permissions.xml" || fail "no grant for CN=/camera_driver"
export ROS_SECURITY_ENABLE=true ROS_SECURITY_KEYSTORE=$ks

expect() {  # expect CODE PATTERN COMMAND...: exit code and a line of its output
  local code=$1 pattern=$2 rc=0
  shift 2
  "$@" >"$TMP/out" 2>&1 || rc=$?
  [ "$rc" = "$code" ] || { cat "$TMP/out"; fail "$* exited $rc, expected $code"; }
  grep -q -- "$pattern" "$TMP/out" || { cat "$TMP/out"; fail "$*: no line matching '$pattern'"; }
  echo "ok (exit $rc): $(grep -m1 -- "$pattern" "$TMP/out")"
}
cfg=$SRC/config
ROS_SECURITY_STRATEGY=Enforce expect 2 "has no enclave /nav_fuser" \
  "$BIN/msl_nav_fuser" --config "$cfg/nav_fuser.yaml" --check-params
ROS_SECURITY_STRATEGY=Permissive expect 0 "running without security" \
  "$BIN/msl_nav_fuser" --config "$cfg/nav_fuser.yaml" --check-params
ROS_SECURITY_STRATEGY=Enforce expect 0 "parameters ok" \
  "$BIN/msl_ball_detector" --config "$cfg/ball_detector.yaml" --check-params
cp "$ks/enclaves/camera_driver/key.pem" "$ks/enclaves/ball_detector/key.pem"
ROS_SECURITY_STRATEGY=Enforce expect 2 "enclaves/ball_detector/key.pem: does not match" \
  "$BIN/msl_ball_detector" --config "$cfg/ball_detector.yaml" --check-params
sed -i 's/DENY/ALOW/' "$ks/enclaves/camera_driver/permissions.p7s"
ROS_SECURITY_STRATEGY=Enforce expect 2 "camera_driver/permissions.p7s: signature does not verify" \
  "$BIN/msl_ball_detector" --config "$cfg/ball_detector.yaml" --set node.enclave=/camera_driver --check-params
ROS_SECURITY_STRATEGY=enforce expect 2 "ROS_SECURITY_STRATEGY='enforce': expected Enforce or Permissive" \
  "$BIN/msl_ball_detector" --config "$cfg/ball_detector.yaml" --check-params
unset ROS_SECURITY_ENABLE ROS_SECURITY_KEYSTORE
expect 2 "has no enclave /robot_sim" "$BIN/msl-launch" "$SRC/config/deployments/sim.yaml" --dry-run --no-color \
  --set SECURITY=true --set KEYSTORE="$ks"
echo "PASS: bad keystores are named at start-up (Enforce exit 2, Permissive unsecured with a warning)"
