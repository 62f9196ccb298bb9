#!/usr/bin/env bash
# The production executables carry no simulator code: `nm -C` of each shows no msl::scene:: symbol.
# usage: no_scene_symbols.sh BIN
bin=$1
status=0
for exe in msl_nav_fuser msl_trajectory_estimator msl_ball_detector msl_recorder; do
  [ -x "$bin/$exe" ] || { echo "FAIL: $bin/$exe missing"; status=1; continue; }
  n=$(nm -C "$bin/$exe" | grep -c 'msl::scene::' || true)
  echo "$exe: $n msl::scene:: symbols"
  [ "$n" -eq 0 ] || status=1
done
# The check can fail: the synthetic camera does link the scene.
n=$(nm -C "$bin/msl_camera_driver" | grep -c 'msl::scene::' || true)
[ "$n" -gt 0 ] || { echo "FAIL: nm finds no msl::scene:: symbol even in msl_camera_driver"; status=1; }
[ "$status" -eq 0 ] && echo "PASS: no scene code in the production nodes"
exit $status
