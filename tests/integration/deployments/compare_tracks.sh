#!/usr/bin/env bash
# Compares the tracks of a live run (msl-export of its recording) with msl-eval's tracks.csv on the same data:
# the frame of the first track message and, at every frame both have, the predicted impact point of the
# track that lived longest. Live stamps are the dataset's plus OFFSET_NS (the deployment's time base).
# usage: compare_tracks.sh EVAL_TRACKS_CSV LIVE_TRACKS_CSV OFFSET_NS CAM0_DATA_CSV LABEL [MAX_FRAMES] [MAX_M]
#        [MIN_MEASUREMENTS]
# exit 0 within max_frames (default 2) and max_m (default 0.05) at every common frame whose msl-eval track has
# at least MIN_MEASUREMENTS (default 0: all); 1 otherwise (reasons on stderr).
set -euo pipefail
eval_csv=$1 live_csv=$2 offset=$3 cam=$4 label=$5 max_frames=${6:-2} max_m=${7:-0.05} min_meas=${8:-0}
# Integer stamps above 2^53: awk's doubles would round them, so stamps become 0.1 ms keys here with bash's
# 64-bit arithmetic (a video source's i/fps stamps and a dataset's can differ by a nanosecond).
keyed=$(mktemp -d)
trap 'rm -rf "$keyed"' EXIT
key() {  # FILE OFFSET -> FILE with the first column as (stamp - offset) in 0.1 ms
  while IFS=, read -r stamp rest; do
    [[ "$stamp" == \#* ]] && continue
    echo "$(((stamp - $2 + 50000) / 100000)),$rest"
  done <"$1"
}
key "$cam" 0 >"$keyed/cam"
key "$eval_csv" 0 >"$keyed/eval"
key "$live_csv" "$offset" >"$keyed/live"
awk -F, -v label="$label" -v max_frames="$max_frames" -v max_m="$max_m" -v min_meas="$min_meas" '
  FNR == 1 && FILENAME != prev { file++; prev = FILENAME }
  file == 1 { frame[$1] = FNR - 1; next }           # cam0/data.csv: stamp -> frame index
  {
    k = file - 1                                      # 1 = msl-eval, 2 = live
    if (!(k in first)) first[k] = $1
    rows[k, $2]++
    x[k, $1, $2] = $12; y[k, $1, $2] = $13; seen[k, $1, $2] = 1; meas[k, $1, $2] = $4
  }
  END {
    for (key in rows) { split(key, p, SUBSEP); if (rows[key] > best[p[1]]) { best[p[1]] = rows[key]; id[p[1]] = p[2] } }
    bad = 0
    if (!(1 in first) || !(2 in first)) { print "FAIL: " label ": no track in " (1 in first ? "the live run" : "msl-eval") > "/dev/stderr"; exit 1 }
    f1 = (first[1] in frame) ? frame[first[1]] : -1; f2 = (first[2] in frame) ? frame[first[2]] : -1
    if (f1 < 0 || f2 < 0) { print "FAIL: " label ": a first track stamp is no image stamp (offset wrong?)" > "/dev/stderr"; exit 1 }
    d = f1 - f2; if (d < 0) d = -d
    n = 0; worst = 0
    for (key in seen) {
      split(key, p, SUBSEP)
      if (p[1] != 1 || p[3] != id[1] || !((2, p[2], id[2]) in seen)) continue
      common++
      if (meas[1, p[2], p[3]] + 0 < min_meas + 0) continue
      dx = x[1, p[2], id[1]] - x[2, p[2], id[2]]; dy = y[1, p[2], id[1]] - y[2, p[2], id[2]]
      e = sqrt(dx * dx + dy * dy); n++; if (e > worst) worst = e
    }
    printf "%s: first track at frame %d (msl-eval) and %d (live); ball track %d rows (msl-eval) and %d (live), " \
           "%d frames in common, impact points at most %.4f m apart (%d frames with >= %d measurements)\n",
           label, f1, f2, best[1], best[2], common, worst, n, min_meas
    if (d > max_frames) { print "FAIL: " label ": first track " d " frames apart (limit " max_frames ")" > "/dev/stderr"; bad = 1 }
    if (common < best[1] / 2) { print "FAIL: " label ": only " common " common frames of " best[1] > "/dev/stderr"; bad = 1 }
    if (n == 0) { print "FAIL: " label ": no common frame to compare" > "/dev/stderr"; bad = 1 }
    if (worst > max_m) { print "FAIL: " label ": impact points " worst " m apart (limit " max_m ")" > "/dev/stderr"; bad = 1 }
    exit bad
  }' "$keyed/cam" "$keyed/eval" "$keyed/live"
