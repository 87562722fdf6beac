// A design: a controller and, for the embodied kind, the body it drives (DESIGN.md section 3).
#pragma once

#include <optional>
#include <string_view>

#include "host/config/run_config.h"
#include "host/control/mlp_controller.h"
#include "shared/body/body_network.h"
#include "shared/robot/robot_layout.h"

namespace ep {

std::string_view controller_kind_name(ControllerKind kind);

// Size of the controller's output for a kind: 20 muscle forces or 6 joint torques.
constexpr int controller_output_size(ControllerKind kind) {
  return kind == ControllerKind::embodied ? robot::kLegCount * body::kMusclesPerLeg
                                          : robot::kActuatedJointCount;
}

struct Design {
  ControllerKind kind;
  MlpController controller;
  std::optional<body::BodyDesign<double>> body;  // present exactly for the embodied kind
};

}  // namespace ep
