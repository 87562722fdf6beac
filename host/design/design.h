// A design: a controller and, for the embodied kind, the body it drives (docs/design.md 6.2).
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "host/config/run_config.h"
#include "host/control/mlp_controller.h"
#include "shared/body/body_network.h"
#include "shared/robot/robot_layout.h"

namespace ep {

constexpr std::string_view controller_kind_name(ControllerKind kind) {
  return kind == ControllerKind::embodied ? "embodied" : "conventional";
}

// Hidden layer widths as written in logs and reports, e.g. "[16,16]".
inline std::string hidden_sizes_text(const std::vector<int>& sizes) {
  std::string text = "[";
  for (std::size_t index = 0; index < sizes.size(); ++index) {
    text += (index ? "," : "") + std::to_string(sizes[index]);
  }
  return text + "]";
}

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
