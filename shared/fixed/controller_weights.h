// The fixed-point controller as the robot runs it: what a weights file holds once read.
// Fixed capacity, no heap: the firmware keeps one of these in static storage (about 35 KB).
//
// Data flow (shared/fixed/fixed_controller.h), every tensor int16 at its own scale:
//   observation (input_count, input_scale: angles [rad] 0..5, velocities [rad/s] 6..11, ...)
//   -> layers: acc = bias + W x (int64) -> tanh: requantize to Q3.12, table tanh -> Q0.15
//                                          identity: requantize to the layer's output scale
//   joint torques:  last layer = joint torque (6) at torque_scale (a conventional controller)
//   muscle forces:  last layer = f_a' (20) at force_scale, then per leg
//     muscles physical:  tau = R'^T f_a' (the built springs give the rest)
//     muscles emulated:  z1 = R' theta + b', u = ReLU(K' z1), p = u^2, tau = R'^T (f_a' - p):
//                        the motors also render the springs
//   -> tau clamped to each joint's torque limit, at torque_scale.
#pragma once

#include <array>
#include <cstdint>

#include "shared/body/leg_topology.h"
#include "shared/body/muscle_realization.h"
#include "shared/fixed/fixed_point.h"
#include "shared/robot/robot_layout.h"

namespace ep::fixed {

inline constexpr int kMaxLayers = 4;
inline constexpr int kMaxLayerWidth = 64;
inline constexpr int kMaxInputs = 16;
inline constexpr int kMuscleCount = robot::kLegCount * body::kMusclesPerLeg;  // 20

enum class LayerActivation : std::uint8_t { identity = 0, tanh = 1 };

// What the network's last layer outputs.
enum class ControllerOutput : std::uint8_t {
  muscle_forces,  // f_a' (20): an embodied controller; the body network makes the torques
  joint_torques,  // tau (6): a conventional controller, no body
};

struct QuantizedLayer {
  std::uint16_t inputs = 0;
  std::uint16_t outputs = 0;
  LayerActivation activation = LayerActivation::identity;
  TensorScale weight_scale{};  // real weight = q * weight_scale
  // Of the layer's output: Q0.15 (2^-15) for tanh; the calibrated scale for identity.
  TensorScale output_scale{};
  // acc (scale weight_scale * input scale) -> Q3.12 pre-activation (tanh) or output (identity).
  Requantizer requantizer{};
  std::array<std::int16_t, kMaxLayerWidth * kMaxLayerWidth> weights{};  // (outputs x inputs)
  std::array<std::int32_t, kMaxLayerWidth> bias{};  // at scale weight_scale * input scale
};

// The scaled body (R', K', b') of both legs, for controllers of muscle forces.
struct QuantizedBody {
  TensorScale moment_arm_scale{};  // [m]
  TensorScale stiffness_scale{};   // [sqrt(N)/m]
  TensorScale extension_scale{};   // z1 [m]
  TensorScale stretch_scale{};     // u = K' z1 [sqrt(N)]
  TensorScale force_scale{};       // f_a', p, f_a' - p [N]: the last layer's output scale
  std::array<std::int16_t, body::kMomentArmCount> moment_arm{};  // r'_0..r'_13 magnitudes
  std::array<std::int16_t, body::kMusclesPerLeg> stiffness{};    // k'
  std::array<std::int32_t, body::kMusclesPerLeg> bias{};  // b' at moment_arm * input scale
  Requantizer extension{};  // R' theta + b' (moment_arm * input) -> extension_scale
  Requantizer stretch{};    // k' z1 (stiffness * extension) -> stretch_scale
  Requantizer tension{};    // u^2 (stretch^2) -> force_scale
  Requantizer torque{};     // R'^T f (moment_arm * force) -> torque_scale
};

// One joint's motor: where it is on the bus and the torque-speed envelope the host trained
// within (shared/motor/torque_speed_envelope.h), which the firmware limits it to.
struct JointActuator {
  std::uint8_t can_id = 0;           // motor driver id on the bus, 1..127
  std::int8_t direction = 0;         // +1: motor and joint angles agree; -1: mirrored (0: unset)
  std::int16_t torque_limit = 0;     // peak |tau| at torque_scale, > 0
  std::int16_t position_min = 0;     // joint range at input_scale [rad]
  std::int16_t position_max = 0;
  float no_load_speed_rad_s = 0;     // where the motoring torque reaches zero, > 0 (format 2)
};

struct ControllerWeights {
  std::uint16_t format_version = 0;
  ControllerOutput output = ControllerOutput::muscle_forces;
  // With muscle forces: who renders the passive part (docs/design.md section 5.8).
  body::MuscleRealization muscles = body::MuscleRealization::physical;
  std::uint8_t layer_count = 0;
  std::uint8_t input_count = 0;  // 12 (angles, velocities) or 14 (+ phase clock sin, cos)
  std::uint32_t control_period_us = 0;
  std::array<std::uint8_t, 32> model_sha256{};   // the MJCF the design was trained on
  std::array<std::uint8_t, 32> config_sha256{};  // its settings (canonical JSON)
  TensorScale input_scale{};   // observation
  TensorScale torque_scale{};  // joint torque [N m]
  std::array<JointActuator, robot::kActuatedJointCount> actuators{};
  std::array<QuantizedLayer, kMaxLayers> layers{};
  QuantizedBody body{};  // with muscle forces only

  constexpr bool has_body() const { return output == ControllerOutput::muscle_forces; }
  // Width of the controller's output: 20 muscle forces or 6 torques.
  constexpr int output_count() const {
    return has_body() ? kMuscleCount : robot::kActuatedJointCount;
  }
  // The mode as people and the file name it: physical, emulated or direct.
  constexpr const char* mode_name() const {
    return has_body() ? body::muscle_realization_name(muscles) : "direct";
  }
};

}  // namespace ep::fixed
