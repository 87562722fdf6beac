# Cross build for 32-bit ARM Linux robot boards with hard float (armhf):
# g++-arm-linux-gnueabihf, target libraries through multiarch (dpkg --add-architecture armhf;
# libsodium-dev:armhf libgtest-dev:armhf), tests under qemu-arm-static
# (toolchains/linux-cross.cmake). Not exercised by CI, which cross-builds for aarch64.
#   cmake -S . -B build/armhf -G Ninja -DCMAKE_TOOLCHAIN_FILE=toolchains/arm-linux-gnueabihf.cmake
set(EP_CROSS_TRIPLE arm-linux-gnueabihf)
set(EP_CROSS_PROCESSOR arm)
set(EP_CROSS_QEMU qemu-arm-static)
include(${CMAKE_CURRENT_LIST_DIR}/linux-cross.cmake)
