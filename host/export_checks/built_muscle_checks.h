// What the spec's muscles must be held to, found by walking the design on built robots: each
// muscle's tolerances and their joint check (host/experiment/muscle_tolerances.h), and the
// distance the design walks with every quadratic spring replaced by the linear spring nearest
// it (host/export/linear_spring_fit.h). Added to an export's spec; physical muscles only.
#pragma once

#include <cstdint>
#include <vector>

#include "host/config/variations_file.h"
#include "host/design/design_file.h"
#include "host/experiment/muscle_tolerances.h"
#include "host/export_checks/design_export.h"
#include "host/sim/robot_model.h"

namespace ep {

struct BuiltMuscleCheckOptions {
  // The rest of the robot for the joint check; its pulley scale is the export's.
  RobotVariations variations;
  bool tolerances = true;  // false: the linear-fit walk alone
  experiment::ToleranceOptions tolerance;
  std::vector<std::uint64_t> linear_fit_seeds;  // the postures of the linear-spring walk
  int threads = 0;
};

// Fills result.spec's tolerances and linear-fit walk. `judging_robot` and `judging_config`:
// the design's model and the export's config at the step designs are judged at. Throws
// InputError when the export has no spec or no built springs (emulated muscles).
void check_built_muscles(DesignExport& result, const DesignFile& file,
                         const RobotModel& judging_robot, const RunConfig& judging_config,
                         const BuiltMuscleCheckOptions& options,
                         const experiment::ToleranceProgress& progress = {});

}  // namespace ep
