#include "firmware/linux/plan_file.h"

#include <fstream>
#include <string>

#include "firmware/linux/firmware_error.h"
#include "shared/calibration/calibration_plan_file.h"

namespace ep::firmware {

void read_plan_file(const std::filesystem::path& path, calibration::CalibrationPlan& plan) {
  std::ifstream stream(path, std::ios::binary);
  std::error_code error_code;
  if (!stream || std::filesystem::is_directory(path, error_code)) {
    throw FirmwareError("cannot read calibration plan '" + path.string() + "'");
  }
  std::string text;
  text.resize(calibration::kMaxPlanFileBytes + 1);
  stream.read(text.data(), std::streamsize(text.size()));
  text.resize(std::size_t(stream.gcount()));
  if (text.size() > calibration::kMaxPlanFileBytes) {
    throw FirmwareError("calibration plan '" + path.string() + "' is larger than " +
                        std::to_string(calibration::kMaxPlanFileBytes) +
                        " bytes: not a calibration plan");
  }
  const calibration::PlanFileResult result = calibration::parse_calibration_plan(text, plan);
  if (!result.ok) {
    throw FirmwareError("calibration plan '" + path.string() + "': " + result.message.data());
  }
}

}  // namespace ep::firmware
