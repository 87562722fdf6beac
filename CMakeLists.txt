cmake_minimum_required(VERSION 3.25)
project(embodied_perceptron VERSION 0.1.0 DESCRIPTION "Embodied Perceptron co-design toolchain"
        LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

option(EP_WARNINGS_AS_ERRORS "Treat compiler warnings as errors (on in CI)" OFF)
option(EP_BUILD_HOST "Build the host tools (needs MuJoCo)" ON)
option(EP_BUILD_TESTS "Build the test suite" ON)
option(EP_BUILD_BENCHMARKS "Build the benchmarks (needs Google Benchmark)" ON)

# The same floating-point results on every target: no fused multiply-add contraction, which
# GCC applies by default on aarch64 and which changes the last bits of a - b * c. (The robot's
# controller is integer-only; this keeps the float code and its tests identical across boards.)
add_compile_options(-ffp-contract=off)

# Warning flags for this project's own targets (not for dependencies).
add_library(ep_warnings INTERFACE)
# -Wno-restrict: GCC 12 reports false positives inside libstdc++'s std::string at -O2
# (GCC bug 105329), which -Werror would turn into a failed build.
target_compile_options(ep_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wnon-virtual-dtor -Wcast-align -Wunused -Woverloaded-virtual
                       -Wdouble-promotion -Wformat=2 -Wno-restrict)
if(EP_WARNINGS_AS_ERRORS)
  target_compile_options(ep_warnings INTERFACE -Werror)
endif()

include(toolchains/dependencies.cmake)

add_subdirectory(shared)
add_subdirectory(firmware)
if(EP_BUILD_HOST)
  add_subdirectory(host)
  add_subdirectory(hil)
endif()

# Packages: `cpack -G DEB` in a build folder makes ep-firmware_VERSION_ARCH.deb, the robot's
# controller with its systemd unit, and ep-firmware-dbgsym_VERSION_ARCH.ddeb with its debug
# symbols (the firmware component only; the host tools are not packaged). Depends is computed by
# dpkg-shlibdeps from what the program links: in a cross build against the target sysroot's
# own libraries (EP_SYSROOT, made by toolchains/make-target-sysroot.sh with its dpkg database).
set(EP_PACKAGE_MAINTAINER "Embodied Perceptron maintainers <maintainers@embodied-perceptron.invalid>"
    CACHE STRING "Maintainer field of the ep-firmware Debian package: \"Name <address>\"")
set(CPACK_PACKAGE_NAME "ep-firmware")
set(CPACK_PACKAGE_VENDOR "Embodied Perceptron project")
set(CPACK_PACKAGE_CONTACT "${EP_PACKAGE_MAINTAINER}")
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${EP_PACKAGE_MAINTAINER}")
# The summary line, then the extended description (lines of at most 80 characters).
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Embodied Perceptron robot controller")
set(CPACK_DEBIAN_FIRMWARE_DESCRIPTION "ep-firmware runs a trained fixed-point controller (the weights file that
ep export writes) in a fixed-rate real-time loop, talks to MIT-protocol motor
drivers over SocketCAN, and publishes telemetry over Fast DDS. It runs as the
systemd service ep-firmware, configured in /etc/default/ep-firmware.")
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL firmware)
set(CPACK_DEBIAN_FIRMWARE_PACKAGE_NAME "ep-firmware")
set(CPACK_DEBIAN_FIRMWARE_FILE_NAME "DEB-DEFAULT")
set(CPACK_DEBIAN_FIRMWARE_PACKAGE_SECTION "misc")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# Beside the libraries: the unit's ExecReload runs /bin/kill, which minimal images lack.
set(CPACK_DEBIAN_FIRMWARE_PACKAGE_DEPENDS "procps")
set(CPACK_DEBIAN_FIRMWARE_DEBUGINFO_PACKAGE ON)
set(CPACK_POST_BUILD_SCRIPTS ${PROJECT_SOURCE_DIR}/firmware/repack_debug_symbols.cmake)
set(CPACK_DEBIAN_FIRMWARE_PACKAGE_CONTROL_EXTRA
    "${PROJECT_SOURCE_DIR}/firmware/linux/deploy/conffiles")
set(CPACK_DEBIAN_FIRMWARE_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_PACKAGING_INSTALL_PREFIX "/usr")
# The package's architecture is the target's, also in a cross build.
if(CMAKE_SYSTEM_PROCESSOR STREQUAL "aarch64")
  set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE arm64)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^arm")
  set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE armhf)
endif()
if(CMAKE_CROSSCOMPILING)
  if(EP_SYSROOT)
    # dpkg-shlibdeps finds the target's libraries in the sysroot and their packages (and
    # symbols files) in its dpkg database, not the build machine's.
    set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS_PRIVATE_DIRS
        "${EP_SYSROOT}/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}"
        "${EP_SYSROOT}/lib/${CMAKE_LIBRARY_ARCHITECTURE}")
    set(_ep_cpack_admindir "${EP_SYSROOT}/var/lib/dpkg")
  else()
    # Multiarch cross build: the target's libraries are installed beside the host's.
    set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS_PRIVATE_DIRS "/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}")
    set(_ep_cpack_admindir "")
  endif()
  configure_file(firmware/cpack_cross.cmake.in ${PROJECT_BINARY_DIR}/CPackCross.cmake @ONLY)
  set(CPACK_PROJECT_CONFIG_FILE ${PROJECT_BINARY_DIR}/CPackCross.cmake)
endif()
include(CPack)

if(EP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
