// Where a robot's passive muscle forces come from (docs/design.md section 5.8): the one
// name of this choice for the host's episodes, the weights file and the firmware.
#pragma once

#include <cstdint>

namespace ep::body {

enum class MuscleRealization : std::uint8_t {
  // Built springs and pulleys: the passive force follows the joint angles by itself, and the
  // motors render only the active part tau_a = R^T f_a.
  physical = 0,
  // No springs: the motors render the whole body network, tau = R^T (f_a - ReLU2(K z1)),
  // computed once per control period from the observed angles.
  emulated = 1,
};

constexpr const char* muscle_realization_name(MuscleRealization muscles) {
  return muscles == MuscleRealization::physical ? "physical" : "emulated";
}

}  // namespace ep::body
