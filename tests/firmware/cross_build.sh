#!/usr/bin/env bash
# Cross-builds shared/ and firmware/ with toolchains/TRIPLE.cmake, runs their tests under the
# target's qemu user-mode emulator (CMAKE_CROSSCOMPILING_EMULATOR), as a robot board would run
# them, and builds and checks the target's Debian package (check_debian_package.sh).
# Usage: cross_build.sh SOURCE_DIR BUILD_DIR TRIPLE [--sysroot]
#   --sysroot: build against a target sysroot with Fast DDS (toolchains/make-target-sysroot.sh),
#   so the program has DDS telemetry and its Depends come from the target's dpkg database. The
#   sysroot is made once and kept in ${EP_SYSROOT_CACHE:-~/.cache/ep-sysroot}/ARCH-bookworm-v3.
#   Without it: the multiarch build (the :ARCH libraries beside the host's), without DDS.
set -euo pipefail
source_dir=$1
build_dir=$2
triple=$3
with_sysroot=${4:-}
if ! command -v "$triple-g++" >/dev/null; then
  echo "$triple-g++ not found: run toolchains/install-dependencies.sh" >&2
  exit 1
fi
case $triple in
  aarch64-linux-gnu) arch=arm64 ;;
  arm-linux-gnueabihf) arch=armhf ;;
  *) echo "cross_build.sh: no Debian architecture known for $triple" >&2; exit 2 ;;
esac
options=()
sysroot=
if [ "$with_sysroot" = --sysroot ]; then
  # The layout version (v2: with its dpkg database; v3: every requested package, checked) names
  # the folder, so an older cache is not mistaken for this one.
  sysroot=${EP_SYSROOT_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/ep-sysroot}/$arch-bookworm-v3
  if [ ! -d "$sysroot" ]; then
    started=$(date +%s)
    mkdir -p "$(dirname "$sysroot")"
    "$source_dir/toolchains/make-target-sysroot.sh" "$arch" "$sysroot"
    echo "cross_build.sh: made the $arch sysroot in $(($(date +%s) - started)) s"
  else
    echo "cross_build.sh: using the cached $arch sysroot $sysroot"
  fi
  options+=("-DEP_SYSROOT=$sysroot")
elif [ -n "$with_sysroot" ]; then
  echo "cross_build.sh: unknown option $with_sysroot" >&2
  exit 2
fi
# CMake detects the compiler's include folders once per build folder: a folder first configured
# with another sysroot (or none) keeps that one's, so it is made again. The stamp names the
# sysroot the folder was first configured with.
stamp=$build_dir/ep-cross-sysroot
if [ -f "$build_dir/CMakeCache.txt" ] && [ "$(cat "$stamp" 2>/dev/null || echo '(unknown)')" != "$sysroot" ]; then
  echo "cross_build.sh: $build_dir was configured for another sysroot; making it again"
  rm -rf "$build_dir"
fi
mkdir -p "$build_dir"
[ -f "$stamp" ] || echo "$sysroot" > "$stamp"
cmake -S "$source_dir" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_TOOLCHAIN_FILE="$source_dir/toolchains/$triple.cmake" -DEP_WARNINGS_AS_ERRORS=ON \
  "${options[@]}" >"$build_dir.configure.log" 2>&1 || { cat "$build_dir.configure.log"; exit 1; }
grep "ep: DDS telemetry\|ep: Fast DDS" "$build_dir.configure.log" || true
cmake --build "$build_dir"
file "$build_dir/bin/ep-firmware"
ctest --test-dir "$build_dir" --output-on-failure -j 2 2>&1 | tail -n 15
check=$("$source_dir/tests/firmware/check_debian_package.sh" "$build_dir" $sysroot) ||
  { echo "$check"; exit 1; }
echo "$check"
# The point of the sysroot: this package publishes telemetry (its --version, run by the check).
if [ -n "$sysroot" ] && ! grep -qx "  DDS telemetry: yes" <<<"$check"; then
  echo "FAIL: the $arch program was built without DDS telemetry"
  exit 1
fi
