#!/usr/bin/env bash
# A stand-in process for launcher tests. Appends "start NAME PID NS" / "stop NAME PID NS" (NS = date +%s%N) to
# EVENTS, prints to stdout and stderr, then behaves as MODE says:
#   run         until SIGINT, then log "stop" and exit 0
#   crash       exit 3 at once
#   ignore-int  trap '' INT: only SIGTERM (or SIGKILL) ends it
#   ignore-all  trap '' INT TERM: only SIGKILL ends it
# usage: child.sh NAME EVENTS [MODE]
name=$1 events=$2 mode=${3:-run}
echo "start $name $$ $(date +%s%N)" >>"$events"
echo "hello from $name (pid $$)"
echo "$name writes to stderr too" >&2
case $mode in
  crash) exit 3 ;;
  ignore-int) trap '' INT ;;
  ignore-all) trap '' INT TERM ;;
  run) trap 'echo "stop $name $$ $(date +%s%N)" >>"$events"; exit 0' INT ;;
esac
while :; do sleep 0.05; done
