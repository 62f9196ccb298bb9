#!/usr/bin/env bash
# The .deb as a robot PC gets it: cpack builds it from this build tree (dependencies read off the executables
# by dpkg-shlibdeps), it is unpacked into a scratch root, the installed msl-launch runs the installed
# dataset.yaml on a dataset folder to its end with the installed executables and configuration, and
# systemd-analyze verifies the installed unit (msl-launch@.service) in that root, with the host's systemd
# units beside it as on an installed system, printing nothing.
# usage: deb.sh BUILD_DIR DATASET DOMAIN
source "$(dirname "$0")/../lib.sh"
build=$1 dataset=$2 domain=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
(cd "$build" && cpack -G DEB -B "$work/pkg" >"$work/cpack.out" 2>&1) || fail "cpack: $(tail -5 "$work/cpack.out")"
deb=$(ls "$work"/pkg/*.deb)
dpkg-deb -I "$deb" | grep -E "Package|Version|Depends"
dpkg-deb -f "$deb" Depends | grep -q "libfastrtps" || fail "the package does not depend on Fast DDS's runtime"
root=$work/root
dpkg-deb -x "$deb" "$root"
for f in usr/bin/msl-launch usr/bin/msl_nav_fuser usr/share/msl/config/deployments/dataset.yaml \
  usr/share/msl/config/robots/default.yaml usr/share/msl/idl/msl_msgs/package.xml \
  usr/lib/systemd/system/msl-launch@.service; do
  [ -e "$root/$f" ] || fail "not in the package: /$f"
done
echo "ok package: $(dpkg-deb -c "$deb" | wc -l) entries, $(du -k "$deb" | cut -f1) KiB"

# The installed launcher finds the installed deployment by name and starts the installed executables.
"$root/usr/bin/msl-launch" dataset --dry-run --set DATASET="$dataset" --set domain_id="$domain" \
  --set log_dir="$work/log" --set RECORDING="$work/rec.mcap" >"$work/plan" 2>&1 || fail "dry run: $(tail -3 "$work/plan")"
grep -q "from $root/usr/share/msl/config/deployments/dataset.yaml" "$work/plan" || fail "not the installed dataset.yaml"
others=$(grep "command:" "$work/plan" | grep -v "command: $root/usr/bin/msl_[a-z_]* --config $root/usr/share/msl/config/" || true)
[ -z "$others" ] || fail "commands outside the installed tree: $others"
rc=0
timeout 120 "$root/usr/bin/msl-launch" dataset --no-color --set DATASET="$dataset" --set domain_id="$domain" \
  --set log_dir="$work/log" --set RECORDING="$work/rec.mcap" >"$work/run.out" 2>&1 || rc=$?
tail -4 "$work/run.out"
[ "$rc" -eq 0 ] || fail "installed msl-launch dataset: exit $rc"
grep -q "required process camera_driver ended (exit code 0)" "$work/run.out" || fail "the run did not reach the end of the data"
grep -qE "tracks [0-9]+ created, [1-9][0-9]* confirmed" "$work/run.out" || fail "no confirmed track"
echo "ok the installed dataset.yaml ran to its end: $(grep -oE "tracks [0-9]+ created, [0-9]+ confirmed" "$work/run.out")"

# systemd-analyze verify in the root: the unit, an instance of it, and the executable it starts.
cp -rn /usr/lib/systemd/system/. "$root/usr/lib/systemd/system/"
out=$(systemd-analyze verify --root="$root" msl-launch@dataset.service 2>&1) || fail "systemd-analyze verify: $out"
[ -z "$out" ] || fail "systemd-analyze verify says: $out"
echo "ok systemd-analyze verify --root accepts msl-launch@dataset.service"
echo "PASS: the .deb installs and runs"
