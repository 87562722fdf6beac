# Cross build for 32-bit ARM Linux robot boards with hard float (armhf), with Debian's cross
# compiler (g++-arm-linux-gnueabihf) and the target's libraries through multiarch
# (dpkg --add-architecture armhf; libsodium-dev:armhf libgtest-dev:armhf). Builds shared/,
# firmware/ and their tests; the host tools are not cross-built. ctest runs the tests under
# qemu-arm-static (CMAKE_CROSSCOMPILING_EMULATOR).
#   cmake -S . -B build/armhf -G Ninja -DCMAKE_TOOLCHAIN_FILE=toolchains/arm-linux-gnueabihf.cmake
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-linux-gnueabihf-gcc)
set(CMAKE_CXX_COMPILER arm-linux-gnueabihf-g++)
set(CMAKE_LIBRARY_ARCHITECTURE arm-linux-gnueabihf)
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-arm-static;-L;/usr/arm-linux-gnueabihf)
# Target headers and libraries live beside the host's (multiarch): search both roots, never
# run a target program except through the emulator.
set(CMAKE_FIND_ROOT_PATH /usr/arm-linux-gnueabihf)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
set(ENV{PKG_CONFIG_LIBDIR} /usr/lib/arm-linux-gnueabihf/pkgconfig:/usr/share/pkgconfig)
set(EP_BUILD_HOST OFF CACHE BOOL "" FORCE)
set(EP_BUILD_BENCHMARKS OFF CACHE BOOL "" FORCE)
