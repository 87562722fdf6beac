// Calibration plan files on the host: read with the same strict parser the firmware uses
// (shared/calibration/calibration_plan_file.h), written as the JSON that parser reads.
#pragma once

#include <filesystem>
#include <string>

#include "shared/calibration/calibration_plan.h"

namespace ep::identify {

// Throws InputError naming the file and the key.
calibration::CalibrationPlan read_plan_file(const std::filesystem::path& path);

// The plan as a file's text that read_plan_file reads back to the same values (floats written
// with enough digits to round-trip).
std::string plan_file_text(const calibration::CalibrationPlan& plan);

}  // namespace ep::identify
