#!/usr/bin/env bash
# Fault test: the namespace pipeline of netns_e2e.sh on a two-kick scenario (keeper_lob's lob at 0.3 s and again
# at 4.5 s, 7 s long; written to the work folder, nothing added to config/). From scenario time 2.0 s to 4.0 s
# the cables of two "containers" are pulled (bridge end of the veth down): ball_detector's and msl_recorder's.
# PASS needs:
#  - recovery: flight 1 (before the cut) and flight 2 (after it) both tracked, flight 2's landing error at the
#    last frame before impact <= 0.15 m, no false track; confirmed track rows stamped after the cut (the
#    estimator works on the detector's output again);
#  - the recorder lost nothing from before the cut: every camera frame, joint state and IMU sample stamped
#    more than 0.1 s before the cut (certainly sent before it) is in its file. "What the publishers sent" is taken from a second recorder ("ref", in an
#    eighth namespace whose cable stays in) that must itself hold every frame the camera published (the
#    renderer may skip frames on a loaded machine, so stamps alone do not say what was sent): the two files'
#    stamps before the cut are identical. The cut recorder's file is closed and records again after the cut.
# usage: netns_fault.sh BIN_DIR DOMAIN      (root; exit 77 = skipped when not root or without `ip netns`)
source "$(dirname "$0")/netns_lib.sh"
[ $# -eq 2 ] || { echo "usage: $0 BIN_DIR DOMAIN" >&2; exit 2; }
bin=$(cd "$1" && pwd) domain=$2
cfg=$(cd "$(dirname "$0")/../../config" && pwd)
max_error_m=${MAX_ERROR_M:-0.15}
cut_from_s=2.0 cut_to_s=4.0 margin_s=4
cut_roles=(det rec)
require_netns
WORK=$(mktemp -d /tmp/msl_netns_fault.XXXXXX)
netns_init "$domain"
trap netns_cleanup EXIT
trap 'exit 130' INT TERM

scenario=$WORK/keeper_lob_twice.yaml
kick='  - {time_s: 0.3, position_m: [-3.5, 0.6, 0.11], speed_mps: 9.2, elevation_deg: 38.0, azimuth_deg: 177.0}'
grep -qxF -- "$kick" "$cfg/scenarios/keeper_lob.yaml" || fail "keeper_lob.yaml's kick changed; update $0"
# (its robot description stays the shipped one: the copy lives elsewhere, so the path becomes absolute)
sed -e 's/^name: keeper_lob$/name: keeper_lob_twice/' -e 's/^duration_s: .*/duration_s: 7.0/' \
  -e "s|^robot_description: \.\./robots/|robot_description: $cfg/robots/|" \
  "$cfg/scenarios/keeper_lob.yaml" | awk -v k="$kick" '{print} $0 == k {sub(/time_s: 0.3,/, "time_s: 4.5,", k); print k}' \
  >"$scenario"
[ "$(grep -c 'time_s: ' "$scenario")" -eq 2 ] || fail "could not write the two-kick scenario"

# sleep_until NS (wall clock).
sleep_until() { local d; d=$(awk -v t="$1" -v n="$(date +%s%N)" 'BEGIN {d = (t - n) / 1e9; if (d < 0) d = 0; printf "%.3f", d}'); sleep "$d"; }
ns_at() { awk -v z="$TIME_ZERO_NS" -v s="$1" 'BEGIN {printf "%.0f", z + s * 1e9}'; }

pipeline_start "$bin" "$cfg" "$scenario" "$margin_s"
# The reference recorder: same topics as the checks, link never cut. Started within the start-up margin.
netns_add ref 8
netns_run ref "$WORK/ref.out" "$WORK/ref.err" "$bin/msl_recorder" --config "$cfg/recorder.yaml" \
  --set node.transport=udp --set node.domain_id="$domain" --set output="$WORK/ref.mcap" \
  --set 'topics=[/camera/image_raw, /robot/joint_states, /robot/imu, /ball/tracks]'
PID_REF=$!
cut_from_ns=$(ns_at "$cut_from_s")
cut_to_ns=$(ns_at "$cut_to_s")
sleep_until "$cut_from_ns"
t_down=$(date +%s%N)
for r in "${cut_roles[@]}"; do netns_link "$r" down; done
bytes_down=$(netns_bytes nav)
sleep_until "$cut_to_ns"
bytes_up=$(netns_bytes nav)
for r in "${cut_roles[@]}"; do netns_link "$r" up; done
t_up=$(date +%s%N)
# The cut as it really was: from the first `down` to the last `up`.
cut_from_ns=$t_down cut_to_ns=$t_up
rel() { awk -v a="$1" -v z="$TIME_ZERO_NS" 'BEGIN {printf "%.3f", (a - z) / 1e9}'; }
echo "netns_fault: links of ${cut_roles[*]} down from scenario t = $(rel "$t_down") s to $(rel "$t_up") s;" \
  "meanwhile an uncut namespace (nav) received $(awk -v a="${bytes_down% *}" -v b="${bytes_up% *}" 'BEGIN {printf "%.2f", (b - a) / 1e6}') MB"
pipeline_finish 40
rc=0
stop_pid "$PID_REF" 8 || rc=$?
[ "$rc" -eq 0 ] || problem "reference recorder exit code $rc"
pipeline_summary
grep -h "^recorder: /" "$WORK/ref.out" | sed 's/^recorder:/ref recorder:/'

for f in rec ref; do
  "$bin/msl-export" "$WORK/$f.mcap" --list >"$WORK/$f.list" || problem "msl-export --list $f.mcap: $(cat "$WORK/$f.list")"
  grep -q "status: closed" "$WORK/$f.list" || problem "$f.mcap not closed"
  "$bin/msl-export" "$WORK/$f.mcap" --topic /ball/tracks --csv "$WORK/$f.tracks.csv" --dataset "$WORK/$f.ds" --data-only \
    >"$WORK/$f.export" || problem "msl-export $f.mcap: $(cat "$WORK/$f.export")"
done
cat "$WORK/rec.list"

# before FILE: the stamps (first column) of what was certainly sent before the cut: stamped more than
# guard_s before it (a sample goes out a few ms after its stamp: the renderer draws the frame first, so the
# frame stamped just before the cut may still be on its way, or not yet sent, when the cable is pulled).
# after FILE: stamped after the cut.
guard_s=0.1
before() { awk -F, -v c="$cut_from_ns" -v g="$guard_s" 'NR > 1 && $1 + 0 < c - g * 1e9 {print $1}' "$1" 2>/dev/null || true; }
after() { awk -F, -v u="$cut_to_ns" 'NR > 1 && $1 + 0 > u + 0 {print $1}' "$1" 2>/dev/null || true; }
# same_before NAME CSV: "rec ref missing extra" counts of stamps before the cut.
same_before() {
  before "$WORK/rec.ds/$1/data.csv" | sort -u >"$WORK/$1.rec.before"
  before "$WORK/ref.ds/$1/data.csv" | sort -u >"$WORK/$1.ref.before"
  echo "$(wc -l <"$WORK/$1.rec.before") $(wc -l <"$WORK/$1.ref.before")" \
    "$(comm -13 "$WORK/$1.rec.before" "$WORK/$1.ref.before" | wc -l) $(comm -23 "$WORK/$1.rec.before" "$WORK/$1.ref.before" | wc -l)"
}
read -r img_rec img_ref img_missing img_extra < <(same_before cam0)
read -r jnt_rec jnt_ref jnt_missing jnt_extra < <(same_before joints0)
read -r imu_rec imu_ref imu_missing imu_extra < <(same_before imu0)
img_after=$(after "$WORK/rec.ds/cam0/data.csv" | wc -l)
img_after_ref=$(after "$WORK/ref.ds/cam0/data.csv" | wc -l)
img_during=$(awk -F, -v c="$cut_from_ns" -v u="$cut_to_ns" 'NR > 1 && $1 + 0 >= c + 0 && $1 + 0 <= u + 0' "$WORK/rec.ds/cam0/data.csv" | wc -l)
published=$(awk '$1 == "camera_driver:" {print $3}' "$WORK/cam.out")
skipped=$(awk '$1 == "camera_driver:" {print $6}' "$WORK/cam.out" | tr -d ,)
ref_images=$(count_in "$WORK/ref.list" /camera/image_raw)
rec_images=$(count_in "$WORK/rec.list" /camera/image_raw)
joints_pub=$(awk '$1 == "robot_sim:" {print $3}' "$WORK/sim.out")
ref_joints=$(count_in "$WORK/ref.list" /robot/joint_states)
rec_candidates=$(count_in "$WORK/rec.list" /ball/candidates)
rec_tracks=$(count_in "$WORK/rec.list" /ball/tracks)
est_frames=$(grep -ho "frames [0-9]* processed" "$WORK/est.err" | awk '{print $2}' | tail -1)
rep_tracks=$(awk '$1 == "sim_report:" {print $2}' "$WORK/rep.out")
# Track rows (confirmed: ml/ekf) stamped after the link came back.
# The reference recorder's copy: its link never went down, so it sees what the estimator published.
rows_after=$(awk -F, -v u="$cut_to_ns" 'NR > 1 && $1 + 0 > u + 0 && ($3 == "ml" || $3 == "ekf")' "$WORK/ref.tracks.csv" | wc -l)
msgs_after=$(after "$WORK/ref.tracks.csv" | sort -u | wc -l)
for f in 1 2; do
  eval "track$f=\$(report_field \"\$WORK/rep.out\" $f track)"
  eval "elast$f=\$(report_field \"\$WORK/rep.out\" $f elast)"
  eval "false$f=\$(report_field \"\$WORK/rep.out\" $f false)"
  eval "ftt$f=\$(report_field \"\$WORK/rep.out\" $f frames)"
done

echo "netns_fault: camera published ${published:-?} frames (renderer skipped ${skipped:-?}); reference recorder" \
  "${ref_images:-?} images, ${ref_joints:-?}/${joints_pub:-?} joint states"
echo "netns_fault: cut recorder, sent more than $guard_s s before the cut: images ${img_rec:-?}/${img_ref:-?} (missing ${img_missing:-?}," \
  "extra ${img_extra:-?}), joint states ${jnt_rec:-?}/${jnt_ref:-?} (missing ${jnt_missing:-?}), imu" \
  "${imu_rec:-?}/${imu_ref:-?} (missing ${imu_missing:-?}); during the cut $img_during images; after it" \
  "$img_after/$img_after_ref images; total ${rec_images:-?} images, ${rec_candidates:-?} candidates," \
  "${rec_tracks:-?} track messages"
echo "netns_fault: recovery: estimator processed ${est_frames:-?} detector outputs, sim_report ${rep_tracks:-?} track" \
  "messages; after the cut ${rows_after} confirmed track rows in ${msgs_after} track messages;" \
  "flight 1 track ${track1:-?} (${ftt1:-?} frames) error@last ${elast1:-?} m, false ${false1:-?};" \
  "flight 2 track ${track2:-?} (${ftt2:-?} frames) error@last ${elast2:-?} m, false ${false2:-?} (limit $max_error_m m)"

check ge "${published:-0}" 1 -- "camera published nothing"
# Images are best effort (ARCHITECTURE.md QoS): the uncut reference may miss one in a hundred on a loaded
# machine; it stays the reference for the rest, and an image it missed is not "extra" in the cut recorder.
check ge "$((${ref_images:-0} * 100))" "$((${published:-1} * 99))" -- "reference recorder has ${ref_images:-0} of ${published:-?} images: no reference"
check ge "${ref_joints:-0}" "${joints_pub:-1}" -- "reference recorder has ${ref_joints:-0} of ${joints_pub:-?} joint states"
check ge "${img_ref:-0}" 1 -- "no image before the cut"
missing_at=$(comm -13 "$WORK/cam0.rec.before" "$WORK/cam0.ref.before" |
  awk -v c="$cut_from_ns" '{printf "%s%.0f", (NR > 1 ? " " : ""), ($1 - c) / 1e6}')
check test "${img_missing:-1}" = 0 -- "cut recorder lost ${img_missing:-?} of ${img_ref:-?} images sent before the cut" \
  "(at ${missing_at:-?} ms from the cut)"
check ge "$((${published:-0} - ${ref_images:-0}))" "${img_extra:-1}" -- "cut recorder has ${img_extra:-?} images before the cut that the reference lacks, more than it lost"
check test "${jnt_missing:-1}" = 0 -a "${jnt_extra:-1}" = 0 -a "${jnt_ref:-0}" != 0 -- "cut recorder lost ${jnt_missing:-?} of ${jnt_ref:-?} joint states sent before the cut"
check test "${imu_missing:-1}" = 0 -a "${imu_extra:-1}" = 0 -a "${imu_ref:-0}" != 0 -- "cut recorder lost ${imu_missing:-?} of ${imu_ref:-?} imu samples sent before the cut"
# After the cut the recorder records again: at least 90 % of what the reference got then.
check ge "$img_after" $((img_after_ref * 9 / 10)) -- "cut recorder got only $img_after of $img_after_ref images after the link came back"
check test "${track1:-none}" != none -- "flight 1 (before the cut) not tracked"
check test "${track2:-none}" != none -- "flight 2 (after the cut) not tracked: no recovery"
check test "${false1:-x}" = 0 -a "${false2:-x}" = 0 -- "false tracks: flight 1 ${false1:-?}, flight 2 ${false2:-?}"
check ge "$rows_after" 1 -- "no confirmed track published after the link came back"
check le_float "$elast2" "$max_error_m" -- "flight 2 landing error at the last frame before impact ${elast2:-?} m > $max_error_m m"
finish_checks netns_fault "cut recorder kept all $img_ref images, $jnt_ref joint states, $imu_ref imu samples sent" \
  "before the 2 s cut; after it flight 2 tracked (track $track2, error@last $elast2 m), $rows_after confirmed" \
  "track rows, no false track"
