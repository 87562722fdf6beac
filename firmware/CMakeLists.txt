# firmware/core: the robot's controller logic, portable C++ with no heap, no exceptions, no RTTI
# and no OS calls (docs/design.md section 8.1). The flags enforce exceptions and RTTI;
# tests/firmware/check_core_symbols.sh checks the library references no allocator, exception
# runtime or OS function.
add_library(ep_firmware_core STATIC core/firmware_core.cpp)
add_library(ep::firmware_core ALIAS ep_firmware_core)
target_link_libraries(ep_firmware_core PUBLIC ep::shared PRIVATE ep_warnings)
# -g: the package keeps the program's debug symbols in its -dbgsym package (code is unchanged).
target_compile_options(ep_firmware_core PRIVATE -fno-exceptions -fno-rtti -g)

# firmware/linux: the target program, ep-firmware (SocketCAN, the real-time loop).
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  find_package(nlohmann_json 3 REQUIRED)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)
  find_package(Threads REQUIRED)
  add_library(ep_firmware_linux STATIC
    linux/actuators_file.cpp
    linux/plan_file.cpp
    linux/can_buses.cpp
    linux/control_loop.cpp
    linux/firmware_options.cpp
    linux/firmware_version.cpp
    linux/realtime.cpp
    linux/weights_loader.cpp
  )
  target_link_libraries(ep_firmware_linux PUBLIC ep::firmware_core nlohmann_json::nlohmann_json
                        PkgConfig::SODIUM Threads::Threads PRIVATE ep_warnings)
  # `ep-firmware --version`: the package version from project(), the source revision from git,
  # refreshed at every build (firmware/source_revision.cmake rewrites it only when it changed).
  set(_ep_revision_directory ${CMAKE_CURRENT_BINARY_DIR}/generated)
  add_custom_target(ep_source_revision
    COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
            -DOUTPUT=${_ep_revision_directory}/ep_source_revision.h
            -P ${CMAKE_CURRENT_SOURCE_DIR}/source_revision.cmake
    BYPRODUCTS ${_ep_revision_directory}/ep_source_revision.h
    COMMENT "ep-firmware: source revision"
    VERBATIM)
  file(MAKE_DIRECTORY ${_ep_revision_directory})
  add_dependencies(ep_firmware_linux ep_source_revision)
  target_include_directories(ep_firmware_linux PRIVATE ${_ep_revision_directory})
  target_compile_definitions(ep_firmware_linux PRIVATE EP_PACKAGE_VERSION="${PROJECT_VERSION}")
  # Telemetry over DDS when shared/ could generate the types (Fast DDS found).
  if(TARGET ep_telemetry_types)
    target_sources(ep_firmware_linux PRIVATE linux/dds_telemetry.cpp)
    target_link_libraries(ep_firmware_linux PUBLIC ep::telemetry_types)
    target_compile_definitions(ep_firmware_linux PUBLIC EP_HAVE_DDS)
  endif()
  add_executable(ep-firmware linux/ep_firmware_main.cpp)
  target_link_libraries(ep-firmware PRIVATE ep_firmware_linux ep_warnings)
  target_compile_options(ep_firmware_linux PRIVATE -g)
  target_compile_options(ep-firmware PRIVATE -g)
  # Hardened as Debian builds its services: checked libc calls, read-only relocations bound at
  # start (no lazy binding: also no symbol lookup inside the real-time loop's first ticks).
  target_compile_definitions(ep_firmware_linux PRIVATE $<$<CONFIG:Release>:_FORTIFY_SOURCE=2>)
  target_compile_definitions(ep-firmware PRIVATE $<$<CONFIG:Release>:_FORTIFY_SOURCE=2>)
  target_link_options(ep-firmware PRIVATE -Wl,-z,relro,-z,now)
  # Deployment (firmware/README.md, "On the robot"): the program, its systemd unit and its
  # settings; packaged alone as the ep-firmware Debian package (cpack -G DEB, see the top-level
  # CMakeLists.txt).
  include(GNUInstallDirs)
  install(TARGETS ep-firmware RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT firmware)
  install(FILES linux/deploy/ep-firmware.service DESTINATION lib/systemd/system
          COMPONENT firmware)
  install(FILES linux/deploy/ep-firmware.default DESTINATION /etc/default RENAME ep-firmware
          COMPONENT firmware)
  install(FILES linux/deploy/actuators.json DESTINATION /etc/ep-firmware COMPONENT firmware)
  install(FILES README.md linux/deploy/copyright
          DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/ep-firmware COMPONENT firmware)
  # Debian wants the changelog and the manual page compressed (gzip -9n: no name or time
  # stamp, so the package is reproducible). The manual page is ep-firmware's own --help and
  # --version (help2man), run through the target's emulator in a cross build.
  find_program(EP_GZIP gzip REQUIRED)
  find_program(EP_HELP2MAN help2man)
  set(_ep_package_directory ${CMAKE_CURRENT_BINARY_DIR}/package)
  file(STRINGS linux/deploy/changelog _ep_changelog_top LIMIT_COUNT 1)
  if(NOT _ep_changelog_top MATCHES "^ep-firmware \\(${PROJECT_VERSION}\\) ")
    message(FATAL_ERROR "firmware/linux/deploy/changelog: its newest entry must be for version "
                        "${PROJECT_VERSION} (project()), found: ${_ep_changelog_top}")
  endif()
  add_custom_command(
    OUTPUT ${_ep_package_directory}/changelog.gz
    COMMAND ${CMAKE_COMMAND} -E make_directory ${_ep_package_directory}
    COMMAND ${EP_GZIP} -9nc ${CMAKE_CURRENT_SOURCE_DIR}/linux/deploy/changelog
            > ${_ep_package_directory}/changelog.gz
    DEPENDS linux/deploy/changelog
    VERBATIM)
  set(_ep_package_files ${_ep_package_directory}/changelog.gz)
  install(FILES ${_ep_package_directory}/changelog.gz
          DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/ep-firmware COMPONENT firmware)
  if(EP_HELP2MAN)
    # help2man runs the program by the name it puts in the page: a wrapper named ep-firmware
    # that runs the built program (through the emulator when cross-compiling).
    set(_ep_help2man_wrapper ${_ep_package_directory}/bin/ep-firmware)
    string(REPLACE ";" " " _ep_emulator "${CMAKE_CROSSCOMPILING_EMULATOR}")
    file(GENERATE OUTPUT ${_ep_help2man_wrapper}
         CONTENT "#!/bin/sh\nexec ${_ep_emulator} $<TARGET_FILE:ep-firmware> \"$@\"\n"
         FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                          WORLD_READ WORLD_EXECUTE)
    add_custom_command(
      OUTPUT ${_ep_package_directory}/ep-firmware.1.gz
      COMMAND ${EP_HELP2MAN} --no-info --section=1 --source=ep-firmware
              "--name=run a trained Embodied Perceptron controller over SocketCAN"
              --output=${_ep_package_directory}/ep-firmware.1 ${_ep_help2man_wrapper}
      COMMAND ${EP_GZIP} -9nf ${_ep_package_directory}/ep-firmware.1
      DEPENDS ep-firmware
      VERBATIM)
    list(APPEND _ep_package_files ${_ep_package_directory}/ep-firmware.1.gz)
    install(FILES ${_ep_package_directory}/ep-firmware.1.gz
            DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT firmware)
  else()
    message(STATUS "ep: help2man not found: the ep-firmware package has no manual page")
  endif()
  add_custom_target(ep_firmware_package_files ALL DEPENDS ${_ep_package_files})
endif()

# The bare-metal image of the Cortex-M build (toolchains/arm-none-eabi.cmake).
if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  add_executable(ep_cortex_m_image cortex_m/image_main.cpp)
  target_link_libraries(ep_cortex_m_image PRIVATE ep::firmware_core ep_warnings)
  set_target_properties(ep_cortex_m_image PROPERTIES SUFFIX ".elf")
endif()
