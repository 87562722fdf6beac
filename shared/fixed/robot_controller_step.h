// The controller step as the robot computes it, from motor feedback to motor torques: the
// firmware's per-tick arithmetic at the edges of the integer controller (docs/design.md 8.3),
// in one place so that the firmware, the HIL harness's bit-exact reference and the exporter's
// parity check (host/export) compute the same bits from the same joint states.
//
//   reply (motor frame) -> joint = direction * (p - zero offset), v = direction * v_motor
//   -> int16 observation at the input scale -> run_controller -> int16 torque -> N m
//   -> torque-speed envelope (the weights' peak torque and no-load speed) at the reported
//   velocity -> motor frame: direction * torque
//
// Single precision, no heap, no exceptions; with -ffp-contract=off (the top-level CMake) every
// target rounds the same way.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include "shared/fixed/controller_weights.h"
#include "shared/fixed/fixed_controller.h"
#include "shared/fixed/scale_conversion.h"
#include "shared/motor/torque_speed_envelope.h"
#include "shared/robot/robot_layout.h"

namespace ep::fixed {

using JointFloats = std::array<float, robot::kActuatedJointCount>;

// The weights' scales as the robot uses them, computed once per weights.
struct RobotScales {
  float input_steps_per_unit = 0;  // 1 / input scale
  float torque_nm_per_step = 0;    // torque scale
};

inline RobotScales robot_scales(const ControllerWeights& weights) {
  return {float(1.0 / scale_value(weights.input_scale)), float(scale_value(weights.torque_scale))};
}

// A real value to the int16 observation format (value * steps_per_unit, in single precision as
// the robot computes it), saturating.
inline std::int16_t quantize_observation(float value, float steps_per_unit) {
  return round_to_int16(value * steps_per_unit);
}

// Mounting: a motor's reported position [rad] as the joint angle.
inline float joint_angle_from_motor(int direction, float zero_offset_rad, float position_rad) {
  return float(direction) * (position_rad - zero_offset_rad);
}

// One step: joint angles and velocities (joint frame) in, the torques to command [N m, joint
// frame, within the torque-speed envelope] out. `step` keeps the integer controller's values.
// The weights take 12 inputs (angles, velocities), as the firmware checks.
inline void robot_controller_step(const ControllerWeights& weights, const RobotScales& scales,
                                  const JointFloats& angle_rad, const JointFloats& velocity_rad_s,
                                  std::array<std::int16_t, kMaxInputs>& observation,
                                  ControllerStep& step, JointFloats& torque_nm) {
  constexpr int joints = robot::kActuatedJointCount;
  for (int joint = 0; joint < joints; ++joint) {
    observation[std::size_t(joint)] =
        quantize_observation(angle_rad[std::size_t(joint)], scales.input_steps_per_unit);
    observation[std::size_t(joints + joint)] =
        quantize_observation(velocity_rad_s[std::size_t(joint)], scales.input_steps_per_unit);
  }
  run_controller(weights, observation.data(), step);
  for (int joint = 0; joint < joints; ++joint) {
    const JointActuator& actuator = weights.actuators[std::size_t(joint)];
    const motor::TorqueSpeedLimits<float> limits{
        float(actuator.torque_limit) * scales.torque_nm_per_step,
        actuator.no_load_speed_rad_s};
    torque_nm[std::size_t(joint)] = motor::deliverable_torque_nm(
        limits, float(step.torque[std::size_t(joint)]) * scales.torque_nm_per_step,
        velocity_rad_s[std::size_t(joint)]);
  }
}

}  // namespace ep::fixed
