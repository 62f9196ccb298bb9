#!/usr/bin/env bash
# Invalid deployments are refused before anything starts (exit 2), each error with file:line and key; the shipped
# deployments validate (demo and example fully; the others only lack executables/configs not built yet).
# usage: validation.sh MSL_LAUNCH DOMAIN DEPLOYMENTS_DIR
source "$(dirname "$0")/common.sh"
launch=$1 domain=$2 deployments=$3
data=$here/data

expect_error() {  # FILE EXPECTED_SUBSTRING
  local file=$data/$1 rc=0
  "$launch" "$file" --dry-run --set domain_id="$domain" >"$work/out" 2>"$work/err" || rc=$?
  [ "$rc" -eq 2 ] || fail "$1: exit code $rc, expected 2"
  grep -qF "$file:$2" "$work/err" || fail "$1: expected '$file:$2' in: $(cat "$work/err")"
  echo "ok $1: $(grep -F "$file:" "$work/err" | head -1)"
  # Without --dry-run: nothing starts either.
  rc=0
  "$launch" "$file" --set domain_id="$domain" --set log_dir="$work/logs" >"$work/out" 2>"$work/err" || rc=$?
  [ "$rc" -eq 2 ] || fail "$1 (run): exit code $rc"
  grep -q "nothing started" "$work/err" || fail "$1: no 'nothing started'"
  [ ! -e "$work/logs" ] || fail "$1: the launcher got as far as creating its log_dir"
}
expect_error unknown_key.yaml "7: key 'processes.sub.respwan': unknown key; did you mean 'respawn'?"
expect_error missing_executable.yaml "6: key 'processes.detector.executable': executable 'msl_no_such_program' not found"
expect_error cycle.yaml "14: key 'processes.c.depends_on': dependency cycle: a -> b -> c -> a"
expect_error duplicate_name.yaml "7: key 'processes.twin.name': duplicate process name 'twin' (first defined at line 4)"

for ok in demo example; do
  rc=0
  "$launch" "$deployments/$ok.yaml" --dry-run --set domain_id="$domain" >"$work/out" 2>"$work/err" || rc=$?
  [ "$rc" -eq 0 ] || fail "$ok.yaml: exit $rc: $(cat "$work/err")"
  grep -q "^start order:" "$work/out" || fail "$ok.yaml: no plan"
  grep -q -- "--set node.domain_id=$domain" "$work/out" || fail "$ok.yaml: domain not passed"
  echo "ok $ok.yaml validates"
done
# The intended deployments: the only errors allowed are components not built yet.
for intended in sim robot dataset replay; do
  rc=0
  "$launch" "$deployments/$intended.yaml" --dry-run --set DATASET=/tmp --set domain_id="$domain" >"$work/out" 2>"$work/err" || rc=$?
  other=$(grep -F "$deployments/$intended.yaml:" "$work/err" | grep -vE "executable 'msl_[a-z_]+' not found|no such file: .*/config/[a-z_]+\.yaml" || true)
  [ -z "$other" ] || fail "$intended.yaml: $other"
  echo "ok $intended.yaml: exit $rc, $(grep -c "not found" "$work/err" || true) executables not built yet"
done
# A variable that must be given: dataset.yaml without DATASET.
rc=0
"$launch" "$deployments/dataset.yaml" --dry-run >"$work/out" 2>"$work/err" || rc=$?
[ "$rc" -eq 2 ] && grep -q "variable DATASET is not set" "$work/err" || fail "dataset.yaml without DATASET: $(cat "$work/err")"
echo "ok dataset.yaml needs DATASET: $(grep "DATASET" "$work/err" | head -1)"
echo "PASS: validation"
