# Cross build for 64-bit ARM (aarch64) Linux robot boards, with Debian's cross compiler
# (g++-aarch64-linux-gnu) and the target's libraries through multiarch
# (dpkg --add-architecture arm64; libsodium-dev:arm64 libgtest-dev:arm64). Builds shared/,
# firmware/ and their tests; the host tools are not cross-built. ctest runs the tests under
# qemu-aarch64-static (CMAKE_CROSSCOMPILING_EMULATOR).
#   cmake -S . -B build/arm64 -G Ninja -DCMAKE_TOOLCHAIN_FILE=toolchains/aarch64-linux-gnu.cmake
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64-static;-L;/usr/aarch64-linux-gnu)
# Target headers and libraries live beside the host's (multiarch): search both roots, never
# run a target program except through the emulator.
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
set(ENV{PKG_CONFIG_LIBDIR} /usr/lib/aarch64-linux-gnu/pkgconfig:/usr/share/pkgconfig)
set(EP_BUILD_HOST OFF CACHE BOOL "" FORCE)
set(EP_BUILD_BENCHMARKS OFF CACHE BOOL "" FORCE)
