#!/usr/bin/env bash
# Installs the Debian 12 packages that are missing (apt-get update only when something is), then configures and
# builds one tree. Idempotent: a second run installs nothing and rebuilds nothing that did not change.
#   scripts/setup.sh release   -> build/release (optimised; what deployments run)
#   scripts/setup.sh test      -> build/test    (clang, AddressSanitizer + UndefinedBehaviorSanitizer and the
#                                                libFuzzer targets; what tests run)
set -euo pipefail
cd "$(dirname "$0")/.."
flavour=${1:-release}

# docker/Dockerfile's build stage installs this same list (less nodejs/npm, chromium, gdb and the packaging
# tools, which only tests use): keep them in step. gdb: msl-launch logs the stacks of a process that does not stop.
packages=(
  cmake ninja-build g++ ccache pkg-config git
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  libeigen3-dev libopencv-dev libceres-dev libyaml-cpp-dev libssl-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  procps iproute2
  cyclonedds-dev cyclonedds-tools zlib1g-dev libzstd-dev liblz4-dev
  chromium
  dpkg-dev file systemd openssl
  clang libclang-rt-14-dev
  gdb
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# Node.js for the independent MCAP check: a machine may already have its own build (with npm bundled, which
# conflicts with Debian's npm package), so go by the commands rather than the package names.
command -v node >/dev/null 2>&1 || missing+=(nodejs)
command -v npm >/dev/null 2>&1 || missing+=(npm)
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}" >&2
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# ccache: paths relative to the checkout, so another clone (CI) reuses what this one compiled.
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=true

case "$flavour" in
  release) dir=build/release; flags=(-DCMAKE_BUILD_TYPE=Release -DMSL_SANITIZE=OFF) ;;
  # clang with -g1: a quarter of gcc -O2 -g's compile time under the sanitizers on the Ceres-heavy files (-O1
  # compiles no faster and runs the tests at half speed); one tree holds the unit tests and the fuzz targets.
  test) dir=build/test
    flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DMSL_SANITIZE=ON -DMSL_FUZZ=ON -DCMAKE_C_COMPILER=clang
           -DCMAKE_CXX_COMPILER=clang++ "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O2 -g1 -DNDEBUG"
           "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g1 -DNDEBUG") ;;
  *) echo "setup: unknown flavour '$flavour' (release | test)" >&2; exit 2 ;;
esac
# A tree configured with other flags (an older checkout's) is configured afresh: CMake keeps a cached compiler.
stamp="$dir/.msl-setup-flags"
if [ -f "$dir/build.ninja" ] && [ "$(cat "$stamp" 2>/dev/null)" != "${flags[*]}" ]; then
  echo "setup: $dir was configured with other flags; configuring it afresh" >&2
  rm -rf "$dir"
fi
if [ ! -f "$dir/build.ninja" ]; then
  cmake -S . -B "$dir" -G Ninja "${flags[@]}" >/dev/null
  echo "${flags[*]}" >"$stamp"
fi
# Progress and compiler messages on stderr; stdout carries only the build folder, for the calling script.
cmake --build "$dir" -j"$(nproc)" >&2
echo "$dir"
