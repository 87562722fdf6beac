// `ep export`: a trained design turned into what leaves the workstation (docs/design.md 2.2):
// the fixed-point controller weights for the robot, the same as a C header, and for embodied
// designs the manufacturing spec of muscles and pulleys.
//
// Steps: scale the body to the pulley bound (the equivalence transform); simulate the scaled
// design to calibrate the fixed-point formats; quantize; check the integer controller against
// the float one, open loop on held-out walks and closed loop in the plant; build the muscle
// spec. Any failed check refuses the export with its figures.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "host/design/design_file.h"
#include "host/export/controller_quantizer.h"
#include "host/export/muscle_spec.h"
#include "host/export_checks/parity_check.h"
#include "host/weights/signing.h"
#include "host/sim/robot_model.h"

namespace ep {

// Targets of the parity checks: torques within 1% of each actuator's range, and at
// least 95% of the float design's distance walked with the integer controller.
inline constexpr double kTorqueParityTarget = 0.01;
inline constexpr double kDistanceParityTarget = 0.95;

struct ExportOptions {
  // Whether the robot has built springs (physical) or its motors render them (emulated), for
  // embodied designs; a conventional design drives the joints directly.
  MuscleRealization muscles = MuscleRealization::physical;
  SpringLimits limits;
  ActuatorMap actuators;
  std::optional<SecretKey> secret_key;  // sign the weights file
  std::vector<std::uint64_t> calibration_seeds{3000, 3001, 3002, 3003};
  std::vector<std::uint64_t> parity_seeds{4000, 4001, 4002, 4003};      // open loop
  std::vector<std::uint64_t> closed_loop_seeds{1000, 1001, 1002};
};

struct DesignExport {
  double scale = 1;        // a (1 for conventional designs)
  Design robot_design;     // what the robot runs: the scaled design (embodied)
  RunConfig config;        // the design's settings with episode.muscles set to the mode
  fixed::ControllerWeights weights;
  std::vector<std::uint8_t> weights_file;  // controller.epw
  bool is_signed = false;
  TorqueParity torque_parity;
  ClosedLoopParity closed_loop;
  std::optional<ManufacturingSpec> spec;  // embodied designs
};

// Throws InputError with the reason when the design cannot be exported: a bad option, a tensor
// that does not fit the fixed-point format, a parity target missed, or a body that cannot be
// built within the limits.
// `robot`: the design's model at its physics step (host/sim/design_model.h).
DesignExport export_design(const DesignFile& file, const RobotModel& robot,
                           const ExportOptions& options);

// The written files, in the order written.
struct ExportFiles {
  std::vector<std::filesystem::path> paths;
};

// Writes DIR/controller.epw, DIR/controller.h and, with a spec, DIR/muscles.json,
// DIR/muscles.csv, DIR/muscles.md, DIR/measured_template.csv (for ep retune) and
// DIR/muscles.svg; each file atomically. Creates DIR.
ExportFiles write_design_export(const DesignExport& result, const DesignFile& file,
                                const RobotModel& robot, const std::filesystem::path& folder);


}  // namespace ep
