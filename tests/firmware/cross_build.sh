#!/usr/bin/env bash
# Cross-builds shared/ and firmware/ with toolchains/TRIPLE.cmake and runs their tests under
# the target's qemu user-mode emulator (CMAKE_CROSSCOMPILING_EMULATOR), as a robot board would
# run them. Usage: cross_build.sh SOURCE_DIR BUILD_DIR TRIPLE
set -euo pipefail
source_dir=$1
build_dir=$2
triple=$3
if ! command -v "$triple-g++" >/dev/null; then
  echo "$triple-g++ not found: run toolchains/install-dependencies.sh" >&2
  exit 1
fi
cmake -S "$source_dir" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_TOOLCHAIN_FILE="$source_dir/toolchains/$triple.cmake" -DEP_WARNINGS_AS_ERRORS=ON \
  >"$build_dir.configure.log" 2>&1 || { cat "$build_dir.configure.log"; exit 1; }
cmake --build "$build_dir"
file "$build_dir/bin/ep-firmware"
ctest --test-dir "$build_dir" --output-on-failure -j 2 2>&1 | tail -n 15
