# hil/: the hardware-in-the-loop harness (docs/design.md section 9). Uses shared/ and the host's
# simulation (with its configuration and the host's weights-file reader and telemetry reader);
# runs the firmware as a separate program and never links it.
add_library(ep_hil STATIC
  check/bit_exact_check.cpp
  check/release_check.cpp
  harness/bench_drivers.cpp
  harness/firmware_process.cpp
  harness/guest_firmware.cpp
  harness/hil_judgement.cpp
  harness/hil_run.cpp
  plant/bus_plant.cpp
  plant/emulated_motor.cpp
  rogue/rogue_node.cpp
  scenario/scenario.cpp
  tunnel/fd_channel.cpp
  tunnel/shared_memory_channel.cpp
  tunnel/tunnel_bus.cpp
  tunnel/tunnel_link.cpp
  tunnel/tunnel_protocol.cpp
)
if(TARGET ep_telemetry_types)
  target_sources(ep_hil PRIVATE check/telemetry_check.cpp tunnel/tunnel_telemetry.cpp)
endif()
# The host's simulation, configuration and weights-file reader, the stand's plan and recording
# reader; its telemetry reader with DDS.
target_link_libraries(ep_hil PUBLIC ep::host_sim ep::host_weights ep::host_identify
                      PRIVATE ep_warnings)
if(TARGET ep_host_telemetry)
  target_link_libraries(ep_hil PUBLIC ep::host_telemetry)
endif()

add_executable(ep-hil ep_hil_main.cpp)
target_link_libraries(ep-hil PRIVATE ep_hil ep_warnings)

# The tunnel's agent in the VM (hil/tunnel/guest_agent.cpp): relays the guest's vcan, runs the
# firmware and forwards its telemetry.
add_executable(ep-hil-guest tunnel/guest_agent.cpp)
target_link_libraries(ep-hil-guest PRIVATE ep_hil ep_warnings)
