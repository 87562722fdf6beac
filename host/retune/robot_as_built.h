// The robot a re-tune is for, from what the builder has: a variations file (ep identify's
// robot.toml, or a prior), the muscles measured by hand (the export's measured_template.csv
// filled in), or both; with both, the measured muscles take the place of the file's.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "host/config/pulley_limits.h"
#include "host/config/variations_file.h"
#include "host/design/design_file.h"
#include "host/sim/robot_model.h"

namespace ep::retune {

struct RobotAsBuiltSource {
  // The variations file; none: `default_variations` (the shipped file).
  std::optional<std::filesystem::path> variations;
  std::optional<std::filesystem::path> measured;  // the measured muscles' CSV
  // The largest pulley radius the spec was exported with: it maps the measured parts back
  // through the pulley scale a.
  double max_pulley_radius_m = kDefaultMaxPulleyRadiusM;
};

// Throws InputError when neither a variations file nor a measured CSV is named, for an
// unreadable or malformed file, and for a measured muscle the spec does not have.
RobotVariations robot_as_built(const DesignFile& file, const RobotModel& robot,
                               const RobotAsBuiltSource& source,
                               const std::filesystem::path& default_variations);

// "robot.toml", "the measured muscles of m.csv", "robot.toml with the muscles of m.csv".
std::string robot_as_built_name(const RobotAsBuiltSource& source);

}  // namespace ep::retune
