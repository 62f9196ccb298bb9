#!/usr/bin/env bash
# config/deployments/team.yaml started for real: the keeper's and a side robot's pipelines under /robot1 and
# /robot2 and the team estimator, 17 processes on one domain. Judged on the reports it prints at the end:
# every pipeline tracks the flight; the fused track's landing error 10 camera frames after the kick, after 20
# and on the last frame within issue 16's limits (0.05 / 0.02 / 0.02 m) and, 10 frames after the kick, below
# each robot's alone; the recorder wrote both robots' observations and the team's tracks, dropping none.
# With SIGMA=0.05 (the robots' observations carry a 5 cm / 0.005 rad self-localisation covariance) the fused
# track must still be within 2x those limits.
# usage: team.sh BIN SOURCE_DIR DOMAIN
source "$(dirname "$0")/../lib.sh"
bin=$1 src=$2 domain=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# row REPORT: the first flight's row of that process's table in the launch output.
row() { sed -nE "s/^\[$1\] +//p" "$work/launch.out" | awk '!done && $1 == 1 && $2 ~ /^[0-9.]+$/ { print; done = 1 }'; }
# check A OP B: awk comparison of two numbers, failing with a message.
check() { awk -v a="$1" -v b="$3" "BEGIN { exit !(a $2 b) }" || fail "$4 ($1 $2 $3 does not hold)"; }

run() {
  local sigma_m=$1 sigma_rad=$2 scale=$3
  rc=0
  timeout 150 "$bin/msl-launch" "$src/config/deployments/team.yaml" --no-color --set domain_id="$domain" \
    --set RECORDING="$work/team-$sigma_m.mcap" --set ROBOT1_FILE="$work/robot1.yaml" \
    --set ROBOT2_FILE="$work/robot2.yaml" --set log_dir="$work/log" \
    --set LOCALISATION_SIGMA_M="$sigma_m" --set LOCALISATION_SIGMA_RAD="$sigma_rad" >"$work/launch.out" 2>&1 || rc=$?
  grep -E "^\[(robot[12]|team)_report\] .*(flight|[0-9] )" "$work/launch.out" || true
  [ "$rc" -eq 0 ] || { tail -30 "$work/launch.out"; fail "msl-launch team.yaml: exit $rc"; }
  grep -q "all 17 processes ended cleanly" "$work/launch.out" || fail "not every process ended cleanly"
  local r1 r2 team
  r1=$(row robot1_report) r2=$(row robot2_report) team=$(row team_report)
  for r in r1 r2 team; do
    [ -n "${!r}" ] || fail "$r: no flight row"
    [ "$(flight_col "${!r}" track)" != none ] || fail "$r: no track followed the ball"
  done
  check "$(flight_col "$team" frames)" "<=" 5 "team: tracked within 5 frames"
  check "$(flight_col "$team" e10)" "<=" "$(awk -v s="$scale" 'BEGIN { print 0.05 * s }')" "team: error 10 frames after the kick"
  check "$(flight_col "$team" e20)" "<=" "$(awk -v s="$scale" 'BEGIN { print 0.02 * s }')" "team: error 20 frames after the kick"
  check "$(flight_col "$team" elast)" "<=" "$(awk -v s="$scale" 'BEGIN { print 0.02 * s }')" "team: error on the last frame"
  if [ "$scale" = 1 ]; then
    check "$(flight_col "$team" e10)" "<" "$(flight_col "$r1" e10)" "team below robot1 alone 10 frames after the kick"
    check "$(flight_col "$team" e10)" "<" "$(flight_col "$r2" e10)" "team below robot2 alone 10 frames after the kick"
  fi
  for topic in /team/ball/tracks /robot1/ball/observations /robot2/ball/observations; do
    grep -qE "recorder: $topic received [1-9][0-9]* written [1-9][0-9]* dropped 0$" "$work/launch.out" ||
      fail "the recorder did not write $topic (or dropped some)"
  done
}

run 0.0 0.0 1
echo "PASS: the team fused both robots' observations (no localisation error)"
run 0.05 0.005 2
echo "PASS: the team fused both robots' observations with a 5 cm / 0.005 rad localisation covariance"
