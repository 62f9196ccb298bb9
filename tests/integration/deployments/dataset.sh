#!/usr/bin/env bash
# config/deployments/dataset.yaml on a foreign dataset folder, started as a user does: it ends by itself at the
# end of the images with exit 0, and the /ball/tracks it recorded agree with msl-eval on the same folder
# (first track within 2 frames, impact points within 5 cm at every common frame).
# usage: dataset.sh BIN SOURCE_DIR DATASET DOMAIN
source "$(dirname "$0")/../lib.sh"
bin=$1 src=$2 dataset=$3 domain=$4
[ -f "$dataset/cam0/data.csv" ] || fail "no dataset at $dataset"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
rc=0
timeout 120 "$bin/msl-launch" "$src/config/deployments/dataset.yaml" --no-color --set DATASET="$dataset" \
  --set domain_id="$domain" --set RECORDING="$work/dataset.mcap" --set log_dir="$work/log" >"$work/launch.out" 2>&1 ||
  rc=$?
tail -12 "$work/launch.out"
[ "$rc" -eq 0 ] || fail "msl-launch dataset.yaml: exit $rc"
grep -q "all 6 processes ended cleanly" "$work/launch.out" || fail "not every process ended cleanly"
grep -q "required process camera_driver ended (exit code 0)" "$work/launch.out" ||
  fail "the run did not end at the end of the images"
# The deployment's time base: robot_sim and the camera put the first image at time zero.
# (awk reads to the end: `| head -1` could SIGPIPE the writer, and pipefail would end the test without a word)
time_zero=$(awk '!done && match($0, /time zero [0-9]+ ns/) { split(substr($0, RSTART, RLENGTH), w, " "); print w[3]; done = 1 }' \
  "$work/log/robot_sim.log")
first_image=$(awk -F, '!done && !/^#/ { print $1; done = 1 }' "$dataset/cam0/data.csv")
[ -n "$time_zero" ] && [ -n "$first_image" ] || fail "no time zero in robot_sim.log"
"$bin/msl-eval" "$dataset" --out "$work/eval" >"$work/eval.out" 2>&1 || fail "msl-eval: $(tail -3 "$work/eval.out")"
"$bin/msl-export" "$work/dataset.mcap" --topic /ball/tracks --csv "$work/live.csv" >/dev/null ||
  fail "msl-export of the recording"
"$(dirname "$0")/compare_tracks.sh" "$work/eval/tracks.csv" "$work/live.csv" $((time_zero - first_image)) \
  "$dataset/cam0/data.csv" "dataset.yaml vs msl-eval on $(basename "$dataset")"
echo "PASS: dataset.yaml"
