#include "host/retune/robot_as_built.h"

#include "host/common/input_error.h"
#include "host/design/pulley_scale.h"
#include "host/export/measured_muscles.h"
#include "host/export/muscle_spec.h"
#include "host/export/scaled_design.h"

namespace ep::retune {

RobotVariations robot_as_built(const DesignFile& file, const RobotModel& robot,
                               const RobotAsBuiltSource& source,
                               const std::filesystem::path& default_variations) {
  if (!source.variations && !source.measured) {
    throw InputError(
        "ep retune needs the robot as built: --variations ROBOT.toml (ep "
        "identify's) or --measured MEASURED.csv, or both");
  }
  RobotVariations variations =
      read_variations_file(source.variations ? *source.variations : default_variations);
  if (source.measured) {
    // The spec the robot was built from, and the measurements as deviations from it.
    const double scale = pulley_scale_for_radius(*file.design.body, source.max_pulley_radius_m);
    SpringLimits limits;
    limits.max_pulley_radius_m = source.max_pulley_radius_m;
    const ManufacturingSpec spec =
        manufacturing_spec(*scaled_design(file.design, scale).body, scale, robot, limits);
    variations.measured_muscles = read_measured_muscles_csv(*source.measured, spec);
    variations.spring_rate_percent = variations.natural_length_mm =
        variations.pulley_radius_mm = {0.0, 0.0};
    variations.max_pulley_radius_mm = 1e3 * source.max_pulley_radius_m;
  }
  return variations;
}

std::string robot_as_built_name(const RobotAsBuiltSource& source) {
  const auto name = [](const std::optional<std::filesystem::path>& path) {
    return path ? path->filename().string() : std::string();
  };
  if (source.measured && source.variations) {
    return name(source.variations) + " with the muscles of " + name(source.measured);
  }
  if (source.measured) return "the measured muscles of " + name(source.measured);
  return name(source.variations);
}

}  // namespace ep::retune
