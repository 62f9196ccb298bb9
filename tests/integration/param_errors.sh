#!/usr/bin/env bash
# Bad configuration: non-zero exit, and a message naming the file, the line and the key.
# usage: param_errors.sh BIN DATA_DIR
source "$(dirname "$0")/lib.sh"
bin=$1 data=$2
check() {
  local file=$1 pattern=$2 out rc=0
  out=$("$bin/msl_probe_pub" --config "$data/$file" 2>&1 >/dev/null) || rc=$?
  [ "$rc" -eq 2 ] || fail "$file: expected exit 2, got $rc ($out)"
  echo "$out" | grep -qE "$pattern" || fail "$file: message '$out' does not match '$pattern'"
  echo "ok: $file -> $out"
}
check malformed.yaml "malformed\.yaml:5: .*malformed YAML: end of sequence flow not found"
check unknown_key.yaml "unknown_key\.yaml:3: .*key 'rate_hzz': unknown key"
check wrong_type.yaml "wrong_type\.yaml:2: .*key 'rate_hz': expected double, got 'fast'"
check out_of_range.yaml "out_of_range\.yaml:3: .*key 'node.domain_id': value 999 outside \[0, 232\]"
check bad_choice.yaml "bad_choice\.yaml:2: .*key 'node.transport': 'carrier_pigeon' is not one of"
out=$("$bin/msl_probe_pub" --config "$data/does_not_exist.yaml" 2>&1) && fail "missing file accepted"
echo "$out" | grep -q "does_not_exist.yaml: .*cannot open" || fail "missing file: '$out'"
out=$("$bin/msl_probe_pub" --set rate_hz=-3 2>&1) && fail "--set out of range accepted"
echo "$out" | grep -q "\-\-set rate_hz=-3: .*key 'rate_hz': value -3 outside" || fail "--set: '$out'"
out=$("$bin/msl_probe_pub" --help) || fail "--help exit $?"
echo "$out" | grep -q "rate_hz (double, default 30" || fail "--help lacks rate_hz: $out"
echo "$out" | grep -q "node.domain_id (int" || fail "--help lacks node.domain_id"
echo "PASS: parameter errors"
