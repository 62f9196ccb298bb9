#!/usr/bin/env bash
# Invalid deployments are refused before anything starts (exit 2), each error with file:line and key (the nodes'
# own parameter checks included); every shipped deployment validates.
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
# Every shipped deployment validates, each node's parameters included (--check-params).
dataset=$(cd "$deployments/../../.." && pwd)/shared/datasets/keeper_lob_s101
for shipped in sim robot dataset replay; do
  rc=0
  "$launch" "$deployments/$shipped.yaml" --dry-run --set DATASET="$dataset" --set RECORDING="$deployments/../player.yaml" \
    --set domain_id="$domain" >"$work/out" 2>"$work/err" || rc=$?
  [ "$rc" -eq 0 ] || fail "$shipped.yaml: exit $rc: $(cat "$work/err")"
  grep -q "parameters: checked with --check-params" "$work/out" || fail "$shipped.yaml: no parameter check in the plan"
  echo "ok $shipped.yaml validates"
done
# A misspelt key in a copy of robot.yaml: the camera driver's own schema rejects it, named by file, line, key.
sed 's/      v4l2.device: /      v4l2.devcie: /' "$deployments/robot.yaml" >"$work/robot.yaml"
line=$(grep -n "v4l2.devcie" "$work/robot.yaml" | cut -d: -f1)
sed -i "s|^    config: ../|    config: $deployments/../|" "$work/robot.yaml"
sed -i "s|\${DEPLOYMENT_DIR}/../robots|$deployments/../robots|" "$work/robot.yaml"
rc=0
"$launch" "$work/robot.yaml" --dry-run --set domain_id="$domain" >"$work/out" 2>"$work/err" || rc=$?
[ "$rc" -eq 2 ] || fail "misspelt robot.yaml: exit $rc: $(cat "$work/err")"
grep -qF "$work/robot.yaml:$line: key 'processes.camera_driver.params.v4l2.devcie': unknown key (msl_camera_driver)" \
  "$work/err" || fail "misspelt robot.yaml: $(cat "$work/err")"
echo "ok misspelt robot.yaml: $(head -1 "$work/err")"
# A node after a setup step is checked right before it starts: a bad key there fails it once, no respawn.
cat >"$work/respawn.yaml" <<YAML
name: badconfig
processes:
  - name: setup
    executable: /bin/true
    node_options: false
  - name: probe
    executable: msl_probe_sub
    params: {timeout_s: 5, no_such_key: 1}
    depends_on: {setup: completed}
    respawn: {policy: always, max_retries: 5, delay_s: 0.1}
    required: true
YAML
rc=0
"$launch" "$work/respawn.yaml" --set domain_id="$domain" --set log_dir="$work/badlog" >"$work/out" 2>&1 || rc=$?
grep -qF "$work/respawn.yaml:8: key 'processes.probe.params.no_such_key': unknown key (msl_probe_sub)" "$work/out" ||
  fail "no check before the start: $(tail -5 "$work/out")"
starts=$(grep -c "msl-launch: pid" "$work/badlog/probe.log" || true)
[ "$rc" -eq 1 ] && [ "$starts" -eq 0 ] || fail "exit $rc, started $starts times: $(tail -5 "$work/out")"
echo "ok a bad key after a setup step: exit $rc, never started, not respawned"
# A variable that must be given: dataset.yaml without DATASET.
rc=0
"$launch" "$deployments/dataset.yaml" --dry-run >"$work/out" 2>"$work/err" || rc=$?
[ "$rc" -eq 2 ] && grep -q "variable DATASET is not set" "$work/err" || fail "dataset.yaml without DATASET: $(cat "$work/err")"
echo "ok dataset.yaml needs DATASET: $(grep "DATASET" "$work/err" | head -1)"
echo "PASS: validation"
