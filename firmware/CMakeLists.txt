# firmware/core: the robot's controller logic, portable C++ with no heap, no exceptions, no RTTI
# and no OS calls (DESIGN.md section 5). The flags enforce exceptions and RTTI;
# tests/firmware/check_core_symbols.sh checks the library references no allocator, exception
# runtime or OS function.
add_library(ep_firmware_core STATIC core/firmware_core.cpp)
add_library(ep::firmware_core ALIAS ep_firmware_core)
target_link_libraries(ep_firmware_core PUBLIC ep::shared PRIVATE ep_warnings)
target_compile_options(ep_firmware_core PRIVATE -fno-exceptions -fno-rtti)
