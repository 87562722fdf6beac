// Valid fixed-point controllers with random contents, for the weights-file and controller
// tests: any shape the format allows, every field within its range.
#pragma once

#include <random>
#include <span>
#include <vector>

#include "shared/fixed/controller_weights.h"
#include "shared/util/crc32.h"
#include "shared/weights/weights_file.h"

namespace ep::test {

inline fixed::TensorScale random_scale(std::mt19937_64& random) {
  std::uniform_int_distribution<std::int32_t> significand(fixed::kScaleSignificandMin,
                                                          fixed::kScaleSignificandMax);
  std::uniform_int_distribution<std::int32_t> exponent(-40, -10);
  return {significand(random), exponent(random)};
}

inline fixed::Requantizer random_requantizer(std::mt19937_64& random) {
  std::uniform_int_distribution<std::int32_t> multiplier(fixed::kRequantizeMultiplierMin,
                                                         fixed::kRequantizeMultiplierMax);
  std::uniform_int_distribution<std::int32_t> shift(14, 40);
  return {multiplier(random), shift(random)};
}

// `mode`, `hidden`: the shape; contents from `random`.
// The three kinds of controller a weights file holds (its mode byte).
struct WeightsKind {
  fixed::ControllerOutput output;
  body::MuscleRealization muscles;
};
inline constexpr WeightsKind kPhysical{fixed::ControllerOutput::muscle_forces,
                                       body::MuscleRealization::physical};
inline constexpr WeightsKind kEmulated{fixed::ControllerOutput::muscle_forces,
                                       body::MuscleRealization::emulated};
inline constexpr WeightsKind kDirect{fixed::ControllerOutput::joint_torques,
                                     body::MuscleRealization::physical};
inline constexpr WeightsKind kWeightsKinds[] = {kPhysical, kEmulated, kDirect};

inline fixed::ControllerWeights random_weights(std::mt19937_64& random, WeightsKind kind,
                                               std::initializer_list<int> hidden,
                                               int input_count = 12) {
  std::uniform_int_distribution<int> int16_value(-32768, 32767);
  std::uniform_int_distribution<std::int32_t> bias_value(-1000000, 1000000);
  fixed::ControllerWeights weights;
  weights.format_version = weights::kFormatVersion;
  weights.output = kind.output;
  weights.muscles = kind.muscles;
  weights.input_count = std::uint8_t(input_count);
  weights.control_period_us = 5000;
  for (std::uint8_t& byte : weights.model_sha256) byte = std::uint8_t(random());
  for (std::uint8_t& byte : weights.config_sha256) byte = std::uint8_t(random());
  weights.input_scale = random_scale(random);
  weights.torque_scale = random_scale(random);
  for (int joint = 0; joint < robot::kActuatedJointCount; ++joint) {
    fixed::JointActuator& actuator = weights.actuators[std::size_t(joint)];
    actuator.can_id = std::uint8_t(joint + 1);
    actuator.direction = joint % 2 ? -1 : 1;
    actuator.torque_limit = std::int16_t(20000 + joint);
    actuator.position_min = std::int16_t(-1000 - joint);
    actuator.position_max = std::int16_t(900 + joint);
    actuator.no_load_speed_rad_s = 30.0f + float(joint);
  }
  std::vector<int> widths(hidden);
  widths.push_back(weights.output_count());
  weights.layer_count = std::uint8_t(widths.size());
  int inputs = input_count;
  for (std::size_t index = 0; index < widths.size(); ++index) {
    fixed::QuantizedLayer& layer = weights.layers[index];
    const bool last = index + 1 == widths.size();
    layer.inputs = std::uint16_t(inputs);
    layer.outputs = std::uint16_t(widths[index]);
    layer.activation = last ? fixed::LayerActivation::identity : fixed::LayerActivation::tanh;
    layer.weight_scale = random_scale(random);
    layer.output_scale = last ? random_scale(random) : fixed::TensorScale{1 << 14, -29};
    layer.requantizer = random_requantizer(random);
    for (int item = 0; item < layer.inputs * layer.outputs; ++item) {
      layer.weights[std::size_t(item)] = std::int16_t(int16_value(random));
    }
    for (int item = 0; item < layer.outputs; ++item) layer.bias[std::size_t(item)] = bias_value(random);
    inputs = layer.outputs;
  }
  fixed::QuantizedLayer& last = weights.layers[widths.size() - 1];
  if (!weights.has_body()) {
    last.output_scale = weights.torque_scale;
  } else {
    fixed::QuantizedBody& body = weights.body;
    body.moment_arm_scale = random_scale(random);
    body.stiffness_scale = random_scale(random);
    body.extension_scale = random_scale(random);
    body.stretch_scale = random_scale(random);
    body.force_scale = last.output_scale;
    std::uniform_int_distribution<int> positive(0, 32767);
    for (std::int16_t& value : body.moment_arm) value = std::int16_t(positive(random));
    for (std::int16_t& value : body.stiffness) value = std::int16_t(positive(random));
    for (std::int32_t& value : body.bias) value = bias_value(random);
    body.extension = random_requantizer(random);
    body.stretch = random_requantizer(random);
    body.tension = random_requantizer(random);
    body.torque = random_requantizer(random);
  }
  return weights;
}

// The file bytes of `weights`, unsigned.
inline std::vector<std::uint8_t> encode(const fixed::ControllerWeights& weights,
                                        bool is_signed = false) {
  std::vector<std::uint8_t> bytes(weights::encoded_size(weights, is_signed));
  if (weights::write_weights(weights, is_signed, bytes) != bytes.size()) bytes.clear();
  return bytes;
}

// Writes the CRC of an unsigned file's bytes again after a test edited them, so that the edit,
// not the checksum, is what the reader finds.
inline void reseal(std::vector<std::uint8_t>& bytes) {
  const std::size_t crc_offset = bytes.size() - weights::kCrcSize;
  const std::uint32_t crc = util::crc32(std::span(bytes).first(crc_offset));
  for (std::size_t byte = 0; byte < weights::kCrcSize; ++byte) {
    bytes[crc_offset + byte] = std::uint8_t(crc >> (8 * byte));
  }
}

}  // namespace ep::test
