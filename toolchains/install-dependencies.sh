#!/usr/bin/env bash
# Installs the Debian 12 packages this project builds and tests with, and nothing else.
# Idempotent: packages already present are skipped, and apt is not touched at all when
# nothing is missing. Runs as root, or elevates itself with sudo.
set -euo pipefail

# One package list, grouped by what needs it. libqhull-dev and libgl-dev/libopengl-dev are
# here only because Debian's mujocoConfig.cmake references them (see shared recipes NOTES.md).
packages=(
  # build
  cmake ninja-build g++ pkg-config
  # host simulation and maths
  libmujoco-dev libqhull-dev libgl-dev libopengl-dev libeigen3-dev nlohmann-json3-dev
  libtomlplusplus-dev
  # offscreen rendering (ep render: EGL on Mesa's llvmpipe, no display) and video encoding
  libegl-dev libegl-mesa0 libgl1-mesa-dri ffmpeg
  # scale-out of training over processes (optional for the build, used by CI)
  libopenmpi-dev openmpi-bin
  # tests and benchmarks (jq: the training judge script and the MPI test read JSON)
  libgtest-dev libgmock-dev libbenchmark-dev jq
  # the report tests validate the SVG and HTML they generate
  libxml2-utils
  # signed weights files (Ed25519: ep keygen, ep export --key, ep inspect --key)
  libsodium-dev
  # the weights-file reader's fuzz target (libFuzzer comes with clang's runtime)
  clang libclang-rt-14-dev
  # firmware/core cross-built for a Cortex-M (toolchains/arm-none-eabi.cmake)
  gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-dev
  # the firmware cross-built for aarch64 boards, its tests run under qemu user mode
  # (toolchains/aarch64-linux-gnu.cmake; the :arm64 packages come through multiarch)
  g++-aarch64-linux-gnu qemu-user-static libsodium-dev:arm64 libgtest-dev:arm64
)

missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q '^install ok installed$'; then
    missing+=("$package")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-dependencies: all ${#packages[@]} packages present"
  exit 0
fi

run_as_root() {
  if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi
}

echo "install-dependencies: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
# Target libraries of the aarch64 cross build install beside the host's (multiarch).
if ! dpkg --print-foreign-architectures | grep -qx arm64; then
  run_as_root dpkg --add-architecture arm64
fi
# A fresh machine has no package lists yet; refresh once, then install.
run_as_root apt-get update -qq
run_as_root apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-dependencies: done"
