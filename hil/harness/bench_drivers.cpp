#include "hil/harness/bench_drivers.h"

namespace ep::hil {

std::array<MotorSetup, robot::kActuatedJointCount> emulated_motors(
    const fixed::ControllerWeights& weights, const motor::ActuatorsConfig& actuators,
    const Scenario& scenario) {
  std::array<MotorSetup, robot::kActuatedJointCount> motors{};
  for (std::size_t joint = 0; joint < motors.size(); ++joint) {
    const fixed::JointActuator& actuator = weights.actuators[joint];
    MotorSetup& motor = motors[joint];
    motor.can_id = actuator.can_id;
    motor.direction = actuator.direction;
    motor.zero_offset_rad = actuators.zero_offset_rad[joint];
    motor.ranges = actuators.ranges;
    motor.reply_bytes = actuators.reply_bytes;
    motor.timeout_ticks = scenario.driver_timeout_ticks;
  }
  return motors;
}

}  // namespace ep::hil
