# Cross build for 64-bit ARM (aarch64) Linux robot boards: g++-aarch64-linux-gnu, target
# libraries through multiarch (dpkg --add-architecture arm64; libsodium-dev:arm64
# libgtest-dev:arm64), tests under qemu-aarch64-static (toolchains/linux-cross.cmake).
#   cmake -S . -B build/arm64 -G Ninja -DCMAKE_TOOLCHAIN_FILE=toolchains/aarch64-linux-gnu.cmake
set(EP_CROSS_TRIPLE aarch64-linux-gnu)
set(EP_CROSS_PROCESSOR aarch64)
set(EP_CROSS_QEMU qemu-aarch64-static)
include(${CMAKE_CURRENT_LIST_DIR}/linux-cross.cmake)
