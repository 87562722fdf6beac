// Reading the actuators file on the robot (`ep-firmware --actuators FILE.json`): how the motors
// are fitted, parsed by shared/motor/actuators_file.h (keys, units and defaults:
// shared/motor/actuator_description.h). The shipped file is firmware/linux/deploy/actuators.json.
#pragma once

#include <filesystem>

#include "shared/motor/actuators_config.h"

namespace ep::firmware {

// Throws FirmwareError naming the file, the key and the problem.
motor::ActuatorsConfig read_actuators_file(const std::filesystem::path& path);

}  // namespace ep::firmware
