# Reading the flight table of msl_sim_report and msl-eval (FlightEvaluator::report), raw or inside an msl-launch
# log. Sourced by lib.sh, judge_flight.sh and the netns tests; defines functions only.

# flight_row FILE [FLIGHT]: the row of FLIGHT (default 1) without the "[sim_report]" prefix; empty if none.
# awk reads to the end (no early exit): under pipefail an early exit can kill sed with SIGPIPE, and set -e
# then ends the caller without a word.
flight_row() {
  sed -E 's/^\[sim_report\] +//' "$1" | awk -v f="${2:-1}" '!done && $1 == f && $2 ~ /^[0-9.]+$/ { print; done = 1 }'
}

# flight_col ROW COLUMN, COLUMN in {ball, track, frames, e10, e20, elast, false}. The errors are counted from the end:
# the landing cell "(x, y)" reads "(still in flight)" while a flight is open.
flight_col() {
  awk -v c="$2" '{ gsub(/[(),]/, " "); n = split($0, a, " ")
    if (c == "ball") print a[2]; else if (c == "track") print a[4]; else if (c == "frames") print a[5];
    else if (c == "e10") print a[n-3];
    else if (c == "e20") print a[n-2]; else if (c == "elast") print a[n-1]; else if (c == "false") print a[n] }' <<<"$1"
}
