# shared/: the contracts host, firmware and HIL all compile. Header-only reference kernels that
# depend on the C++ standard library alone. Sources include them by layer path, e.g.
# "shared/body/body_network.h", so every #include says which layer it reaches into.
add_library(ep_shared INTERFACE)
add_library(ep::shared ALIAS ep_shared)
target_include_directories(ep_shared INTERFACE ${PROJECT_SOURCE_DIR})
target_compile_features(ep_shared INTERFACE cxx_std_20)

# Telemetry types (docs/design.md section 8.8): the IDL in shared/telemetry/, compiled by fastddsgen
# -typeros2 at build time into ep_telemetry_types (ROS 2 type names, Fast CDR 1 as Fast DDS 2.9
# expects). Optional: without Fast DDS (e.g. a cross build with no target sysroot) the firmware
# builds without telemetry over DDS.
option(EP_WITH_DDS "Build DDS telemetry when Fast DDS 2.9 and fastddsgen are found" ON)
if(EP_WITH_DDS)
  find_package(fastcdr QUIET)
  find_package(fastrtps 2.9 QUIET)
  find_program(EP_FASTDDSGEN fastddsgen)
endif()
if(EP_WITH_DDS AND fastrtps_FOUND AND fastcdr_FOUND AND EP_FASTDDSGEN)
  set(_ep_idl_directory ${CMAKE_CURRENT_SOURCE_DIR}/telemetry)
  set(_ep_idl_names Time Header JointState Telemetry FirmwareInfo)
  set(_ep_generated_directory ${CMAKE_CURRENT_BINARY_DIR}/generated/telemetry)
  set(_ep_idl_files "")
  set(_ep_generated_sources "")
  foreach(_ep_name IN LISTS _ep_idl_names)
    list(APPEND _ep_idl_files ${_ep_idl_directory}/${_ep_name}.idl)
    list(APPEND _ep_generated_sources ${_ep_generated_directory}/${_ep_name}.cxx
                                      ${_ep_generated_directory}/${_ep_name}PubSubTypes.cxx)
  endforeach()
  add_custom_command(
    OUTPUT ${_ep_generated_sources}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${_ep_generated_directory}
    COMMAND ${EP_FASTDDSGEN} -typeros2 -replace -d ${_ep_generated_directory}
            -I ${_ep_idl_directory} ${_ep_idl_files}
    DEPENDS ${_ep_idl_files}
    COMMENT "fastddsgen: telemetry types from shared/telemetry/*.idl"
    VERBATIM)
  add_library(ep_telemetry_types STATIC ${_ep_generated_sources})
  add_library(ep::telemetry_types ALIAS ep_telemetry_types)
  # SYSTEM: the generated headers are not this project's code; its warning flags stay off them.
  target_include_directories(ep_telemetry_types SYSTEM PUBLIC ${_ep_generated_directory})
  target_link_libraries(ep_telemetry_types PUBLIC fastrtps fastcdr ep::shared)
  set_target_properties(ep_telemetry_types PROPERTIES POSITION_INDEPENDENT_CODE ON)
  message(STATUS "ep: DDS telemetry enabled (Fast DDS ${fastrtps_VERSION}, ${EP_FASTDDSGEN})")
else()
  message(STATUS "ep: Fast DDS 2.9 or fastddsgen not found (or EP_WITH_DDS off): "
                 "building without DDS telemetry")
endif()
