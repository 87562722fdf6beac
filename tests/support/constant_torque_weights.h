// A fixed-point controller whose torques are known constants, built from shared/ alone, for the
// firmware's tests and benchmarks (they also run on cross-built targets, without the host).
#pragma once

#include <cmath>

#include "shared/fixed/controller_weights.h"
#include "shared/fixed/scale_conversion.h"
#include "shared/motor/actuator_description.h"
#include "shared/weights/weights_file.h"

namespace ep::test {

inline constexpr fixed::Requantizer kIdentity{1 << 14, 14};

// A direct-mode controller whose torques are the constants `torque_nm` (bias of one identity
// layer), at a torque scale of 1/1024 N m and an input scale of 1/1024 rad.
inline fixed::ControllerWeights constant_torque_weights(float torque_nm) {
  fixed::ControllerWeights weights;
  weights.format_version = weights::kFormatVersion;
  weights.output = fixed::ControllerOutput::joint_torques;
  weights.layer_count = 1;
  weights.input_count = 12;
  weights.control_period_us = 5000;
  weights.input_scale = *fixed::tensor_scale_from_real(1.0 / 1024.0);
  weights.torque_scale = *fixed::tensor_scale_from_real(1.0 / 1024.0);
  fixed::QuantizedLayer& layer = weights.layers[0];
  layer.inputs = 12;
  layer.outputs = 6;
  layer.requantizer = kIdentity;
  layer.weight_scale = weights.input_scale;  // all weights 0: any valid scale (so it can be written)
  layer.output_scale = weights.torque_scale;
  for (int joint = 0; joint < robot::kActuatedJointCount; ++joint) {
    layer.bias[std::size_t(joint)] = std::int32_t(std::lround(torque_nm * 1024.0f));
    weights.actuators[std::size_t(joint)] = {
        std::uint8_t(joint + 1), 1, std::int16_t(12 * 1024), std::int16_t(-1024),
        std::int16_t(1024), float(motor::kNoLoadSpeed.default_value)};
  }
  return weights;
}

}  // namespace ep::test
