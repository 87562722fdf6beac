// The motor drivers of a HIL bench, described once and told to both sides: the plant emulates
// the drivers of an actuators file (the user's, `ep hil --actuators FILE`, or the AK80-6-class
// defaults of shared/motor/actuator_description.h), and the firmware it starts reads the same
// description from the file the harness writes for it.
#pragma once

#include <array>
#include <filesystem>
#include <string>

#include "hil/plant/emulated_motor.h"
#include "hil/scenario/scenario.h"
#include "shared/fixed/controller_weights.h"
#include "shared/motor/actuators_config.h"

namespace ep::hil {

// Reads and checks an actuators file with the firmware's parser (shared/motor/actuators_file.h).
// Throws InputError naming the file and the key.
motor::ActuatorsConfig read_actuators_file(const std::filesystem::path& path);

// The actuators file text that describes `actuators` (every key, so the firmware reads exactly
// these values).
std::string actuators_file_text(const motor::ActuatorsConfig& actuators);

// The six emulated drivers: CAN ids and mounting direction from the weights' actuator map,
// ranges, reply size and zero offsets from `actuators`, the drivers' own timeout from the
// scenario.
std::array<MotorSetup, robot::kActuatedJointCount> emulated_motors(
    const fixed::ControllerWeights& weights, const motor::ActuatorsConfig& actuators,
    const Scenario& scenario);

}  // namespace ep::hil
