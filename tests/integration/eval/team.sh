#!/usr/bin/env bash
# A team dataset (DATASET.md "Team datasets") end to end through the command-line tools:
#   msl_scene_export --team   keeper_lob (robot1) and keeper_lob_side (robot2, its clock 5 ms ahead)
#   msl-eval TEAM             each robot alone and fused: the team within the team deployment's limits
#                             (0.05 m at 10 frames, 0.02 m last) with no localisation covariance, within 2x
#                             of them with the shipped 5 cm / 0.005 rad; better than the side robot alone
#   msl_landing_crlb TEAM     each robot's bound alone and the team's, below either
#   bad input                 a team.yaml naming a missing robot folder: exit 1 naming it; a team key on a
#                             single-robot folder: exit 2
# usage: team.sh BIN SOURCE_DIR
source "$(dirname "$0")/../lib.sh"
BIN=$1 SRC=$2
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
le() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a != "-" && a + 0 <= b + 0) }'; }
# comparison.txt row of WHO ("team (fused)", "robot2 alone"): e5 e10 e20 elast
errors_of() { awk -v who="$2" 'index($0, who) { sub(/.* frames +/, ""); gsub(/ \/ /, " "); print; exit }' "$1"; }

"$BIN/msl_scene_export" --team "$TMP/team" "$SRC/config/scenarios/keeper_lob.yaml" \
  "$SRC/config/scenarios/keeper_lob_side.yaml" --clock-offset-ns robot2=5000000 --time-zero-ns 1000000000000 ||
  fail "msl_scene_export --team failed"
grep -q 'robot2: 5000000' "$TMP/team/team.yaml" || fail "team.yaml lacks robot2's clock offset"

no_loc=(--set trajectory_estimator.observations.localisation_position_sigma_m=0
  --set trajectory_estimator.observations.localisation_heading_sigma_rad=0)
"$BIN/msl-eval" "$TMP/team" --config-dir "$SRC/config" "${no_loc[@]}" --out "$TMP/eval" >"$TMP/eval.out" 2>&1 ||
  { cat "$TMP/eval.out"; fail "msl-eval on the team folder failed"; }
cat "$TMP/eval.out"
for d in robot1 robot2 team; do
  for f in tracks.csv metrics.json report.html; do [ -s "$TMP/eval/$d/$f" ] || fail "msl-eval wrote no $d/$f"; done
done
read -r t5 t10 t20 tlast <<<"$(errors_of "$TMP/eval/comparison.txt" "team (fused)")"
read -r s5 s10 s20 slast <<<"$(errors_of "$TMP/eval/comparison.txt" "robot2 alone")"
read -r k5 k10 k20 klast <<<"$(errors_of "$TMP/eval/comparison.txt" "robot1 alone")"
echo "team: $t5 / $t10 / $t20 / $tlast m; keeper alone $k5 / $k10 / $k20 / $klast m; side alone $s5 / $s10 / $s20 / $slast m"
le "$t10" 0.05 || fail "team landing error at 10 frames $t10 m > 0.05 m"
le "$tlast" 0.02 || fail "team landing error on the last frame $tlast m > 0.02 m"
le "$t20" "$(awk -v s="$s20" 'BEGIN { print s / 4 }')" || fail "team at 20 frames $t20 m is not 4x better than the side robot alone ($s20 m)"

# The shipped defaults: each robot's observations carry 5 cm / 0.005 rad of localisation error.
"$BIN/msl-eval" "$TMP/team" --config-dir "$SRC/config" --out "$TMP/eval_loc" >"$TMP/eval_loc.out" 2>&1 ||
  { cat "$TMP/eval_loc.out"; fail "msl-eval (shipped defaults) on the team folder failed"; }
read -r l5 l10 l20 llast <<<"$(errors_of "$TMP/eval_loc/comparison.txt" "team (fused)")"
echo "team with the localisation covariance: $l5 / $l10 / $l20 / $llast m"
le "$l10" 0.10 && le "$llast" 0.04 || fail "team with the localisation covariance: $l10 / $llast m (limits 0.10 / 0.04)"

"$BIN/msl_landing_crlb" "$TMP/team" --frames 10 --known-cd >"$TMP/crlb.out" 2>&1 ||
  { cat "$TMP/crlb.out"; fail "msl_landing_crlb on the team folder failed"; }
cat "$TMP/crlb.out"
bound() { grep -A1 "^$1" "$TMP/crlb.out" | sed -n 's/^crlb_landing_sigma_m [0-9]* //p'; }
b1=$(bound "robot1 alone") b2=$(bound "robot2 alone") bt=$(bound "team of 2")
[ -n "$b1" ] && [ -n "$b2" ] && [ -n "$bt" ] || fail "msl_landing_crlb printed no bound for each robot and the team"
awk -v t="$bt" -v a="$b1" -v b="$b2" 'BEGIN { exit !(t < a && t < b) }' ||
  fail "the team bound $bt m is not below each robot's alone ($b1, $b2 m)"

# Bad input is named.
printf 'robots: [robot1, robot3]\n' >"$TMP/team/team.yaml"
rc=0
"$BIN/msl-eval" "$TMP/team" --config-dir "$SRC/config" --out "$TMP/bad" >"$TMP/bad.out" 2>&1 || rc=$?
[ "$rc" = 1 ] && grep -q 'team.yaml:1: .*no folder' "$TMP/bad.out" ||
  { cat "$TMP/bad.out"; fail "msl-eval on a team.yaml naming a missing robot: exit $rc"; }
rc=0
"$BIN/msl_landing_crlb" "$TMP/team" >"$TMP/bad_crlb.out" 2>&1 || rc=$?
[ "$rc" = 1 ] && grep -q 'no folder' "$TMP/bad_crlb.out" || { cat "$TMP/bad_crlb.out"; fail "msl_landing_crlb: exit $rc"; }
rc=0
"$BIN/msl-eval" "$TMP/team/robot1" --config-dir "$SRC/config" --set team_estimator.latency_s=0.2 \
  >"$TMP/single.out" 2>&1 || rc=$?
[ "$rc" = 2 ] && grep -q 'not a team folder' "$TMP/single.out" || { cat "$TMP/single.out"; fail "team key on one robot: exit $rc"; }
echo "PASS: team dataset export, msl-eval and msl_landing_crlb"
