#!/usr/bin/env bash
# Bad dataset folders, tried as a new user would (msl-eval, and dataset.yaml's --dry-run): every required
# stream missing or empty, NaN, stamps out of order or duplicated, a truncated or corrupt file is an error naming the file
# (exit 1; the launcher's check exits 2); a corrupt image in the middle is named, counted in metrics.json and
# report.html, and the run goes on; missing ground truth is a one-line notice.
# usage: bad_datasets.sh BIN SOURCE_DIR
source "$(dirname "$0")/../lib.sh"
BIN=$1 SRC=$2
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
"$BIN/msl_scene_export" "$SRC/config/scenarios/keeper_lob.yaml" "$TMP/good" --duration 1.2 >/dev/null ||
  fail "msl_scene_export failed"
"$BIN/msl-eval" "$TMP/good" --out "$TMP/good.out" >/dev/null 2>&1 || fail "msl-eval fails on the good dataset"

n=0
# case NAME EXPECTED_EXIT PATTERN EDIT...: a copy of the good dataset, edited by the shell commands EDIT (run
# inside it), then msl-eval; its exit code and a line of its output are checked.
case_() {
  local name=$1 code=$2 pattern=$3 rc=0
  shift 3
  rm -rf "$TMP/d" && cp -r "$TMP/good" "$TMP/d"
  (cd "$TMP/d" && eval "$*")
  "$BIN/msl-eval" "$TMP/d" --out "$TMP/d.out" >"$TMP/out" 2>&1 || rc=$?
  [ "$rc" = "$code" ] || { cat "$TMP/out"; fail "$name: msl-eval exited $rc, expected $code"; }
  grep -q -- "$pattern" "$TMP/out" || { cat "$TMP/out"; fail "$name: no line matching '$pattern'"; }
  echo "ok $name (exit $rc): $(grep -m1 -- "$pattern" "$TMP/out")"
  n=$((n + 1))
}
case_ "no imu0" 1 "imu0/data.csv missing or empty" rm -r imu0
case_ "empty imu0" 1 "imu0/data.csv missing or empty" "head -1 imu0/data.csv > x && mv x imu0/data.csv"
case_ "no joints0" 1 "joints0/data.csv missing or empty" rm -r joints0
case_ "NaN in imu0" 1 "imu0/data.csv:5: not a number" "sed -i '5s/,[^,]*\$/,nan?/' imu0/data.csv"
case_ "joints out of order" 1 "joints0/data.csv.*not strictly increasing" \
  "awk 'NR == 4 { held = \$0; next } { print } NR == 5 { print held }' joints0/data.csv > x && mv x joints0/data.csv"
case_ "duplicated imu0 stamp" 1 "imu0/data.csv.*not strictly increasing" \
  "awk 'NR == 6 { print } { print }' imu0/data.csv > x && mv x imu0/data.csv"
case_ "truncated imu0" 1 "imu0/data.csv:" "truncate -s -20 imu0/data.csv"
case_ "no cam0 list" 1 "cam0/data.csv" rm cam0/data.csv
case_ "empty cam0 list" 1 "lists no images" "head -1 cam0/data.csv > x && mv x cam0/data.csv"
case_ "no cam0 sensor.yaml" 1 "cam0/sensor.yaml" rm cam0/sensor.yaml
case_ "no ground truth" 0 "no ground truth (ball0/data.csv)" rm -r ball0
mid=$(sed -n 15p "$TMP/good/cam0/data.csv" | cut -d, -f2)
case_ "corrupt image" 0 "skipped: unreadable or corrupt image .*$mid" "head -c 3000 cam0/data/$mid > x && mv x cam0/data/$mid"
grep -q "\"frames_unreadable\": 1" "$TMP/d.out/metrics.json" || fail "metrics.json does not count the corrupt image"
grep -q "\"unreadable_images\": \[\"unreadable or corrupt image .*$mid\"\]" "$TMP/d.out/metrics.json" ||
  fail "metrics.json does not name the corrupt image"
grep -q "1 image(s) skipped" "$TMP/d.out/report.html" || fail "report.html does not name the corrupt image"
# The same folder without imu0 through dataset.yaml: refused before anything starts (it used to wait forever).
rm -rf "$TMP/d" && cp -r "$TMP/good" "$TMP/d" && rm -r "$TMP/d/imu0"
rc=0
"$BIN/msl-launch" "$SRC/config/deployments/dataset.yaml" --set DATASET="$TMP/d" --dry-run --no-color >"$TMP/out" 2>&1 || rc=$?
[ "$rc" = 2 ] && grep -q "imu0/data.csv missing or empty" "$TMP/out" ||
  { cat "$TMP/out"; fail "dataset.yaml --dry-run on a folder without imu0: exit $rc"; }
echo "ok dataset.yaml without imu0 (exit 2): $(grep -m1 "imu0/data.csv missing" "$TMP/out")"
echo "PASS: $((n + 1)) bad datasets named"
