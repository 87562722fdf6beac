// What this ep-firmware is: the package version, the source revision it was built from, and
// the file formats it reads. Printed by `ep-firmware --version` and published once at start
// over DDS (rt/ep/firmware_info), so a robot's operator can tell which build runs.
#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace ep::firmware {

struct FirmwareVersion {
  const char* package_version;  // the project's (and Debian package's) version, e.g. "0.1.0"
  const char* source_revision;  // `git describe --always --dirty` of the source, or "unknown"
  std::array<std::uint16_t, 1> weights_format_versions;
  std::uint16_t actuators_format_version;
  bool dds_telemetry;  // built with Fast DDS
};

const FirmwareVersion& firmware_version();

// The --version text: one line per field.
std::string version_text(const FirmwareVersion& version);

}  // namespace ep::firmware
