// The robot's actuators file on the host (shared/motor/actuators_file.h): read with the
// firmware's own parser, and written so that the firmware reads exactly the given values. The
// HIL bench tells its firmware its drivers with it; ep identify reads the robot's to decode its
// recordings.
#pragma once

#include <filesystem>
#include <string>

#include "shared/motor/actuators_config.h"

namespace ep {

// Throws InputError naming the file and the key.
motor::ActuatorsConfig read_actuators_file(const std::filesystem::path& path);

// The actuators file text that describes `actuators` (every key, so the firmware reads exactly
// these values).
std::string actuators_file_text(const motor::ActuatorsConfig& actuators);

}  // namespace ep
