// The motor drivers of a HIL bench, described once and told to both sides: the plant emulates
// the drivers of an actuators file (the user's, `ep hil --actuators FILE`, or the AK80-6-class
// defaults of shared/motor/actuator_description.h), and the firmware it starts reads the same
// description from the file the harness writes for it.
#pragma once

#include <array>
#include <filesystem>
#include <string>

#include "hil/plant/emulated_motor.h"
#include "host/weights/actuators_file_io.h"
#include "hil/scenario/scenario.h"
#include "shared/fixed/controller_weights.h"
#include "shared/motor/actuators_config.h"

namespace ep::hil {

// The six emulated drivers: CAN ids and mounting direction from the weights' actuator map,
// ranges, reply size and zero offsets from `actuators`, the drivers' own timeout from the
// scenario.
std::array<MotorSetup, robot::kActuatedJointCount> emulated_motors(
    const fixed::ControllerWeights& weights, const motor::ActuatorsConfig& actuators,
    const Scenario& scenario);

}  // namespace ep::hil
