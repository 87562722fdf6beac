// A built muscle's name as every file and message spells it: the muscle's row name and its leg's
// suffix ("hip_extensor_l"), the name a measured CSV, a variations file and a spec share.
#pragma once

#include <cstddef>
#include <string>

#include "shared/body/leg_topology.h"
#include "shared/robot/robot_layout.h"

namespace ep {

// leg in [0, robot::kLegCount), row in [0, body::kMusclesPerLeg).
inline std::string muscle_name(std::size_t leg, std::size_t row) {
  return std::string(body::kMuscleNames[row]) + std::string(robot::kLegSuffixes[leg]);
}

}  // namespace ep
