// One control step of the fixed-point controller: observation in, joint torques out, integers
// only (shared/fixed/controller_weights.h has the data flow). The host's exporter and tests and
// the firmware run this same code, so they agree bit for bit on the same inputs.
//
// Needs weights that passed the reader's checks (shared/weights/weights_file.h): shapes within
// capacity and chained, requantizers valid. No heap, no exceptions, no floating point.
#pragma once

#include <array>
#include <cstdint>

#include "shared/fixed/controller_weights.h"
#include "shared/fixed/tanh_table.h"

namespace ep::fixed {

// Everything one step computes, kept for telemetry and tests. The caller owns it.
struct ControllerStep {
  // Activations of each layer (only the first `outputs` values of a layer are meaningful).
  std::array<std::array<std::int16_t, kMaxLayerWidth>, kMaxLayers> activations{};
  std::array<std::int16_t, kMuscleCount> active_force{};    // f_a' (modes physical, emulated)
  std::array<std::int16_t, kMuscleCount> muscle_tension{};  // p = (K'z1)^2 (mode emulated)
  std::array<std::int16_t, robot::kActuatedJointCount> torque{};  // clamped, at torque_scale
  std::uint8_t saturated_joints = 0;  // bit j set: joint j's command hit its torque limit
};

namespace detail {

inline void run_layer(const QuantizedLayer& layer, const std::int16_t* input,
                      std::int16_t* output) {
  const std::int16_t* weight = layer.weights.data();
  for (int row = 0; row < layer.outputs; ++row) {
    std::int64_t accumulator = layer.bias[std::size_t(row)];
    for (int column = 0; column < layer.inputs; ++column) {
      accumulator += std::int32_t(weight[column]) * std::int32_t(input[column]);
    }
    weight += layer.inputs;
    const std::int16_t value = requantize_int16(accumulator, layer.requantizer);
    output[row] = layer.activation == LayerActivation::tanh ? tanh_q15(value) : value;
  }
}

// R' (10 x 3) of the scaled body as int16 entries with the fixed sign pattern.
inline std::array<std::array<std::int32_t, body::kJointsPerLeg>, body::kMusclesPerLeg>
signed_moment_arms(const QuantizedBody& body) {
  std::array<std::array<std::int32_t, body::kJointsPerLeg>, body::kMusclesPerLeg> matrix{};
  for (const body::MomentArmEntry& entry : body::kMomentArmPattern) {
    const std::int32_t magnitude = body.moment_arm[std::size_t(entry.magnitude)];
    matrix[std::size_t(entry.muscle)][std::size_t(entry.joint)] =
        entry.sign > 0 ? magnitude : -magnitude;
  }
  return matrix;
}

}  // namespace detail

// observation: weights.input_count values at weights.input_scale.
inline void run_controller(const ControllerWeights& weights, const std::int16_t* observation,
                           ControllerStep& step) {
  const std::int16_t* input = observation;
  for (int index = 0; index < weights.layer_count; ++index) {
    std::int16_t* output = step.activations[std::size_t(index)].data();
    detail::run_layer(weights.layers[std::size_t(index)], input, output);
    input = output;
  }
  const std::int16_t* network_output = input;
  std::array<std::int16_t, robot::kActuatedJointCount> command{};
  step.saturated_joints = 0;
  if (!weights.has_body()) {
    for (int joint = 0; joint < robot::kActuatedJointCount; ++joint) {
      command[std::size_t(joint)] = network_output[joint];
    }
  } else {
    const QuantizedBody& body = weights.body;
    const auto moment_arm = detail::signed_moment_arms(body);
    for (int muscle = 0; muscle < kMuscleCount; ++muscle) {
      step.active_force[std::size_t(muscle)] = network_output[muscle];
      step.muscle_tension[std::size_t(muscle)] = 0;
    }
    for (int leg = 0; leg < robot::kLegCount; ++leg) {
      const std::int16_t* angle = observation + robot::actuated_joint_index(leg, 0);
      std::array<std::int16_t, body::kMusclesPerLeg> force{};  // f_a' - p at force_scale
      for (int muscle = 0; muscle < body::kMusclesPerLeg; ++muscle) {
        const int index = leg * body::kMusclesPerLeg + muscle;
        std::int64_t tension = 0;
        if (weights.muscles == body::MuscleRealization::emulated) {
          std::int64_t extension = body.bias[std::size_t(muscle)];
          for (int joint = 0; joint < body::kJointsPerLeg; ++joint) {
            extension += moment_arm[std::size_t(muscle)][std::size_t(joint)] * angle[joint];
          }
          const std::int16_t extension_q = requantize_int16(extension, body.extension);
          const std::int32_t stretch =
              std::int32_t(body.stiffness[std::size_t(muscle)]) * extension_q;
          // ReLU: a slack muscle pulls nothing; then its tension is the square of the stretch.
          const std::int16_t stretch_q =
              stretch > 0 ? requantize_int16(stretch, body.stretch) : std::int16_t(0);
          tension = requantize(std::int64_t(stretch_q) * stretch_q, body.tension);
          step.muscle_tension[std::size_t(index)] = saturate_int16(tension);
        }
        force[std::size_t(muscle)] = saturate_int16(network_output[index] - tension);
      }
      for (int joint = 0; joint < body::kJointsPerLeg; ++joint) {
        std::int64_t torque = 0;
        for (int muscle = 0; muscle < body::kMusclesPerLeg; ++muscle) {
          torque += moment_arm[std::size_t(muscle)][std::size_t(joint)] * force[std::size_t(muscle)];
        }
        command[std::size_t(robot::actuated_joint_index(leg, joint))] =
            requantize_int16(torque, body.torque);
      }
    }
  }
  for (int joint = 0; joint < robot::kActuatedJointCount; ++joint) {
    const std::int16_t limit = weights.actuators[std::size_t(joint)].torque_limit;
    const std::int16_t value = command[std::size_t(joint)];
    const std::int16_t clamped = value > limit ? limit : (value < -limit ? std::int16_t(-limit) : value);
    if (clamped != value) step.saturated_joints |= std::uint8_t(1u << joint);
    step.torque[std::size_t(joint)] = clamped;
  }
}

}  // namespace ep::fixed
