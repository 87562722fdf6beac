# firmware/core: the robot's controller logic, portable C++ with no heap, no exceptions, no RTTI
# and no OS calls (DESIGN.md section 5). The flags enforce exceptions and RTTI;
# tests/firmware/check_core_symbols.sh checks the library references no allocator, exception
# runtime or OS function.
add_library(ep_firmware_core STATIC core/firmware_core.cpp)
add_library(ep::firmware_core ALIAS ep_firmware_core)
target_link_libraries(ep_firmware_core PUBLIC ep::shared PRIVATE ep_warnings)
target_compile_options(ep_firmware_core PRIVATE -fno-exceptions -fno-rtti)

# firmware/linux: the target program, ep-firmware (SocketCAN, the real-time loop).
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  find_package(nlohmann_json 3 REQUIRED)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)
  find_package(Threads REQUIRED)
  add_library(ep_firmware_linux STATIC
    linux/actuators_file.cpp
    linux/can_buses.cpp
    linux/control_loop.cpp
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
  # Deployment (DESIGN.md section 5): the program, its systemd unit and its settings; packaged
  # alone as the ep-firmware Debian package (cpack -G DEB, see the top-level CMakeLists.txt).
  include(GNUInstallDirs)
  install(TARGETS ep-firmware RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT firmware)
  install(FILES linux/deploy/ep-firmware.service DESTINATION lib/systemd/system
          COMPONENT firmware)
  install(FILES linux/deploy/ep-firmware.default DESTINATION /etc/default RENAME ep-firmware
          COMPONENT firmware)
  install(FILES linux/deploy/actuators.json DESTINATION /etc/ep-firmware COMPONENT firmware)
  install(FILES README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/ep-firmware COMPONENT firmware)
endif()

# The bare-metal image of the Cortex-M build (toolchains/arm-none-eabi.cmake).
if(CMAKE_SYSTEM_NAME STREQUAL "Generic")
  add_executable(ep_cortex_m_image cortex_m/image_main.cpp)
  target_link_libraries(ep_cortex_m_image PRIVATE ep::firmware_core ep_warnings)
  set_target_properties(ep_cortex_m_image PROPERTIES SUFFIX ".elf")
endif()
