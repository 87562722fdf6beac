// Reading the calibration plan file given with --calibrate (shared/calibration/
// calibration_plan_file.h does the parsing).
#pragma once

#include <filesystem>

#include "shared/calibration/calibration_plan.h"

namespace ep::firmware {

// Reads and parses the plan into `plan`; throws FirmwareError naming the file and the key.
void read_plan_file(const std::filesystem::path& path, calibration::CalibrationPlan& plan);

}  // namespace ep::firmware
