# Shared body of the Linux cross toolchain files (aarch64-linux-gnu.cmake,
# arm-linux-gnueabihf.cmake), which set EP_CROSS_TRIPLE, EP_CROSS_PROCESSOR and EP_CROSS_QEMU
# first. Debian's cross compiler, the target's libraries through multiarch, tests under the
# target's qemu user-mode emulator. Builds shared/, firmware/ and their tests; the host tools
# are not cross-built.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR ${EP_CROSS_PROCESSOR})
set(CMAKE_C_COMPILER ${EP_CROSS_TRIPLE}-gcc)
set(CMAKE_CXX_COMPILER ${EP_CROSS_TRIPLE}-g++)
set(CMAKE_LIBRARY_ARCHITECTURE ${EP_CROSS_TRIPLE})
# Try-compile projects run this file again: hand them the sysroot too.
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES EP_SYSROOT)
if(EP_SYSROOT)
  # A target sysroot (toolchains/make-target-sysroot.sh): everything the target links comes
  # from it, Fast DDS included, so the firmware is built with DDS telemetry.
  set(CMAKE_SYSROOT ${EP_SYSROOT})
  set(CMAKE_CROSSCOMPILING_EMULATOR ${EP_CROSS_QEMU};-L;${EP_SYSROOT})
  set(CMAKE_FIND_ROOT_PATH ${EP_SYSROOT})
  set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
  set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
  set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
  set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
  set(ENV{PKG_CONFIG_SYSROOT_DIR} ${EP_SYSROOT})
  set(ENV{PKG_CONFIG_LIBDIR}
      ${EP_SYSROOT}/usr/lib/${EP_CROSS_TRIPLE}/pkgconfig:${EP_SYSROOT}/usr/share/pkgconfig)
else()
  set(CMAKE_CROSSCOMPILING_EMULATOR ${EP_CROSS_QEMU};-L;/usr/${EP_CROSS_TRIPLE})
  # Target headers and libraries live beside the host's (multiarch): search both roots, never
  # run a target program except through the emulator. Fast DDS is not found this way (its
  # package is not multiarch), so this build has no DDS telemetry.
  set(CMAKE_FIND_ROOT_PATH /usr/${EP_CROSS_TRIPLE})
  set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
  set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY BOTH)
  set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
  set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
  set(ENV{PKG_CONFIG_LIBDIR} /usr/lib/${EP_CROSS_TRIPLE}/pkgconfig:/usr/share/pkgconfig)
endif()
set(EP_BUILD_HOST OFF CACHE BOOL "" FORCE)
set(EP_BUILD_BENCHMARKS OFF CACHE BOOL "" FORCE)
